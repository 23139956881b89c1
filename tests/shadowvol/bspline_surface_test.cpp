// Tests of sv::BSplineSurface: evaluation against Cox–de Boor, derivatives against finite
// differences, knot insertion, splitting, degree elevation and Bézier extraction — all on
// seeded random surfaces of degrees 1–7, rational and polynomial.
#include <gtest/gtest.h>

#include <random>

#include "oracle.h"
#include "random_surfaces.h"
#include "shadowvol/bezier_extraction.h"
#include "shadowvol/bspline_surface.h"
#include "shadowvol/knots.h"

namespace sv {
namespace {

/// Evaluation agrees with the naive oracle to this, relative to the pole box diagonal.
constexpr double kEvalRel = 1e-12;
/// Central differences with step kFdStep (relative to the domain) are accurate to O(h²);
/// derivatives must agree to kFdRel relative to the derivative scale.
constexpr double kFdStep = 1e-5;
constexpr double kFdRel = 1e-6;
/// Exact operations (insertion, split, elevation, extraction) preserve the surface to this.
constexpr double kExactRel = 1e-12;
constexpr int kSeeds = 60;

struct Case {
  BSplineSurface s;
  double scale;  // pole box diagonal
};

Case makeCase(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> D(1, 7);
  const int p = D(rng), q = D(rng);
  const bool rational = (seed % 2) == 1;
  BSplineSurface s = test::randomSurface(rng, p, q, rational);
  return {s, s.poleBox().diagonal()};
}

/// Random (u, v) at least `margin` (relative to the domain) away from every knot line, so
/// finite differences never straddle a reduced-continuity knot.
std::pair<double, double> awayFromKnots(std::mt19937_64& rng, const BSplineSurface& s, double margin) {
  std::uniform_real_distribution<double> U(s.u0(), s.u1()), V(s.v0(), s.v1());
  for (;;) {
    const double u = U(rng), v = V(rng);
    bool ok = true;
    for (double k : s.knotsU) ok = ok && std::abs(u - k) > margin * (s.u1() - s.u0());
    for (double k : s.knotsV) ok = ok && std::abs(v - k) > margin * (s.v1() - s.v0());
    if (ok) return {u, v};
  }
}

TEST(BSplineSurface, EvaluationMatchesCoxDeBoor) {
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Case c = makeCase(seed);
    ASSERT_TRUE(c.s.isValid()) << "seed " << seed;
    std::mt19937_64 rng(seed * 7919);
    std::uniform_real_distribution<double> U(c.s.u0(), c.s.u1()), V(c.s.v0(), c.s.v1());
    for (int k = 0; k < 50; ++k) {
      const double u = U(rng), v = V(rng);
      const glm::dvec3 a = c.s.eval(u, v), b = test::naiveEval(c.s, u, v);
      ASSERT_LE(glm::length(a - b), kEvalRel * c.scale) << "seed " << seed << " u " << u << " v " << v;
      ASSERT_LE(glm::length(c.s.derivs(u, v).S - b), kEvalRel * c.scale) << "seed " << seed;
    }
    // Corners are the corner poles of a clamped surface.
    ASSERT_LE(glm::length(c.s.eval(c.s.u1(), c.s.v1()) - c.s.pole(c.s.nu - 1, c.s.nv - 1)), kEvalRel * c.scale)
        << "seed " << seed;
  }
}

TEST(BSplineSurface, DerivativesMatchFiniteDifferences) {
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Case c = makeCase(seed);
    std::mt19937_64 rng(seed * 104729);
    const double hu = kFdStep * (c.s.u1() - c.s.u0()), hv = kFdStep * (c.s.v1() - c.s.v0());
    for (int k = 0; k < 20; ++k) {
      const auto [u, v] = awayFromKnots(rng, c.s, 10 * kFdStep);
      const SurfaceDerivs D = c.s.derivs(u, v);
      const SurfaceDerivs Dup = c.s.derivs(u + hu, v), Dum = c.s.derivs(u - hu, v);
      const SurfaceDerivs Dvp = c.s.derivs(u, v + hv), Dvm = c.s.derivs(u, v - hv);
      const glm::dvec3 Su = (c.s.eval(u + hu, v) - c.s.eval(u - hu, v)) / (2 * hu);
      const glm::dvec3 Sv = (c.s.eval(u, v + hv) - c.s.eval(u, v - hv)) / (2 * hv);
      const glm::dvec3 Suu = (Dup.Su - Dum.Su) / (2 * hu), Svv = (Dvp.Sv - Dvm.Sv) / (2 * hv);
      const glm::dvec3 Suv = (Dvp.Su - Dvm.Su) / (2 * hv), Svu = (Dup.Sv - Dum.Sv) / (2 * hu);
      const double s1 = std::max({glm::length(D.Su), glm::length(D.Sv), c.scale});
      const double s2 = std::max({glm::length(D.Suu), glm::length(D.Svv), glm::length(D.Suv), s1});
      ASSERT_LE(glm::length(D.Su - Su), kFdRel * s1) << "seed " << seed;
      ASSERT_LE(glm::length(D.Sv - Sv), kFdRel * s1) << "seed " << seed;
      ASSERT_LE(glm::length(D.Suu - Suu), kFdRel * s2) << "seed " << seed;
      ASSERT_LE(glm::length(D.Svv - Svv), kFdRel * s2) << "seed " << seed;
      ASSERT_LE(glm::length(D.Suv - Suv), kFdRel * s2) << "seed " << seed;
      ASSERT_LE(glm::length(D.Suv - Svu), kFdRel * s2) << "seed " << seed;
      // firstDerivs (the renderer's Newton) against the same differences of eval.
      const SurfaceDerivs F = c.s.firstDerivs(u, v);
      ASSERT_LE(glm::length(F.S - c.s.eval(u, v)), kEvalRel * c.scale) << "seed " << seed;
      ASSERT_LE(glm::length(F.Su - Su), kFdRel * s1) << "seed " << seed;
      ASSERT_LE(glm::length(F.Sv - Sv), kFdRel * s1) << "seed " << seed;
    }
  }
}

