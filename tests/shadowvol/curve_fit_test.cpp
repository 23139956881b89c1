// Tests of curve_fit.h (the "data reduction" of section 3.1): a least-squares fit with the knots
// and the degree of the curve the data were sampled from reproduces that curve (its poles, to
// rounding); chord parameters of points on a line are their arc lengths; averaged knots are
// clamped and give every span data (Schoenberg–Whitney).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shadowvol/curve_fit.h"

namespace sv {
namespace {

constexpr double kExact = 1e-10;
constexpr int kSeeds = 40;

TEST(CurveFit, FitWithTheSourceKnotsReproducesTheCurve) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> X(-2, 2);
    std::uniform_int_distribution<int> D(1, 5), S(1, 4);
    const int p = D(rng), spans = S(rng);
    std::vector<double> knots(p + 1, 0.0);
    for (int k = 1; k < spans; ++k) knots.push_back(static_cast<double>(k) / spans);
    knots.insert(knots.end(), p + 1, 1.0);
    const int nPoles = static_cast<int>(knots.size()) - p - 1;
    std::vector<glm::dvec3> poles(nPoles);
    for (auto& q : poles) q = {X(rng), X(rng), X(rng)};
    const Curve3 source = Curve3::fromPoles(p, knots, poles);
    // Data: 4 points per pole, at parameters jittered inside their stretch.
    const int m = 4 * nPoles;
    std::vector<double> t(m);
    std::vector<glm::dvec3> pts(m);
    std::uniform_real_distribution<double> J(0.1, 0.9);
    for (int k = 0; k < m; ++k) {
      t[k] = k == 0 ? 0.0 : k == m - 1 ? 1.0 : (k + J(rng) - 0.5) / (m - 1);
      pts[k] = source.eval(t[k]);
    }
    const Curve3 fit = fitLeastSquares<3>(pts, t, p, knots);
    ASSERT_EQ(fit.poleCount(), nPoles) << "seed " << seed;
    for (int i = 0; i < nPoles; ++i) EXPECT_LT(glm::length(fit.pole(i) - poles[i]), kExact) << "seed " << seed << " pole " << i;
  }
}

TEST(CurveFit, EndsInterpolateTheData) {
  // A cubic with one span fitted to points of a circle arc: not exact, but the ends are.
  std::vector<glm::dvec2> pts;
  std::vector<double> t;
  for (int k = 0; k <= 20; ++k) {
    const double a = 1.2 * k / 20;
    pts.push_back({std::cos(a), std::sin(a)});
    t.push_back(k / 20.0);
  }
  const Curve2 fit = fitLeastSquares<2>(pts, t, 3, {0, 0, 0, 0, 1, 1, 1, 1});
  EXPECT_LT(glm::length(fit.eval(0.0) - pts.front()), 1e-14);
  EXPECT_LT(glm::length(fit.eval(1.0) - pts.back()), 1e-14);
  // And it is close: a cubic approximates a 69° arc to about 1e-4 of its radius.
  for (size_t k = 0; k < pts.size(); ++k) EXPECT_LT(glm::length(fit.eval(t[k]) - pts[k]), 1e-3);
}

TEST(CurveFit, ChordParametersOfPointsOnALineAreTheirArcLengths) {
  const std::vector<glm::dvec3> pts{{0, 0, 0}, {1, 2, 2}, {1.5, 3, 3}, {3, 6, 6}};  // lengths 3, 1.5, 4.5
  const std::vector<double> t = chordParams<3>(pts);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[0], 0.0, 1e-15);
  EXPECT_NEAR(t[1], 3.0 / 9.0, 1e-15);
  EXPECT_NEAR(t[2], 4.5 / 9.0, 1e-15);
  EXPECT_NEAR(t[3], 1.0, 1e-15);
}

TEST(CurveFit, AveragedKnotsAreClampedAndEverySpanHoldsData) {
  std::vector<double> t;
  for (int k = 0; k <= 30; ++k) t.push_back(std::pow(k / 30.0, 2));  // uneven
  for (int p = 1; p <= 5; ++p)
    for (int n = p + 1; n <= 12; ++n) {
      const std::vector<double> U = averagedKnots(t, p, n);
      ASSERT_EQ(static_cast<int>(U.size()), n + p + 1) << "p " << p << " n " << n;
      for (int i = 0; i <= p; ++i) {
        EXPECT_EQ(U[i], 0.0);
        EXPECT_EQ(U[U.size() - 1 - i], 1.0);
      }
      for (size_t i = 1; i < U.size(); ++i) EXPECT_LE(U[i - 1], U[i]);
      // Every non-empty span [U_j, U_j+1) holds a parameter.
      for (size_t j = p; j + 1 < U.size() - p; ++j) {
        if (!(U[j + 1] > U[j])) continue;
        bool any = false;
        for (double x : t) any = any || (x >= U[j] && x <= U[j + 1]);
        EXPECT_TRUE(any) << "p " << p << " n " << n << " span " << j;
      }
    }
}

}  // namespace
}  // namespace sv
