// Tests of sv::signChangeRoots and sv::bernsteinProduct (bernstein_roots.h) against polynomials
// whose roots are known: each is built from its roots in the power basis, converted to Bernstein
// form by the basis-change formula (independent of the code under test), and the roots found
// must be the roots it was built from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "shadowvol/bernstein_roots.h"

namespace sv {
namespace {

constexpr double kParamTol = 1e-13;  // asked of signChangeRoots, relative to b − a
constexpr double kRootTol = 1e-10;   // accepted distance to the true root (simple roots)
constexpr int kSeeds = 200;

double binom(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// Monomial coefficients (ascending powers of s) of Π (s − r_i).
std::vector<double> fromRoots(const std::vector<double>& roots) {
  std::vector<double> a{1.0};
  for (double r : roots) {
    std::vector<double> next(a.size() + 1, 0.0);
    for (size_t i = 0; i < a.size(); ++i) {
      next[i + 1] += a[i];
      next[i] -= r * a[i];
    }
    a = next;
  }
  return a;
}

/// Power basis on [0, 1] → Bernstein: c_i = Σ_{j ≤ i} C(i, j) / C(n, j) a_j.
std::vector<double> toBernstein(const std::vector<double>& a) {
  const int n = static_cast<int>(a.size()) - 1;
  std::vector<double> c(n + 1, 0.0);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= i; ++j) c[i] += binom(i, j) / binom(n, j) * a[j];
  return c;
}

double evalPower(const std::vector<double>& a, double s) {
  double v = 0;
  for (size_t i = a.size(); i-- > 0;) v = v * s + a[i];
  return v;
}

Bernstein1 polynomial(const std::vector<double>& rootsLocal, double a = 0, double b = 1) {
  Bernstein1 f;
  f.c = toBernstein(fromRoots(rootsLocal));
  f.err.assign(f.c.size(), 0.0);
  f.a = a;
  f.b = b;
  return f;
}

TEST(BernsteinRoots, ThreeSimpleRootsOnTheUnitInterval) {
  const std::vector<double> roots{0.2, 0.5, 0.9};
  const auto found = signChangeRoots(polynomial(roots), kParamTol);
  ASSERT_EQ(found.size(), roots.size());
  for (size_t i = 0; i < roots.size(); ++i) EXPECT_NEAR(found[i], roots[i], kRootTol);
}

TEST(BernsteinRoots, RootsOnAnIntervalOtherThanTheUnitOne) {
  // Roots at local 0.25 and 0.75 of [2, 6]: t = 3 and t = 5.
  const auto found = signChangeRoots(polynomial({0.25, 0.75}, 2.0, 6.0), kParamTol);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0], 3.0, 4 * kRootTol);
  EXPECT_NEAR(found[1], 5.0, 4 * kRootTol);
}

/// The polynomial with the rounding bound its callers give (casting.cpp: 64 ε times the largest
/// coefficient): a touch of the axis is decided by the bound, not by the rounding of evaluation.
Bernstein1 bounded(const std::vector<double>& rootsLocal) {
  Bernstein1 f = polynomial(rootsLocal);
  double mag = 0;
  for (double v : f.c) mag = std::max(mag, std::abs(v));
  f.err.assign(f.c.size(), 64 * 1.1102230246251565e-16 * mag);
  return f;
}

TEST(BernsteinRoots, EvenMultiplicityIsNoSignChange) {
  EXPECT_TRUE(signChangeRoots(bounded({0.5, 0.5}), kParamTol).empty());
  // A double root beside a simple one: only the simple one changes the sign.
  const auto found = signChangeRoots(bounded({0.3, 0.3, 0.7}), kParamTol);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0], 0.7, kRootTol);
  // A triple root changes the sign (odd multiplicity), found to the cube root of the rounding.
  const auto triple = signChangeRoots(bounded({0.4, 0.4, 0.4}), kParamTol);
  ASSERT_EQ(triple.size(), 1u);
  EXPECT_NEAR(triple[0], 0.4, 1e-4);
}

