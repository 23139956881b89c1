#pragma once
/// \file surface_area.h
/// Internal: surface area of regions of a face's (u, v) domain by Green's theorem.
///
/// For a region D with boundary ∂D (counter-clockwise), with J = |Su × Sv|,
///   area(D) = ∬_D J du dv = ∮_∂D G dv,   G(u, v) = ∫_{u0}^{u} J(s, v) ds   (∂G/∂u = J),
/// or, integrating along v instead, = −∮_∂D H du with H(u, v) = ∫_{v0}^{v} J(u, s) ds.
/// Both integrals are adaptive Gauss–Kronrod 7/15, split at the knots of the surface (inner)
/// and of the boundary curve (outer), where the integrands are smooth.
#include <glm/vec2.hpp>
#include <functional>
#include <utility>
#include <vector>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/bspline_surface.h"

namespace sv::detail {

class GreenArea {
 public:
  GreenArea(const BSplineSurface& s, double rel);
  /// ∮ contribution of the curve (its whole range, in its own direction).
  double curve(const Curve2& c) const;
  /// Contribution of the straight (u, v) segment from a to b (closes gaps between stretches).
  double segment(glm::dvec2 a, glm::dvec2 b) const;
  /// The same two for the (u, v) area (J = 1): ∮ u dv.
  static double uvCurve(const Curve2& c);
  static double uvSegment(glm::dvec2 a, glm::dvec2 b) { return 0.5 * (a.x + b.x) * (b.y - a.y); }

 private:
  double jac(double u, double v) const;
  std::vector<double> breaksOf(const Curve2& c) const;
  double inner(double u, double v) const;
  double innerByBasis(double u, double v) const;  ///< the same with BSplineSurface::normal
  const BSplineSurface& s_;
  double rel_;
  std::vector<double> uk_, vk_;
  bool alongU_ = true;
  double scale_ = 1;
};

/// The n-point Gauss–Legendre rule on [−1, 1]: (node, weight), nodes ascending.
std::vector<std::pair<double, double>> gaussLegendre(int n);

/// Adaptive Gauss–Kronrod 7/15 of f over [a, b] to |error| ≤ eps·|result| + absEps.
double gaussKronrod(const std::function<double(double)>& f, double a, double b, double eps, double absEps);

}  // namespace sv::detail
