#include "build_checks.h"
#include "sv_samples/sample_shapes.h"
#include "sv_samples/sample_tolerances.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <gp.hxx>
#include <gp_Ax1.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace sv::samples {
namespace {

/// A point of the silhouette in the half plane y = 0, x >= 0: radius r (= x) and height z.
struct ProfilePoint {
  double r;
  double z;
};

// Pawn silhouette, bottom to top: rounded base (radius 0.9), tapering stem, collar (a flange of
// radius 0.58 at z = 1.5), neck, and a ball head of radius 0.44 centred at z = 2.16. The ball
// points are r = 0.44 sin(t), z = 2.16 + 0.44 cos(t) for t = 135, 110, 80, 50, 25 degrees.
const ProfilePoint kPawnProfile[] = {
    {0.90, 0.00}, {0.90, 0.10}, {0.84, 0.20}, {0.72, 0.27}, {0.62, 0.36},  // base
    {0.55, 0.48}, {0.46, 0.70}, {0.38, 1.00}, {0.33, 1.30},                // stem
    {0.38, 1.40}, {0.56, 1.46}, {0.58, 1.52}, {0.50, 1.58},                // collar
    {0.30, 1.64}, {0.25, 1.72},                                            // neck
    {0.311, 1.849}, {0.413, 2.010}, {0.433, 2.236}, {0.337, 2.443}, {0.186, 2.559},  // ball
    {0.00, 2.60},                                                          // top, on the axis
};

/// Throw unless the profile is simple: z strictly increasing along the curve (so it cannot cross
/// itself nor the base disc) and radius positive except at the last point (so it touches the
/// axis only at the top).
void checkProfile(const Handle(Geom_BSplineCurve)& profile) {
  const double t0 = profile->FirstParameter();
  const double t1 = profile->LastParameter();
  gp_Pnt previous = profile->Value(t0);
  for (int k = 1; k <= kProfileCheckSamples; ++k) {
    const double t = t0 + (t1 - t0) * k / kProfileCheckSamples;
    const gp_Pnt p = profile->Value(t);
    if (p.Z() <= previous.Z()) {
      throw std::runtime_error("pawn: profile height not increasing near z = " + std::to_string(p.Z()));
    }
    if (k < kProfileCheckSamples && p.X() <= kOnAxisTolerance) {
      throw std::runtime_error("pawn: profile reaches the axis below the top, z = " + std::to_string(p.Z()));
    }
    previous = p;
  }
}

}  // namespace

TopoDS_Shape makePawn() {
  // Interpolate the silhouette: vertical at the base rim, horizontal where it meets the axis.
  // Unit end tangents, not rescaled (Scale = false): the parameter is the chord length, so |C'|
  // is about 1; rescaled tangents threw a loop over the head.
  const int n = static_cast<int>(std::size(kPawnProfile));
  Handle(TColgp_HArray1OfPnt) points = new TColgp_HArray1OfPnt(1, n);
  for (int i = 0; i < n; ++i) points->SetValue(i + 1, gp_Pnt(kPawnProfile[i].r, 0.0, kPawnProfile[i].z));
  GeomAPI_Interpolate interpolate(points, Standard_False, kInterpolationTolerance);
  interpolate.Load(gp_Vec(0.0, 0.0, 1.0), gp_Vec(-1.0, 0.0, 0.0), Standard_False);
  interpolate.Perform();
  detail::requireDone(interpolate.IsDone(), "pawn: GeomAPI_Interpolate");
  const Handle(Geom_BSplineCurve) profile = interpolate.Curve();
  checkProfile(profile);
  detail::requireCloseToPolyline(profile, points, "pawn profile");

  // Planar face bounded by the base segment, the profile and the axis segment
  const gp_Pnt bottom(0.0, 0.0, 0.0);
  const gp_Pnt rim = points->Value(1);
  const gp_Pnt top = points->Value(n);
  BRepBuilderAPI_MakeEdge base(bottom, rim);
  BRepBuilderAPI_MakeEdge side(profile);
  BRepBuilderAPI_MakeEdge axis(top, bottom);
  detail::requireDone(base.IsDone() && side.IsDone() && axis.IsDone(), "pawn: BRepBuilderAPI_MakeEdge");
  BRepBuilderAPI_MakeWire wire(base.Edge(), side.Edge(), axis.Edge());
  detail::requireDone(wire.IsDone(), "pawn: BRepBuilderAPI_MakeWire");
  BRepBuilderAPI_MakeFace face(wire.Wire(), Standard_True);
  detail::requireDone(face.IsDone(), "pawn: BRepBuilderAPI_MakeFace");

  // Revolve a full turn about z; the axis segment sweeps nothing
  BRepPrimAPI_MakeRevol revol(face.Face(), gp_Ax1(bottom, gp::DZ()));
  revol.Build();
  detail::requireDone(revol.IsDone(), "pawn: BRepPrimAPI_MakeRevol");

  // Convert the plane and the surface of revolution to B-spline surfaces
  BRepBuilderAPI_NurbsConvert nurbs(revol.Shape(), Standard_True);
  detail::requireDone(nurbs.IsDone(), "pawn: BRepBuilderAPI_NurbsConvert");
  const TopoDS_Solid solid = detail::singleSolid(nurbs.Shape(), "pawn");
  detail::requireValid(solid, "pawn");
  return solid;
}

}  // namespace sv::samples