/// Max distance between two parameterisations over the same domain, sampled on a grid.
double maxDeviation(const BSplineSurface& a, const BSplineSurface& b, int n = 13) {
  double m = 0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double u = a.u0() + (a.u1() - a.u0()) * i / n, v = a.v0() + (a.v1() - a.v0()) * j / n;
      m = std::max(m, glm::length(a.eval(u, v) - b.eval(u, v)));
    }
  return m;
}

TEST(BSplineSurface, KnotInsertionSplitAndElevationPreserveTheSurface) {
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Case c = makeCase(seed);
    std::mt19937_64 rng(seed * 31337);
    std::uniform_real_distribution<double> U(c.s.u0(), c.s.u1()), V(c.s.v0(), c.s.v1());
    const double u = U(rng), v = V(rng);
    const BSplineSurface iu = insertKnotU(c.s, u, 2), iv = insertKnotV(c.s, v, 1);
    ASSERT_TRUE(iu.isValid()) << "seed " << seed;
    ASSERT_LE(maxDeviation(c.s, iu), kExactRel * c.scale) << "seed " << seed;
    ASSERT_LE(maxDeviation(c.s, iv), kExactRel * c.scale) << "seed " << seed;

    const auto [L, R] = splitSurfaceU(c.s, u);
    ASSERT_TRUE(L.isValid() && R.isValid()) << "seed " << seed;
    EXPECT_DOUBLE_EQ(L.u1(), u);
    EXPECT_DOUBLE_EQ(R.u0(), u);
    for (int k = 0; k < 20; ++k) {
      const double uu = U(rng), vv = V(rng);
      const BSplineSurface& h = uu <= u ? L : R;
      ASSERT_LE(glm::length(h.eval(uu, vv) - c.s.eval(uu, vv)), kExactRel * c.scale) << "seed " << seed;
    }
    const BSplineSurface e = elevateDegree(c.s, 1, 2);
    ASSERT_TRUE(e.isValid()) << "seed " << seed;
    EXPECT_EQ(e.degreeU, c.s.degreeU + 1);
    EXPECT_EQ(e.degreeV, c.s.degreeV + 2);
    // Continuity is kept: each interior knot's multiplicity grows exactly by the elevation.
    for (double k : distinctKnots(c.s.knotsU))
      if (k > c.s.u0() && k < c.s.u1()) {
        EXPECT_EQ(knotMultiplicity(e.knotsU, k), knotMultiplicity(c.s.knotsU, k) + 1) << "seed " << seed;
      }
    ASSERT_LE(maxDeviation(c.s, e), 1e3 * kExactRel * c.scale) << "seed " << seed;  // knot removal rounds a little
  }
}

TEST(BSplineSurface, BezierExtractionReproducesTheSurface) {
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Case c = makeCase(seed);
    const PatchGrid<glm::dvec4> g = bezierPatches(c.s);
    ASSERT_EQ(g.spansU(), static_cast<int>(distinctKnots(c.s.knotsU).size()) - 1);
    std::mt19937_64 rng(seed * 65537);
    std::uniform_real_distribution<double> L(0.0, 1.0);
    for (int a = 0; a < g.spansU(); ++a)
      for (int b = 0; b < g.spansV(); ++b) {
        const auto& P = g.at(a, b);
        for (int k = 0; k < 10; ++k) {
          const double u = P.u0 + L(rng) * (P.u1 - P.u0), v = P.v0 + L(rng) * (P.v1 - P.v0);
          const glm::dvec4 h = P.eval(u, v);
          ASSERT_LE(glm::length(glm::dvec3(h) / h.w - c.s.eval(u, v)), kExactRel * c.scale) << "seed " << seed;
        }
      }
  }
}

TEST(BSplineSurface, InvalidInputIsDetected) {
  std::mt19937_64 rng(5);
  BSplineSurface s = test::randomSurface(rng, 3, 2, true);
  ASSERT_TRUE(s.isValid());
  BSplineSurface bad = s;
  bad.hpole(1, 1).x = std::nan("");
  EXPECT_FALSE(bad.isValid());
  bad = s;
  bad.hpole(0, 0).w = 0.0;
  EXPECT_FALSE(bad.isValid());
  bad = s;
  bad.knotsU[1] = -1;  // not clamped
  EXPECT_FALSE(bad.isValid());
  bad = s;
  bad.poles.pop_back();
  EXPECT_FALSE(bad.isValid());
}

}  // namespace
}  // namespace sv
