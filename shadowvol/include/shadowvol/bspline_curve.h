#pragma once
/// \file bspline_curve.h
/// Rational B-spline curves in homogeneous form, 2D (pcurves, uv curves) and 3D.
#include <glm/glm.hpp>
#include <glm/ext/vector_double1.hpp>
#include <utility>
#include <vector>

namespace sv {

/// A clamped, possibly rational B-spline curve. Poles are stored homogeneously:
/// Pw_i = (w_i·P_i, w_i). Non-rational curves have every weight 1 and rational == false.
template <int Dim>
struct BSplineCurve {
  using Point = glm::vec<Dim, double>;
  using HPoint = glm::vec<Dim + 1, double>;

  int degree = 0;
  std::vector<double> knots;  ///< clamped, size = poles.size() + degree + 1
  std::vector<HPoint> poles;  ///< homogeneous poles
  bool rational = false;

  /// Build from Cartesian poles and optional weights (empty = all 1).
  static BSplineCurve fromPoles(int degree, std::vector<double> knots, const std::vector<Point>& points,
                                const std::vector<double>& weights = {});

  int poleCount() const { return static_cast<int>(poles.size()); }
  double firstParam() const { return knots[degree]; }
  double lastParam() const { return knots[knots.size() - degree - 1]; }
  Point pole(int i) const;
  double weight(int i) const { return poles[i][Dim]; }

  /// True iff the knot vector is clamped and valid, every coordinate finite, every weight > 0.
  bool isValid() const;

  /// Point at t (t is clamped to the parameter range).
  Point eval(double t) const;
  /// Derivatives C^(k)(t) for k = 0..d (d ≤ 2 is what the project needs; any d works),
  /// rational ones by NURBS Book A4.2.
  std::vector<Point> derivs(double t, int d) const;
};

using Curve1 = BSplineCurve<1>;  ///< scalar curves, e.g. g(t) of Eq. 5
using Curve2 = BSplineCurve<2>;
using Curve3 = BSplineCurve<3>;

/// Insert the knot t r times (NURBS Book A5.1); the curve is unchanged as a point set and
/// parameterisation.
template <int Dim>
BSplineCurve<Dim> insertKnot(const BSplineCurve<Dim>& c, double t, int r = 1);

/// Split at t (strictly inside the range) into [first, t] and [t, last].
template <int Dim>
std::pair<BSplineCurve<Dim>, BSplineCurve<Dim>> splitCurve(const BSplineCurve<Dim>& c, double t);

/// Bézier segments, one per non-empty knot span, each a clamped curve on its own span.
template <int Dim>
std::vector<BSplineCurve<Dim>> bezierSegments(const BSplineCurve<Dim>& c);

/// Raise the degree by t ≥ 0 (exactly: the same curve). Continuity at interior knots is
/// preserved by keeping each knot's multiplicity m as m + t.
template <int Dim>
BSplineCurve<Dim> elevateDegree(const BSplineCurve<Dim>& c, int t);

/// Restrict to [a, b] ⊂ range (both ends clamped).
template <int Dim>
BSplineCurve<Dim> restrictCurve(const BSplineCurve<Dim>& c, double a, double b);

/// Reparameterise linearly onto [a, b].
template <int Dim>
BSplineCurve<Dim> reparameterize(const BSplineCurve<Dim>& c, double a, double b);

/// Reverse the direction of traversal on the same range.
template <int Dim>
BSplineCurve<Dim> reverseCurve(const BSplineCurve<Dim>& c);

/// Join curves of one degree end to end (each part's end is the next one's start) into one
/// curve on which part k runs over [b[k], b[k+1]] (linearly reparameterised); junctions get
/// full multiplicity (C0 in the parameter). Rational parts are scaled so that the poles at a
/// junction coincide homogeneously (scaling all weights leaves a rational curve unchanged).
template <int Dim>
BSplineCurve<Dim> joinCurves(const std::vector<BSplineCurve<Dim>>& parts, const std::vector<double>& b);

}  // namespace sv
