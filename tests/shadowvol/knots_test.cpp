// Tests of knots.h and knot_insertion.h against closed forms: with no interior knots the
// B-spline basis of degree p is the Bernstein basis C(p, i) tᶦ (1 − t)ᵖ⁻ᶦ, whose derivatives are
// written out by hand; the uniform quadratic basis has its known piecewise form; knot insertion
// leaves the curve unchanged at every parameter, and removing an inserted knot restores the poles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/knot_insertion.h"
#include "shadowvol/knots.h"

namespace sv {
namespace {

constexpr double kExact = 1e-13;

double bernstein(int p, int i, double t) { return binomial(p, i) * std::pow(t, i) * std::pow(1 - t, p - i); }

/// d/dt of the Bernstein basis: p (B_{i−1}^{p−1} − B_i^{p−1}).
double bernsteinDeriv(int p, int i, double t) {
  const double a = i >= 1 ? bernstein(p - 1, i - 1, t) : 0.0;
  const double b = i <= p - 1 ? bernstein(p - 1, i, t) : 0.0;
  return p * (a - b);
}

TEST(Knots, BinomialCoefficients) {
  EXPECT_EQ(binomial(0, 0), 1.0);
  EXPECT_EQ(binomial(5, 2), 10.0);
  EXPECT_EQ(binomial(15, 7), 6435.0);
  EXPECT_EQ(binomial(45, 22), 4116715363800.0);  // the fields' degrees reach 3·15 − 1
}

TEST(Knots, WithoutInteriorKnotsTheBasisIsBernstein) {
  for (int p = 1; p <= 7; ++p) {
    std::vector<double> U(p + 1, 0.0);
    U.insert(U.end(), p + 1, 1.0);
    for (int k = 0; k <= 10; ++k) {
      const double t = k / 10.0;
      const int span = findSpan(p, p, t, U);
      EXPECT_EQ(span, p) << "p " << p << " t " << t;
      std::vector<double> ders;
      basisDerivs(span, t, p, 1, U, ders);
      for (int j = 0; j <= p; ++j) {
        EXPECT_NEAR(ders[j], bernstein(p, j, t), kExact) << "p " << p << " j " << j << " t " << t;
        EXPECT_NEAR(ders[(p + 1) + j], bernsteinDeriv(p, j, t), 1e-11) << "p " << p << " j " << j << " t " << t;
      }
    }
  }
}

TEST(Knots, UniformQuadraticBasisHasItsPiecewiseForm) {
  // Knots 0,0,0,1,2,3,3,3: on [1, 2] the middle function N_2 is the uniform B-spline
  // 3/4 − (t − 1.5)², its neighbours (2 − t)²/2 and (t − 1)²/2.
  const std::vector<double> U{0, 0, 0, 1, 2, 3, 3, 3};
  const int n = 4;  // five functions: n + 1
  for (int k = 0; k <= 8; ++k) {
    const double t = 1 + k / 8.0 * 0.999;
    const int span = findSpan(n, 2, t, U);
    ASSERT_EQ(span, 3);
    std::vector<double> ders;
    basisDerivs(span, t, 2, 0, U, ders);
    EXPECT_NEAR(ders[0], 0.5 * (2 - t) * (2 - t), kExact);
    EXPECT_NEAR(ders[1], 0.75 - (t - 1.5) * (t - 1.5), kExact);
    EXPECT_NEAR(ders[2], 0.5 * (t - 1) * (t - 1), kExact);
  }
  EXPECT_EQ(findSpan(n, 2, 3.0, U), 4);  // the end maps to the last non-empty span
  EXPECT_EQ(findSpan(n, 2, 0.0, U), 2);
}

TEST(Knots, DistinctKnotsMultiplicityAndClamping) {
  const std::vector<double> U{0, 0, 0, 0.5, 0.5, 1, 1, 1};
  EXPECT_EQ(distinctKnots(U), (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(knotMultiplicity(U, 0.5), 2);
  EXPECT_EQ(knotMultiplicity(U, 0.0), 3);
  EXPECT_EQ(knotMultiplicity(U, 0.25), 0);
  EXPECT_TRUE(isClampedKnotVector(U, 2, 5));
  EXPECT_FALSE(isClampedKnotVector(U, 2, 4));                          // wrong count
  EXPECT_FALSE(isClampedKnotVector({0, 0, 0.5, 1, 1, 1}, 2, 3));        // not clamped at 0
  EXPECT_FALSE(isClampedKnotVector({0, 0, 0, 0.7, 0.5, 1, 1, 1}, 2, 5));  // decreasing
  EXPECT_EQ(snapToKnot(U, 0.5 + 1e-15), 0.5);
  EXPECT_EQ(snapToKnot(U, 0.3), 0.3);
}

TEST(KnotInsertion, InsertionKeepsTheCurveAndRemovalRestoresThePoles) {
  for (int seed = 1; seed <= 30; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> X(-1, 1), W(0.5, 2.0), T(0.05, 0.95);
    std::uniform_int_distribution<int> D(1, 5);
    const int p = D(rng);
    std::vector<double> U(p + 1, 0.0);
    U.push_back(0.5);
    U.insert(U.end(), p + 1, 1.0);
    const int n = static_cast<int>(U.size()) - p - 1;
    std::vector<glm::dvec3> pts(n);
    std::vector<double> w(n);
    for (int i = 0; i < n; ++i) pts[i] = {X(rng), X(rng), X(rng)}, w[i] = W(rng);
    const Curve3 c = Curve3::fromPoles(p, U, pts, w);
    double t = T(rng);
    if (std::abs(t - 0.5) < 0.01) t += 0.05;
    const int r = std::uniform_int_distribution<int>(1, p)(rng);
    Curve3 d = c;
    insertKnotSequence(p, d.knots, d.poles, t, r);
    ASSERT_EQ(d.poleCount(), c.poleCount() + r) << "seed " << seed;
    for (int k = 0; k <= 40; ++k) {
      const double x = k / 40.0;
      EXPECT_LT(glm::length(d.eval(x) - c.eval(x)), 1e-13) << "seed " << seed << " x " << x;
    }
    const int removed = removeKnotSequence(p, d.knots, d.poles, t, r);
    EXPECT_EQ(removed, r) << "seed " << seed;
    ASSERT_EQ(d.poleCount(), c.poleCount()) << "seed " << seed;
    for (int i = 0; i < n; ++i) EXPECT_LT(glm::length(d.poles[i] - c.poles[i]), 1e-11) << "seed " << seed;
  }
}

}  // namespace
}  // namespace sv
