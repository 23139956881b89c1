#pragma once
/// \file bspline_surface.h
/// Rational tensor-product B-spline surfaces in homogeneous form.
#include <glm/glm.hpp>
#include <utility>
#include <vector>

#include "shadowvol/box.h"
#include "shadowvol/bspline_curve.h"

namespace sv {

/// Position and partial derivatives up to second order at one (u, v).
struct SurfaceDerivs {
  glm::dvec3 S, Su, Sv, Suu, Suv, Svv;
};

/// A clamped, possibly rational tensor-product B-spline surface. Poles are homogeneous
/// (w·P, w) and stored row-major along u: pole(i, j) = poles[i * nv + j], i along u, j along v.
struct BSplineSurface {
  int degreeU = 0, degreeV = 0;
  std::vector<double> knotsU, knotsV;  ///< clamped; sizes nu + degreeU + 1 and nv + degreeV + 1
  int nu = 0, nv = 0;                  ///< pole counts along u and v
  std::vector<glm::dvec4> poles;       ///< homogeneous poles, nu * nv
  bool rational = false;

  /// Build from Cartesian poles (row-major along u) and optional weights (empty = all 1).
  static BSplineSurface fromPoles(int degreeU, int degreeV, std::vector<double> knotsU, std::vector<double> knotsV,
                                  int nu, int nv, const std::vector<glm::dvec3>& points,
                                  const std::vector<double>& weights = {});

  glm::dvec4& hpole(int i, int j) { return poles[static_cast<size_t>(i) * nv + j]; }
  const glm::dvec4& hpole(int i, int j) const { return poles[static_cast<size_t>(i) * nv + j]; }
  glm::dvec3 pole(int i, int j) const;
  double weight(int i, int j) const { return hpole(i, j).w; }

  double u0() const { return knotsU[degreeU]; }
  double u1() const { return knotsU[knotsU.size() - degreeU - 1]; }
  double v0() const { return knotsV[degreeV]; }
  double v1() const { return knotsV[knotsV.size() - degreeV - 1]; }

  /// True iff both knot vectors are clamped and valid, every coordinate finite, every weight > 0.
  bool isValid() const;

  /// Point at (u, v), clamped to the domain.
  glm::dvec3 eval(double u, double v) const;
  /// The homogeneous point (w·S, w) at (u, v): a polynomial in (u, v).
  glm::dvec4 evalHomogeneous(double u, double v) const;
  /// Position and derivatives to second order (NURBS Book A3.6, rational by A4.4).
  SurfaceDerivs derivs(double u, double v) const;
  /// Position and first derivatives only (Suu, Suv, Svv left zero): derivs() at a third of its cost.
  SurfaceDerivs firstDerivs(double u, double v) const;
  /// Unnormalised normal Su × Sv (Eq. 1).
  glm::dvec3 normal(double u, double v) const;

  /// Box of the Cartesian poles (contains the surface for positive weights: convex hull).
  Box poleBox() const;
};

/// Insert the knot u (or v) r times (NURBS Book A5.3 by rows/columns of A5.1).
BSplineSurface insertKnotU(const BSplineSurface& s, double u, int r = 1);
BSplineSurface insertKnotV(const BSplineSurface& s, double v, int r = 1);

/// Split at an interior u (or v) into the two halves.
std::pair<BSplineSurface, BSplineSurface> splitSurfaceU(const BSplineSurface& s, double u);
std::pair<BSplineSurface, BSplineSurface> splitSurfaceV(const BSplineSurface& s, double v);

/// Raise the degree by tu along u and tv along v (exact; multiplicities grow with the degree).
BSplineSurface elevateDegree(const BSplineSurface& s, int tu, int tv);

/// The iso-parametric curve v ↦ S(u, v) at a fixed u (exact: knot insertion to full
/// multiplicity, then one column of poles), and u ↦ S(u, v) at a fixed v.
BSplineCurve<3> isoCurveAtU(const BSplineSurface& s, double u);
BSplineCurve<3> isoCurveAtV(const BSplineSurface& s, double v);

/// Transpose the parameters: result(v, u) = s(u, v).
BSplineSurface transposeSurface(const BSplineSurface& s);

}  // namespace sv
