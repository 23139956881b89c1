#pragma once
/// \file pcurve_fit.h
/// Pcurves whose exact form is known point by point but is no B-spline (private to the bridge).
///
/// A conic edge's 3D curve becomes a rational B-spline (Convert_TgtThetaOver2) whose parameter
/// equals the conic's only at its knots: C_bs(t) = C(ψ(t)) with ψ smooth and monotone. A face's
/// pcurve p, same-parameter with the conic C, is then same-parameter with C_bs as q = p∘ψ —
/// which no B-spline represents exactly (ψ involves an arc tangent). q is evaluated exactly
/// (ψ(t) is the conic's parameter of the point C_bs(t), ElCLib) and interpolated by a cubic
/// B-spline until it meets the exact q within a stated distance on the surface.
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Curve.hxx>
#include <GeomAdaptor_Surface.hxx>

#include <functional>
#include <vector>

namespace sv::occ::detail {

/// How a 3D curve's conversion to a B-spline treats its parameter (classified on its basis,
/// trimmed curves unwrapped).
enum class ParameterKind {
  Kept,   ///< line, B-spline, Bezier: the B-spline has the curve's own parameter
  Conic,  ///< circle, ellipse: the conic's parameter at the knots only (reparameterisedPcurve)
  Other   ///< anything else (offset curves, hyperbolas, parabolas, …): not handled here
};
ParameterKind parameterKind(const Handle(Geom_Curve)& c);
ParameterKind parameterKind(const Handle(Geom2d_Curve)& c);

/// ψ(t) for the conic basis of `conic` (ParameterKind::Conic) and its B-spline `converted`:
/// the conic's parameter of converted(t), in the period nearest t. Callers run this inside
/// guarded().
double conicParameter(const Handle(Geom_Curve)& conic, const Handle(Geom_BSplineCurve)& converted, double t);

/// The t in [t0, t1] where conicParameter(conic, converted, t) = psi (ψ is increasing and
/// close to t), by safeguarded secant steps. Callers run this inside guarded().
double inverseConicParameter(const Handle(Geom_Curve)& conic, const Handle(Geom_BSplineCurve)& converted, double psi,
                             double t0, double t1);

/// The point of `surface` nearest P, by Gauss-Newton from `guess` (a nearby point: the
/// original pcurve's), clamped to the surface's bounds (widened by a ten-thousandth of the range)
/// in its non-periodic directions: the foot
/// points of a 3D curve its file pcurve strays from (what BRepLib's same-parameter repair
/// approximates). Callers run this inside guarded().
gp_Pnt2d footPoint(const GeomAdaptor_Surface& surface, const gp_Pnt& P, const gp_Pnt2d& guess);

/// The pcurve q(t) = exact(t) on [t0, t1] as a cubic B-spline, C0 at the `breaks` (sorted, t0
/// and t1 included; where q's smoothness may change): within each interval between
/// consecutive breaks, the interpolant of exact() at uniformly spaced parameters, refined until,
/// at every midpoint between samples, the surface points of the interpolant and of exact() are
/// within `tolerance` of each other. Null when 2^kMaxRefinements doublings do not get there in
/// some interval. Callers run this inside guarded().
Handle(Geom2d_BSplineCurve) fittedPcurve(const std::function<gp_Pnt2d(double)>& exact, const std::vector<double>& breaks,
                                         const Handle(Geom_BSplineSurface)& surface, double tolerance);

}  // namespace sv::occ::detail