TEST(BernsteinRoots, NoRootsInsideTheInterval) {
  EXPECT_TRUE(signChangeRoots(polynomial({-0.5, 1.5, 2.0}), kParamTol).empty());
  Bernstein1 constant;
  constant.c = {1.0, 1.0, 1.0};
  constant.err.assign(3, 0.0);
  EXPECT_TRUE(signChangeRoots(constant, kParamTol).empty());
}

TEST(BernsteinRoots, RoundingBoundsBelowTheCoefficientsKeepTheRoot) {
  Bernstein1 f = polynomial({0.5});  // coefficients −0.5, 0.5
  f.err = {1e-3, 1e-3};
  const auto found = signChangeRoots(f, kParamTol);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0], 0.5, kRootTol);
}

TEST(BernsteinRoots, APolynomialWithinItsBoundOfZeroHasNoCertainSignChange) {
  Bernstein1 zero;
  zero.c = {1e-20, -1e-20, 1e-20};
  zero.err = {1e-16, 1e-16, 1e-16};
  EXPECT_TRUE(signChangeRoots(zero, kParamTol).empty());
}

TEST(BernsteinRoots, SeededRandomSimpleRoots) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> D(1, 7);
    std::uniform_real_distribution<double> U(0.02, 0.98);
    const int n = D(rng);
    std::vector<double> roots;
    while (static_cast<int>(roots.size()) < n) {
      const double r = U(rng);
      if (std::all_of(roots.begin(), roots.end(), [&](double q) { return std::abs(q - r) > 0.05; })) roots.push_back(r);
    }
    std::sort(roots.begin(), roots.end());
    // Two roots outside [0, 1] as well, which must not be reported.
    std::vector<double> all = roots;
    all.push_back(-0.3);
    all.push_back(1.4);
    const auto found = signChangeRoots(polynomial(all), kParamTol);
    ASSERT_EQ(found.size(), roots.size()) << "seed " << seed;
    for (size_t i = 0; i < roots.size(); ++i) EXPECT_NEAR(found[i], roots[i], kRootTol) << "seed " << seed;
  }
}

TEST(BernsteinRoots, ProductAgreesWithTheProductOfValues) {
  const std::vector<double> pa = fromRoots({0.1, 0.6}), pb = fromRoots({0.3, 0.8, 1.2});
  const std::vector<double> prod = bernsteinProduct(toBernstein(pa), toBernstein(pb));
  ASSERT_EQ(prod.size(), 6u);
  Bernstein1 f;
  f.c = prod;
  f.err.assign(prod.size(), 0.0);
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0;
    EXPECT_NEAR(f.evalLocal(s), evalPower(pa, s) * evalPower(pb, s), 1e-14) << "s " << s;
  }
  // Its sign changes are the union of the factors' roots inside [0, 1].
  const auto found = signChangeRoots(f, kParamTol);
  const std::vector<double> expected{0.1, 0.3, 0.6, 0.8};
  ASSERT_EQ(found.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(found[i], expected[i], kRootTol);
}

TEST(BernsteinRoots, EvaluationAndDerivativeMatchThePowerBasis) {
  const std::vector<double> a = fromRoots({0.15, 0.45, 0.85});
  const Bernstein1 f = polynomial({0.15, 0.45, 0.85});
  // d/ds of the power-basis polynomial.
  std::vector<double> da(a.size() - 1);
  for (size_t i = 1; i < a.size(); ++i) da[i - 1] = static_cast<double>(i) * a[i];
  for (int k = 0; k <= 10; ++k) {
    const double s = k / 10.0;
    EXPECT_NEAR(f.evalLocal(s), evalPower(a, s), 1e-15);
    EXPECT_NEAR(f.derivLocal(s), evalPower(da, s), 1e-13);
  }
}

}  // namespace
}  // namespace sv
