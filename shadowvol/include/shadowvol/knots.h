#pragma once
/// \file knots.h
/// Knot vectors and B-spline basis functions (The NURBS Book, chapter 2).
#include <vector>

namespace sv {

/// Index of the knot span [U[k], U[k+1]) holding t, for a clamped knot vector of a basis of
/// degree p with n+1 functions (NURBS Book A2.1). t at the end maps to the last non-empty span.
int findSpan(int n, int p, double t, const std::vector<double>& U);

/// Non-zero basis functions and their derivatives up to order d at t in span k
/// (NURBS Book A2.3). ders[r*(p+1) + j] = r-th derivative of N_{k-p+j,p}(t). d ≤ p is not required:
/// derivatives above p are zero.
void basisDerivs(int k, double t, int p, int d, const std::vector<double>& U, std::vector<double>& ders);

/// True iff U is non-decreasing, clamped (first and last knot repeated p+1 times) and has
/// nPoles + p + 1 entries; finite everywhere.
bool isClampedKnotVector(const std::vector<double>& U, int p, int nPoles);

/// The distinct knot values of U, in increasing order.
std::vector<double> distinctKnots(const std::vector<double>& U);

/// Multiplicity of the knot value t in U (0 if absent), comparing with a relative tolerance.
int knotMultiplicity(const std::vector<double>& U, double t);

/// t moved onto an existing knot of U when within the knot tolerance (so insertion never makes
/// near-duplicate knots); otherwise t itself.
double snapToKnot(const std::vector<double>& U, double t);

/// Binomial coefficient C(n, k) as a double (exact for the degrees used here).
double binomial(int n, int k);

}  // namespace sv
