#pragma once
/// \file elementary_reparam.h
/// The parameter of an elementary surface's B-spline (private to the bridge).
///
/// GeomConvert turns a cylinder, cone, sphere or torus into a rational B-spline whose angular
/// directions are circular arcs of at most 150° per span (Convert_*ToBSplineSurface): the
/// B-spline's parameter s equals the angle θ only at the knots. Within a span the half-angle
/// tangent x = tan((θ − θ_k)/2) is a Möbius function of the span's local parameter τ (a
/// rational quadratic parameterises its circle projectively), x = pτ/(1 + rτ), so
/// τ = x/(p − rx) gives s = σ(θ) exactly. Linear directions (the generatrix of a cylinder or
/// cone) are affine. σ maps the face's own pcurves onto the B-spline, which convertShape then
/// fits (pcurve_fit.h) in place of NurbsConvert's projections.
#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Pnt2d.hxx>

#include <memory>
#include <vector>

namespace sv::occ::detail {

class ElementaryReparam {
 public:
  /// σ for `converted`, the B-spline of the elementary surface `original` (both in model
  /// space), or null when `original` is not a cylinder, cone, sphere or torus or when σ does not
  /// reproduce the surface within `tolerance` at the points checked over [u0, u1] × [v0, v1]
  /// (the face's uv bounds on `original`). Callers run this inside guarded().
  static std::shared_ptr<const ElementaryReparam> make(const Handle(Geom_Surface)& original,
                                                       const Handle(Geom_BSplineSurface)& converted, double u0,
                                                       double u1, double v0, double v1, double tolerance);

  /// The B-spline's (s, w) of the original surface's (u, v): S_bs(σ(u, v)) = S(u, v). An
  /// angle outside the converted range is brought into it by whole periods first.
  gp_Pnt2d map(const gp_Pnt2d& uv) const;

  /// The original parameters where σ's pieces meet (the angles at the B-spline's interior
  /// knots; none for a linear direction), per direction (0: u, 1: v).
  const std::vector<double>& breaks(int direction) const { return dirs_[direction].theta; }

 private:
  /// One direction: angular (circular spans) or affine.
  struct Direction {
    bool angular = false;
    double period = 0;               ///< 2π for angular directions that are periodic, else 0
    std::vector<double> s, theta;    ///< knots of the B-spline and their angles (angular)
    std::vector<double> p, r;        ///< each span's Möbius coefficients (angular)
    double a = 0, b = 1;             ///< s = a + b·θ (affine)
    double map(double theta) const;
  };
  Direction dirs_[2];
};

}  // namespace sv::occ::detail
