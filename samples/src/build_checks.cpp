#include "build_checks.h"

#include "sv_samples/sample_tolerances.h"

#include <BRepCheck_Analyzer.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <limits>

namespace sv::samples::detail {

namespace {

/// Distance from p to the segment [a, b].
double distanceToSegment(const gp_Pnt& p, const gp_Pnt& a, const gp_Pnt& b) {
  const gp_Vec ab(a, b);
  const double length2 = ab.SquareMagnitude();
  const double t = length2 > 0.0 ? std::clamp(gp_Vec(a, p).Dot(ab) / length2, 0.0, 1.0) : 0.0;
  return p.Distance(a.Translated(t * ab));
}

}  // namespace

void requireCloseToPolyline(const Handle(Geom_BSplineCurve)& curve, const Handle(TColgp_HArray1OfPnt)& points,
                            const std::string& what) {
  const double t0 = curve->FirstParameter();
  const double t1 = curve->LastParameter();
  for (int k = 0; k <= kProfileCheckSamples; ++k) {
    const gp_Pnt p = curve->Value(t0 + (t1 - t0) * k / kProfileCheckSamples);
    double nearest = std::numeric_limits<double>::infinity();
    for (int i = points->Lower(); i < points->Upper(); ++i) {
      nearest = std::min(nearest, distanceToSegment(p, points->Value(i), points->Value(i + 1)));
    }
    if (nearest > kMaxInterpolationDeviation) {
      throw std::runtime_error(what + ": interpolating curve strays " + std::to_string(nearest) +
                               " from its data points");
    }
  }
}

void requireValid(const TopoDS_Shape& shape, const std::string& what) {
  BRepCheck_Analyzer analyzer(shape);
  if (!analyzer.IsValid()) throw std::runtime_error(what + ": BRepCheck_Analyzer finds the shape invalid");
}

}  // namespace sv::samples::detail
