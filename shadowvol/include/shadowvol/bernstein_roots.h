#pragma once
/// \file bernstein_roots.h
/// Real roots of a univariate polynomial in Bernstein form, with a rounding bound per
/// coefficient: subdivision (variation diminishing) to isolate, then safeguarded Newton.
#include <vector>

namespace sv {

/// A univariate polynomial Σ c_i B_i^n(s) on the parameter interval [a, b], with err_i a bound
/// on the absolute rounding error of c_i (may be all zero for exact data).
struct Bernstein1 {
  std::vector<double> c, err;
  double a = 0, b = 1;
  int degree() const { return static_cast<int>(c.size()) - 1; }
  double evalLocal(double s) const;                       ///< de Casteljau at s ∈ [0, 1]
  double eval(double t) const { return evalLocal((t - a) / (b - a)); }
  double derivLocal(double s) const;                      ///< d/ds at s
};

/// Parameters t ∈ (a, b) where the polynomial changes sign (odd-multiplicity roots), in
/// increasing order, each to within `paramTol` (relative to b − a). Roots of even multiplicity
/// (tangential touches) are not reported; sign changes closer together than paramTol merge.
/// Coefficients within their error bound of zero count as "no sign" and are resolved by
/// evaluation at the isolating interval's ends.
std::vector<double> signChangeRoots(const Bernstein1& f, double paramTol);

/// Product of two polynomials in Bernstein form on the same interval:
/// c_k = Σ_(i+j=k) C(m,i) C(n,j) / C(m+n,k) a_i b_j (degree m + n).
std::vector<double> bernsteinProduct(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace sv
