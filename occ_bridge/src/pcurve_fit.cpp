/// \file pcurve_fit.cpp
#include "pcurve_fit.h"

#include <ElCLib.hxx>
#include <Precision.hxx>
#include <gp_Vec.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <gp_Vec2d.hxx>
#include <Geom2dAPI_Interpolate.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom2d_Circle.hxx>
#include <Geom2d_Ellipse.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_Circle.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_Line.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt2d.hxx>

#include <algorithm>
#include <cmath>

namespace sv::occ::detail {
namespace {

/// Samples per interval of the first interpolation, and how often fittedPcurve doubles them.
constexpr int kFirstSamples = 4;
constexpr int kMaxRefinements = 6;
/// fittedPcurve stops refining when a doubling divides its error by less than this.
constexpr double kMinGain = 3;

/// Interpolation points closer than this (in uv) count as coincident (Geom2dAPI_Interpolate).
constexpr double kCoincidentUV = 1e-14;

/// Gauss-Newton steps of footPoint, and the step (relative to the surface's parameter range,
/// or to 1 when unbounded) below which it stops.
constexpr int kFootIterations = 12;
constexpr double kFootStep = 1e-14;

/// Iterations and final bracket (fraction of the range) of inverseConicParameter.
constexpr int kInverseIterations = 60;
constexpr double kInverseStep = 1e-15;

/// The one-sided differences of endTangent step this fraction of the first sample spacing.
constexpr double kTangentStep = 1e-2;

// exact'(t) from one side (h > 0: forward, h < 0: backward; |h| the sample spacing) by the
// fourth-order one-sided difference, so that the interpolation's end conditions are as
// accurate as its interior (clamped cubic spline: O(h^4)).
gp_Vec2d endTangent(const std::function<gp_Pnt2d(double)>& exact, double t, double h) {
  const double s = kTangentStep * h;
  gp_XY f[5];
  for (int k = 0; k < 5; ++k) f[k] = exact(t + k * s).XY();
  const gp_XY d = (-25.0 * f[0] + 48.0 * f[1] - 36.0 * f[2] + 16.0 * f[3] - 3.0 * f[4]) / (12.0 * s);
  return gp_Vec2d(d);
}

}  // namespace

gp_Pnt2d footPoint(const GeomAdaptor_Surface& surface, const gp_Pnt& P, const gp_Pnt2d& guess) {
  const double u0 = surface.FirstUParameter(), u1 = surface.LastUParameter();
  const double v0 = surface.FirstVParameter(), v1 = surface.LastVParameter();
  const bool clampU = !surface.IsUPeriodic() && !Precision::IsInfinite(u0) && !Precision::IsInfinite(u1);
  const bool clampV = !surface.IsVPeriodic() && !Precision::IsInfinite(v0) && !Precision::IsInfinite(v1);
  const double su = clampU ? u1 - u0 : 1.0, sv = clampV ? v1 - v0 : 1.0;
  double u = guess.X(), v = guess.Y();
  for (int k = 0; k < kFootIterations; ++k) {
    gp_Pnt S;
    gp_Vec Su, Sv;
    surface.D1(u, v, S, Su, Sv);
    const gp_Vec r(P, S);
    const double a = Su.Dot(Su), b = Su.Dot(Sv), c = Sv.Dot(Sv), det = a * c - b * b;
    if (!(det > 0)) break;  // singular (a pole): keep the current point
    const double gu = Su.Dot(r), gv = Sv.Dot(r);
    const double du = -(c * gu - b * gv) / det, dv = -(a * gv - b * gu) / det;
    u += du, v += dv;
    if (clampU) u = std::clamp(u, u0, u1);
    if (clampV) v = std::clamp(v, v0, v1);
    if (std::abs(du) <= kFootStep * su && std::abs(dv) <= kFootStep * sv) break;
  }
  return gp_Pnt2d(u, v);
}

ParameterKind parameterKind(const Handle(Geom_Curve)& c) {
  Handle(Geom_Curve) b = c;
  while (auto t = Handle(Geom_TrimmedCurve)::DownCast(b)) b = t->BasisCurve();
  if (b.IsNull()) return ParameterKind::Other;
  if (b->IsKind(STANDARD_TYPE(Geom_Line)) || b->IsKind(STANDARD_TYPE(Geom_BSplineCurve)) ||
      b->IsKind(STANDARD_TYPE(Geom_BezierCurve)))
    return ParameterKind::Kept;
  if (b->IsKind(STANDARD_TYPE(Geom_Circle)) || b->IsKind(STANDARD_TYPE(Geom_Ellipse))) return ParameterKind::Conic;
  return ParameterKind::Other;
}

ParameterKind parameterKind(const Handle(Geom2d_Curve)& c) {
  Handle(Geom2d_Curve) b = c;
  while (auto t = Handle(Geom2d_TrimmedCurve)::DownCast(b)) b = t->BasisCurve();
  if (b.IsNull()) return ParameterKind::Other;
  if (b->IsKind(STANDARD_TYPE(Geom2d_Line)) || b->IsKind(STANDARD_TYPE(Geom2d_BSplineCurve)) ||
      b->IsKind(STANDARD_TYPE(Geom2d_BezierCurve)))
    return ParameterKind::Kept;
  if (b->IsKind(STANDARD_TYPE(Geom2d_Circle)) || b->IsKind(STANDARD_TYPE(Geom2d_Ellipse))) return ParameterKind::Conic;
  return ParameterKind::Other;
}

double conicParameter(const Handle(Geom_Curve)& conic, const Handle(Geom_BSplineCurve)& converted, double t) {
  Handle(Geom_Curve) b = conic;
  while (auto tc = Handle(Geom_TrimmedCurve)::DownCast(b)) b = tc->BasisCurve();
  const gp_Pnt P = converted->Value(t);
  double raw = 0;
  if (const auto c = Handle(Geom_Circle)::DownCast(b); !c.IsNull())
    raw = ElCLib::Parameter(c->Circ(), P);
  else if (const auto e = Handle(Geom_Ellipse)::DownCast(b); !e.IsNull())
    raw = ElCLib::Parameter(e->Elips(), P);
  else
    return t;
  return raw + 2 * M_PI * std::round((t - raw) / (2 * M_PI));
}

double inverseConicParameter(const Handle(Geom_Curve)& conic, const Handle(Geom_BSplineCurve)& converted, double psi,
                             double t0, double t1) {
  // Bracket [lo, hi] with ψ(lo) <= psi <= ψ(hi); secant steps, bisection when one leaves it.
  double lo = t0, hi = t1;
  double flo = conicParameter(conic, converted, lo) - psi, fhi = conicParameter(conic, converted, hi) - psi;
  if (flo > 0) return t0;
  if (fhi < 0) return t1;
  double t = std::clamp(psi, t0, t1);
  for (int k = 0; k < kInverseIterations && hi - lo > kInverseStep * (t1 - t0); ++k) {
    const double f = conicParameter(conic, converted, t) - psi;
    if (f == 0) return t;
    (f < 0 ? lo : hi) = t;
    (f < 0 ? flo : fhi) = f;
    const double secant = lo - flo * (hi - lo) / (fhi - flo);
    t = secant > lo && secant < hi ? secant : 0.5 * (lo + hi);
  }
  return t;
}

Handle(Geom2d_BSplineCurve) fittedPcurve(const std::function<gp_Pnt2d(double)>& exact, const std::vector<double>& breaks,
                                         const Handle(Geom_BSplineSurface)& bspline, double tolerance) {
  if (breaks.size() < 2) return Handle(Geom2d_BSplineCurve)();
  const GeomAdaptor_Surface surface(bspline);  // cached span evaluation
  double previous = 0;
  for (int level = 0, n = kFirstSamples; level <= kMaxRefinements; ++level, n *= 2) {
    // Samples: n per interval, the breaks themselves included once.
    std::vector<double> ts;
    for (size_t k = 0; k + 1 < breaks.size(); ++k)
      for (int i = 0; i < n; ++i) ts.push_back(breaks[k] + (breaks[k + 1] - breaks[k]) * i / n);
    ts.push_back(breaks.back());
    const int count = static_cast<int>(ts.size());
    Handle(TColgp_HArray1OfPnt2d) points = new TColgp_HArray1OfPnt2d(1, count);
    Handle(TColStd_HArray1OfReal) params = new TColStd_HArray1OfReal(1, count);
    for (int i = 0; i < count; ++i) {
      points->SetValue(i + 1, exact(ts[i]));
      params->SetValue(i + 1, ts[i]);
    }
    Geom2dAPI_Interpolate interpolate(points, params, false, kCoincidentUV);
    interpolate.Load(endTangent(exact, ts.front(), ts[1] - ts.front()), endTangent(exact, ts.back(), ts[count - 2] - ts.back()),
                     false);
    interpolate.Perform();
    if (!interpolate.IsDone()) return Handle(Geom2d_BSplineCurve)();
    const Handle(Geom2d_BSplineCurve) fit = interpolate.Curve();
    // Check between the samples, on the surface; give up when a refinement no longer divides
    // the error by kMinGain (a kink or jump the breaks miss: cubic interpolation gains 16).
    double worst = 0;
    for (int i = 0; i + 1 < count && worst <= tolerance * kMinGain * kMinGain; ++i) {
      const double t = 0.5 * (ts[i] + ts[i + 1]);
      const gp_Pnt2d a = fit->Value(t), b = exact(t);
      worst = std::max(worst, surface.Value(a.X(), a.Y()).Distance(surface.Value(b.X(), b.Y())));
    }
    if (worst <= tolerance) return fit;
    if (level > 0 && worst * kMinGain > previous) return Handle(Geom2d_BSplineCurve)();
    previous = worst;
  }
  return Handle(Geom2d_BSplineCurve)();
}
}  // namespace sv::occ::detail
