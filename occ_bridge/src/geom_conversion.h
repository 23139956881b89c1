#pragma once
/// \file geom_conversion.h
/// Exact conversions between OpenCASCADE B-spline geometry and the project's homogeneous,
/// 0-based, clamped B-splines (private to the bridge). Callers run these inside guarded().
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/bspline_surface.h"

namespace sv::occ::detail {

/// A face's (u, v) bounds.
struct UVBox {
  double u0, u1, v0, v1;
};

/// The surface as a clamped (non-periodic) Geom_BSplineSurface with the same parameterisation:
/// a copy when it already is a B-spline, else GeomConvert::SurfaceToBSplineSurface; periodic
/// directions unwrapped with SetU/VNotPeriodic (one period from the surface's own origin).
/// Null when the conversion fails.
Handle(Geom_BSplineSurface) clampedBSpline(const Handle(Geom_Surface)& s);

/// The curve restricted to [t0, t1] as a clamped B-spline. B-spline, Bézier and line bases are
/// converted exactly with the SAME parameterisation. 2D conics go through the polynomial
/// parameterisation (Convert_Polynomial), which comes out on [0, 1] (callers map the range onto
/// [t0, t1]) and then follows the conic's own parameter up to the approximation error. 3D conics
/// and anything else go through the default conversion, on [t0, t1]: exact for conics, whose
/// parameter it keeps only at the knots (callers that need pcurves consistent with it project
/// them from it) — the tests check point-wise agreement.
Handle(Geom2d_BSplineCurve) clampedBSpline(const Handle(Geom2d_Curve)& c, double t0, double t1);
Handle(Geom_BSplineCurve) clampedBSpline(const Handle(Geom_Curve)& c, double t0, double t1);

/// The pcurve restricted to [t0, t1] as a clamped B-spline by the default conversion for every
/// basis, conics included (Convert_TgtThetaOver2, exact, on [t0, t1]) — the conversion the 3D
/// curves get, so that a conic pcurve on a plane stays same-parameter with its converted 3D
/// conic (the plane maps the 2D conic's poles onto the 3D conic's, weights equal).
Handle(Geom2d_BSplineCurve) exactBSpline(const Handle(Geom2d_Curve)& c, double t0, double t1);

/// OpenCASCADE → project (1-based → 0-based, Cartesian + weight → homogeneous).
/// Preconditions: non-periodic input (use clampedBSpline first).
BSplineSurface toSv(const Handle(Geom_BSplineSurface)& s);
Curve2 toSv(const Handle(Geom2d_BSplineCurve)& c);
Curve3 toSv(const Handle(Geom_BSplineCurve)& c);

/// Project → OpenCASCADE. Preconditions: isValid() holds.
Handle(Geom_BSplineSurface) toOcct(const BSplineSurface& s);
Handle(Geom_BSplineCurve) toOcct(const Curve3& c);
Handle(Geom2d_BSplineCurve) toOcct(const Curve2& c);

}  // namespace sv::occ::detail
