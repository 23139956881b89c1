// Tests of sv::BSplineCurve: derivatives against finite differences, and the exact operations
// (insertion, split, Bézier segments, elevation, reversal) against the original curve.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/bspline_curve.h"
#include "shadowvol/knots.h"

namespace sv {
namespace {

constexpr double kFdStep = 1e-5;   // relative to the parameter range
constexpr double kFdRel = 1e-6;    // O(h²) central differences
constexpr double kExactRel = 1e-12;
constexpr double kRemovalRel = 1e-9;  // knot removal after elevation (A5.8) rounds a little more
constexpr int kSeeds = 80;

template <int Dim>
double scaleOf(const BSplineCurve<Dim>& c) {
  double m = 0;
  for (int i = 0; i < c.poleCount(); ++i) m = std::max(m, glm::length(c.pole(i)));
  return std::max(m, 1.0);
}

template <int Dim>
void checkCurves(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> D(1, 7);
  const auto c = test::randomCurve<Dim>(rng, D(rng), seed % 2 == 1);
  ASSERT_TRUE(c.isValid()) << "seed " << seed;
  const double sc = scaleOf(c);
  std::uniform_real_distribution<double> T(c.firstParam(), c.lastParam());
  const double h = kFdStep * (c.lastParam() - c.firstParam());
  // Derivatives against central differences, away from knots.
  for (int k = 0; k < 20; ++k) {
    double t = T(rng);
    bool near = false;
    for (double x : c.knots) near = near || std::abs(t - x) < 10 * h;
    if (near) continue;
    const auto d = c.derivs(t, 2);
    const auto dp = c.derivs(t + h, 1), dm = c.derivs(t - h, 1);
    const auto fd1 = (c.eval(t + h) - c.eval(t - h)) / (2 * h);
    const auto fd2 = (dp[1] - dm[1]) / (2 * h);
    const double s1 = std::max(glm::length(d[1]), sc), s2 = std::max(glm::length(d[2]), s1);
    ASSERT_LE(glm::length(d[1] - fd1), kFdRel * s1) << "seed " << seed;
    ASSERT_LE(glm::length(d[2] - fd2), kFdRel * s2) << "seed " << seed;
  }
  const double t = T(rng);
  const auto ins = insertKnot(c, t, 2);
  const auto [L, R] = splitCurve(c, t);
  const auto segs = bezierSegments(c);
  const auto e = elevateDegree(c, 2);
  const auto rev = reverseCurve(c);
  ASSERT_TRUE(L.isValid() && R.isValid() && e.isValid() && ins.isValid()) << "seed " << seed;
  EXPECT_EQ(static_cast<int>(segs.size()), static_cast<int>(distinctKnots(c.knots).size()) - 1);
  for (double x : distinctKnots(c.knots))
    if (x > c.firstParam() && x < c.lastParam()) {
      EXPECT_EQ(knotMultiplicity(e.knots, x), knotMultiplicity(c.knots, x) + 2);
    }
  for (int k = 0; k < 40; ++k) {
    const double s = T(rng);
    const auto P = c.eval(s);
    ASSERT_LE(glm::length(ins.eval(s) - P), kExactRel * sc) << "seed " << seed;
    ASSERT_LE(glm::length((s <= t ? L : R).eval(s) - P), kExactRel * sc) << "seed " << seed;
    ASSERT_LE(glm::length(e.eval(s) - P), kRemovalRel * sc) << "seed " << seed;
    ASSERT_LE(glm::length(rev.eval(c.firstParam() + c.lastParam() - s) - P), kExactRel * sc) << "seed " << seed;
    for (const auto& g : segs)
      if (s >= g.firstParam() && s <= g.lastParam()) {
        ASSERT_LE(glm::length(g.eval(s) - P), kExactRel * sc) << "seed " << seed;
        EXPECT_EQ(g.poleCount(), g.degree + 1);
      }
  }
}

TEST(BSplineCurve, Curves1D) { for (uint64_t s = 1; s <= kSeeds; ++s) checkCurves<1>(s); }
TEST(BSplineCurve, Curves2D) { for (uint64_t s = 1; s <= kSeeds; ++s) checkCurves<2>(s); }
TEST(BSplineCurve, Curves3D) { for (uint64_t s = 1; s <= kSeeds; ++s) checkCurves<3>(s); }

TEST(BSplineCurve, HighDegreeFifteen) {
  std::mt19937_64 rng(15);
  const auto c = test::randomCurve<3>(rng, 15, true);
  ASSERT_TRUE(c.isValid());
  const auto e = elevateDegree(c, 1);
  for (int k = 0; k <= 20; ++k) {
    const double t = c.firstParam() + (c.lastParam() - c.firstParam()) * k / 20;
    EXPECT_LE(glm::length(e.eval(t) - c.eval(t)), kRemovalRel * scaleOf(c));
  }
}

TEST(BSplineCurve, CircleIsExactlyRational) {
  // Quarter circle: poles (1,0), (1,1), (0,1), weights 1, √2/2, 1. An analytic oracle.
  const double w = std::sqrt(0.5);
  const Curve2 c = Curve2::fromPoles(2, {0, 0, 0, 1, 1, 1}, {{1, 0}, {1, 1}, {0, 1}}, {1, w, 1});
  for (int k = 0; k <= 50; ++k) {
    const auto d = c.derivs(k / 50.0, 2);
    EXPECT_NEAR(glm::length(d[0]), 1.0, kExactRel);
    EXPECT_NEAR(glm::dot(d[0], d[1]), 0.0, 1e-12 * glm::length(d[1]));  // tangent ⟂ radius
    // Curvature of a unit circle is 1: |x'y'' − y'x''| / |c'|³.
    const double kappa = std::abs(d[1].x * d[2].y - d[1].y * d[2].x) / std::pow(glm::length(d[1]), 3);
    EXPECT_NEAR(kappa, 1.0, 1e-10);
  }
}

}  // namespace
}  // namespace sv
