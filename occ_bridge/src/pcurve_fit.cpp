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
#include <TColgp_Array1OfPnt2d.hxx>
#include <TColgp_HArray1OfPnt2d.hxx>
#include <TColStd_Array1OfInteger.hxx>

#include <algorithm>
#include <cmath>

namespace sv::occ::detail {
namespace {

/// Samples per interval of the first interpolation, and how often fittedPcurve doubles them.
constexpr int kFirstSamples = 4;
constexpr int kMaxRefinements = 6;
/// fittedPcurve stops refining when a doubling divides its error by less than this, from
/// the kGainFromLevel-th doubling on (the first ones may not resolve a wavy curve yet).
constexpr double kMinGain = 3;
constexpr int kGainFromLevel = 3;
/// Degree of the interpolants (Geom2dAPI_Interpolate: cubic).
constexpr int kFitDegree = 3;

/// Interpolation points closer than this (in uv) count as coincident (Geom2dAPI_Interpolate).
constexpr double kCoincidentUV = 1e-14;

/// Gauss-Newton steps of footPoint, and the step (relative to the surface's parameter range,
/// or to 1 when unbounded) below which it stops.
constexpr int kFootIterations = 12;
constexpr double kFootStep = 1e-14;
/// footPoint's clamp lets its point this far (relative to the range) outside the bounds.
constexpr double kFootMargin = 1e-4;

/// Iterations and final bracket (fraction of the range) of inverseConicParameter.
constexpr int kInverseIterations = 60;
constexpr double kInverseStep = 1e-15;

/// The one-sided differences of endTangent step this fraction of the first sample spacing
/// (kFirstSamples per interval).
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
  // The bounds widened by kFootMargin, so that foot points of a curve running along the
  // surface's boundary just outside it (as its file pcurve does) extrapolate smoothly rather
  // than stop at the boundary: the clamp's kink would spoil their fit.
  const double uLo = u0 - kFootMargin * su, uHi = u1 + kFootMargin * su;
  const double vLo = v0 - kFootMargin * sv, vHi = v1 + kFootMargin * sv;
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
    if (clampU) u = std::clamp(u, uLo, uHi);
    if (clampV) v = std::clamp(v, vLo, vHi);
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

namespace {

// exact() on [a, b] interpolated by a cubic B-spline through n + 1 uniformly spaced samples
// with one-sided end tangents, refined (n doubled) until the surface points of the interpolant
// and of exact() at every midpoint between samples are within `tolerance`; null when
// 2^kMaxRefinements doublings do not get there or a doubling (from the kGainFromLevel-th on)
// no longer divides the error by kMinGain (a kink or jump inside the interval: cubic
// interpolation gains 16).
Handle(Geom2d_BSplineCurve) fittedInterval(const std::function<gp_Pnt2d(double)>& exact, double a, double b,
                                           const GeomAdaptor_Surface& surface, double tolerance) {
  // exact() is evaluated once per parameter: a doubling's samples are the previous samples and
  // midpoints; the end tangents are taken once, at the first spacing.
  // (i / n first: the same double for i / n and 2i / 2n, so a doubling meets its samples.)
  auto param = [&](int i, int n) { return i == n ? b : a + (b - a) * (static_cast<double>(i) / n); };
  std::vector<gp_Pnt2d> values;
  for (int i = 0; i <= kFirstSamples; ++i) values.push_back(exact(param(i, kFirstSamples)));
  const double h0 = (b - a) / kFirstSamples;
  const gp_Vec2d ta = endTangent(exact, a, h0), tb = endTangent(exact, b, -h0);
  double previous = 0;
  for (int level = 0, n = kFirstSamples; level <= kMaxRefinements; ++level, n *= 2) {
    Handle(TColgp_HArray1OfPnt2d) points = new TColgp_HArray1OfPnt2d(1, n + 1);
    Handle(TColStd_HArray1OfReal) params = new TColStd_HArray1OfReal(1, n + 1);
    for (int i = 0; i <= n; ++i) {
      points->SetValue(i + 1, values[i]);
      params->SetValue(i + 1, param(i, n));
    }
    Geom2dAPI_Interpolate interpolate(points, params, false, kCoincidentUV);
    interpolate.Load(ta, tb, false);
    interpolate.Perform();
    if (!interpolate.IsDone()) return Handle(Geom2d_BSplineCurve)();
    const Handle(Geom2d_BSplineCurve) fit = interpolate.Curve();
    // The midpoints (the next doubling's new samples), checked on the surface.
    std::vector<gp_Pnt2d> next;
    next.reserve(2 * n + 1);
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      const double t = param(2 * i + 1, 2 * n);
      const gp_Pnt2d p = fit->Value(t), q = exact(t);
      worst = std::max(worst, surface.Value(p.X(), p.Y()).Distance(surface.Value(q.X(), q.Y())));
      next.push_back(values[i]);
      next.push_back(q);
    }
    next.push_back(values[n]);
    if (worst <= tolerance) return fit;
    if (level >= kGainFromLevel && worst * kMinGain > previous) return Handle(Geom2d_BSplineCurve)();
    previous = worst;
    values = std::move(next);
  }
  return Handle(Geom2d_BSplineCurve)();
}

}  // namespace

Handle(Geom2d_BSplineCurve) fittedPcurve(const std::function<gp_Pnt2d(double)>& exact, const std::vector<double>& breaks,
                                         const Handle(Geom_BSplineSurface)& bspline, double tolerance) {
  if (breaks.size() < 2) return Handle(Geom2d_BSplineCurve)();
  const GeomAdaptor_Surface surface(bspline);  // cached span evaluation
  // Each interval on its own; joined at the breaks with full multiplicity (C0), the shared
  // pole being exact() at the break, which both neighbours interpolate.
  std::vector<gp_Pnt2d> poles;
  std::vector<double> knots;
  std::vector<int> mults;
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    const Handle(Geom2d_BSplineCurve) piece = fittedInterval(exact, breaks[k], breaks[k + 1], surface, tolerance);
    if (piece.IsNull()) return piece;
    for (int i = k == 0 ? 1 : 2; i <= piece->NbPoles(); ++i) poles.push_back(piece->Pole(i));
    for (int i = k == 0 ? 1 : 2; i <= piece->NbKnots(); ++i) {
      knots.push_back(piece->Knot(i));
      mults.push_back(piece->Multiplicity(i));
    }
    if (k + 2 < breaks.size()) mults.back() = piece->Degree();  // an interior break: C0
  }
  TColgp_Array1OfPnt2d P(1, static_cast<int>(poles.size()));
  for (size_t i = 0; i < poles.size(); ++i) P.SetValue(static_cast<int>(i) + 1, poles[i]);
  TColStd_Array1OfReal K(1, static_cast<int>(knots.size()));
  TColStd_Array1OfInteger M(1, static_cast<int>(mults.size()));
  for (size_t i = 0; i < knots.size(); ++i) K.SetValue(static_cast<int>(i) + 1, knots[i]), M.SetValue(static_cast<int>(i) + 1, mults[i]);
  return new Geom2d_BSplineCurve(P, K, M, kFitDegree);
}

}  // namespace sv::occ::detail
