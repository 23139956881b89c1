// Silhouette solver tests against independent oracles: analytic silhouettes, the dense grid of
// sign changes of V̂·n̂ refined by bisection, and Newton distance to the true zero set.
#include <gtest/gtest.h>

#include <random>

#include "analytic_surfaces.h"
#include "random_surfaces.h"
#include "shadowvol/silhouette.h"
#include "silhouette_oracle.h"

namespace sv {
namespace {

/// Every oracle point must lie this close (relative to the diagonal) to an output curve.
constexpr double kCoverRel = 1e-5;
/// Dense samples per output curve for the coverage and distance checks.
constexpr int kDense = 4000;
/// Grid size of the oracle on analytic faces (the acceptance asks for at least 1000×1000).
constexpr int kAnalyticGrid = 1000;

/// True iff uv lies on an interior knot line of multiplicity ≥ degree (a C0 crease).
bool onCrease(const BSplineSurface& s, glm::dvec2 uv) {
  auto on = [](const std::vector<double>& K, int p, double x, double ext) {
    for (size_t i = p + 1; i + p + 1 < K.size(); ++i) {
      int m = 0;
      for (double k : K) m += k == K[i];
      if (m >= p && std::abs(x - K[i]) <= 1e-9 * ext) return true;
    }
    return false;
  };
  return on(s.knotsU, s.degreeU, uv.x, s.u1() - s.u0()) || on(s.knotsV, s.degreeV, uv.y, s.v1() - s.v0());
}

struct Check {
  int curves = 0;
  double worstCover = 0;  // relative to diag
  double worstDist = 0;   // relative to diag
  double totalLength = 0;
};

/// Run the solver and compare with the oracles; returns what it measured.
/// `oracleSurface`, `oracleShift`: the grid oracle may run on the same surface built at the
/// origin (oracleSurface = s − oracleShift), where unit normals near poles are not rounding
/// noise, with the light shifted alike; its points are shifted back. Translation changes no
/// silhouette.
Check checkFace(const BSplineSurface& s, const Light& L, double T, int grid, const std::string& what,
                FaceSilhouettes* keep = nullptr, double diag = 0, glm::dvec3 oracleShift = glm::dvec3(0.0),
                const BSplineSurface* oracleSurface = nullptr) {
  SilhouetteOptions opt;
  opt.tol = T;
  if (diag <= 0) diag = s.poleBox().diagonal();
  opt.diagonal = diag;
  const FaceSilhouettes r = surfaceSilhouettes(s, L, opt);
  EXPECT_TRUE(r.finished) << what << ": " << r.message << " [visited " << r.stats.patchesVisited << " leaves " << r.stats.leaves << " curves " << r.curves.size() << "]";
  Check c;
  c.curves = static_cast<int>(r.curves.size());
  std::vector<std::vector<glm::dvec3>> polys;
  for (const auto& cu : r.curves) {
    polys.push_back(test::densePolyline(cu.xyz, kDense));
    c.totalLength += cu.length;
    EXPECT_LE(cu.maxDistance, T * diag) << what << ": reported distance";
    // Every curve point, densely, lies within T·diag of the true zero set.
    for (int k = 0; k <= 400; ++k) {
      const double t = cu.xyz.firstParam() + (cu.xyz.lastParam() - cu.xyz.firstParam()) * (k + 0.37) / 401.0;
      glm::dvec2 uv = cu.uv.eval(t);
      uv.x = s.u0() + std::fmod(std::fmod(uv.x - s.u0(), s.u1() - s.u0()) + (s.u1() - s.u0()), s.u1() - s.u0());
      uv.y = s.v0() + std::fmod(std::fmod(uv.y - s.v0(), s.v1() - s.v0()) + (s.v1() - s.v0()), s.v1() - s.v0());
      // Points on a C0 knot line (a crease) are silhouettes of the shared-edge kind (Eq. 5),
      // not zeros of V·n: the Newton oracle does not apply there.
      if (onCrease(s, uv)) continue;
      const double d = test::distanceToZeroSet(s, L, cu.xyz.eval(t), uv) / diag;
      c.worstDist = std::max(c.worstDist, d);
    }
  }
  // Components shorter than the tolerance come as points: each on the zero set, and an
  // oracle point may lie by one instead of by a curve.
  for (const auto& pt : r.points)
    if (!onCrease(s, pt.uv)) c.worstDist = std::max(c.worstDist, test::distanceToZeroSet(s, L, pt.xyz, pt.uv) / diag);
  const BSplineSurface& so = oracleSurface ? *oracleSurface : s;
  Light Lo = L;
  if (L.kind == Light::Kind::Point) Lo.v -= oracleShift;
  for (const auto& Xo : test::oraclePoints(so, Lo, grid)) {
    const glm::dvec3 X = Xo + oracleShift;
    double best = INFINITY;
    for (const auto& P : polys) best = std::min(best, test::distanceToPolyline(X, P));
    for (const auto& pt : r.points) best = std::min(best, glm::length(X - pt.xyz));
    c.worstCover = std::max(c.worstCover, best / diag);
  }
  // A curve within T·diag of the zero set covers the oracle points to T·diag at best: for
  // T above kCoverRel the coverage bound is T itself.
  EXPECT_LE(c.worstCover, std::max(kCoverRel, T)) << what << ": an oracle point is far from every curve";
  EXPECT_LE(c.worstDist, T) << what << ": a curve point is far from the zero set";
  if (keep) *keep = r;
  return c;
}

const double kTols[] = {1e-4, 1e-7, 1e-10};

TEST(Silhouette, SphereDirectionalIsOneGreatCircle) {
  const auto s = test::sphere(1.0);
  const glm::dvec3 V = glm::normalize(glm::dvec3(1, 0.3, 0.3));
  for (double T : kTols) {
    FaceSilhouettes r;
    const Check c = checkFace(s, Light::directional(V), T, kAnalyticGrid, "sphere T=" + std::to_string(T), &r);
    EXPECT_EQ(c.curves, 1);
    ASSERT_FALSE(r.curves.empty());
    EXPECT_TRUE(r.curves[0].closed);
    EXPECT_NEAR(c.totalLength, 2 * M_PI, 1e-3);
    // Analytic: |X| = 1 and X·V = 0 along the great circle.
    for (int k = 0; k <= 100; ++k) {
      const glm::dvec3 X = r.curves[0].xyz.eval(k / 100.0);
      EXPECT_NEAR(glm::length(X), 1.0, 2 * T * s.poleBox().diagonal());
      EXPECT_NEAR(glm::dot(X, V), 0.0, 2 * T * s.poleBox().diagonal());
    }
  }
}

TEST(Silhouette, SphereLitAlongItsAxisHasTheEquatorOnAKnotLine) {
  const auto s = test::sphere(1.0);
  FaceSilhouettes r;
  const Check c = checkFace(s, Light::directional({0, 0, -1}), 1e-7, kAnalyticGrid, "sphere axis", &r);
  EXPECT_EQ(c.curves, 1);
  EXPECT_NEAR(c.totalLength, 2 * M_PI, 1e-3);
  for (const auto& cu : r.curves)
    for (int k = 0; k <= 50; ++k) EXPECT_NEAR(cu.xyz.eval(k / 50.0).z, 0.0, 1e-9);
}

TEST(Silhouette, SpherePointLightIsItsAnalyticCircle) {
  const auto s = test::sphere(1.0);
  const glm::dvec3 l(3, 1, 2);
  FaceSilhouettes r;
  const Check c = checkFace(s, Light::point(l), 1e-7, kAnalyticGrid, "sphere point", &r);
  EXPECT_EQ(c.curves, 1);
  // Points X with (X − l)·X = 0 and |X| = 1: the circle of radius sqrt(1 − 1/d²).
  const double d = glm::length(l);
  EXPECT_NEAR(c.totalLength, 2 * M_PI * std::sqrt(1 - 1 / (d * d)), 1e-3);
  for (const auto& cu : r.curves)
    for (int k = 0; k <= 50; ++k) {
      const glm::dvec3 X = cu.xyz.eval(k / 50.0);
      EXPECT_NEAR(glm::dot(X - l, X), 0.0, 1e-6);
    }
}

TEST(Silhouette, PointLightVeryCloseToTheSurface) {
  const auto s = test::sphere(1.0);
  const glm::dvec3 l = glm::normalize(glm::dvec3(0.3, -0.5, 0.8)) * 1.001;
  const Check c = checkFace(s, Light::point(l), 1e-7, kAnalyticGrid, "sphere close point");
  EXPECT_EQ(c.curves, 1);
  EXPECT_NEAR(c.totalLength, 2 * M_PI * std::sqrt(1 - 1 / (1.001 * 1.001)), 1e-3);
}

TEST(Silhouette, ObliqueTorusHasTwoLoopsAndTheFourCuspStarStaysSmoothInUV) {
  const auto s = test::torus(2.0, 0.5);
  for (const glm::dvec3 V : {glm::dvec3(1, 0.3, 0.3), glm::dvec3(1, 0.2, 0.8)}) {
    for (double T : kTols) {
      FaceSilhouettes r;
      const Check c = checkFace(s, Light::directional(glm::normalize(V)), T, kAnalyticGrid, "torus", &r);
      EXPECT_EQ(c.curves, 2) << "V " << V.x << "," << V.y << "," << V.z << " T " << T;
      for (const auto& cu : r.curves) EXPECT_TRUE(cu.closed);
      EXPECT_TRUE(r.singularPoints.empty());
    }
  }
}

TEST(Silhouette, TorusPointLight) {
  const auto s = test::torus(2.0, 0.5);
  const Check c = checkFace(s, Light::point({3, 1, 4}), 1e-7, kAnalyticGrid, "torus point");
  EXPECT_EQ(c.curves, 2);
}

TEST(Silhouette, TorusLitPerpendicularToItsAxisReportsTheCrossings) {
  // V·n ∝ cos v · cos u: the parabolic circles and two meridians, all on knot lines, crossing
  // at four points where F = 0 and ∇F = 0. Total length 2·(2π·0.5) + 2·(2π·2) = 10π.
  const auto s = test::torus(2.0, 0.5);
  FaceSilhouettes r;
  const Check c = checkFace(s, Light::directional({1, 0, 0}), 1e-7, kAnalyticGrid, "torus perpendicular", &r);
  EXPECT_NEAR(c.totalLength, 10 * M_PI, 1e-3) << "a branch is duplicated or dropped";
  EXPECT_FALSE(r.singularPoints.empty()) << "the crossings must be reported";
}

TEST(Silhouette, TorusLitAlongItsAxisHasEachEquatorOnce) {
  // V·n = 0 on the outer equator (r = 2.5, the periodic seam v = 0 ≡ 1 of this torus) and the
  // inner one (r = 1.5, the knot line v = 0.5): total length 2π·2.5 + 2π·1.5 = 8π. The seam's
  // two sides (v = 0 and v = 1) are one curve: reported twice, its shadow surface counted
  // twice, the render shadowed the torus's hole (issue 18's POV-Ray sweep).
  const auto s = test::torus(2.0, 0.5);
  for (const glm::dvec3 V : {glm::dvec3(0, 0, -1), glm::dvec3(0, 0, 1)}) {
    FaceSilhouettes r;
    const Check c = checkFace(s, Light::directional(V), 1e-7, kAnalyticGrid, "torus axis", &r);
    EXPECT_NEAR(c.totalLength, 8 * M_PI, 1e-3) << "a branch is duplicated or dropped";
    for (const auto& cu : r.curves)
      for (int k = 0; k <= 50; ++k) {
        const glm::dvec3 X = cu.xyz.eval(k / 50.0);
        EXPECT_NEAR(X.z, 0.0, 1e-9);
        const double rho = std::hypot(X.x, X.y);
        EXPECT_LT(std::min(std::abs(rho - 2.5), std::abs(rho - 1.5)), 1e-7);
      }
  }
}

TEST(Silhouette, CylinderHasTwoRulingsAndIsEdgeOnAlongItsAxis) {
  const auto s = test::cylinder(1.0, 2.0);
  FaceSilhouettes r;
  const Check c = checkFace(s, Light::directional(glm::normalize(glm::dvec3(1, 0.2, 0.3))), 1e-7, kAnalyticGrid, "cylinder", &r);
  EXPECT_EQ(c.curves, 2);
  EXPECT_NEAR(c.totalLength, 4.0, 1e-6);
  const FaceSilhouettes e = surfaceSilhouettes(s, Light::directional({0, 0, -1}));
  EXPECT_TRUE(e.edgeOn);
  EXPECT_TRUE(e.curves.empty());
}

TEST(Silhouette, PlaneSeenEdgeOnIsReportedAndPlaneSeenObliquelyHasNone) {
  const BSplineSurface plane = BSplineSurface::fromPoles(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2,
                                                         {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}});
  const FaceSilhouettes e = surfaceSilhouettes(plane, Light::directional(glm::normalize(glm::dvec3(1, 1, 0))));
  EXPECT_TRUE(e.edgeOn);
  const FaceSilhouettes o = surfaceSilhouettes(plane, Light::directional(glm::normalize(glm::dvec3(1, 1, -1))));
  EXPECT_FALSE(o.edgeOn);
  EXPECT_TRUE(o.curves.empty());
  EXPECT_EQ(o.stats.patchesPruned, 1);
  // A point light in the plane of the face: (S − l)·n ≡ 0, edge-on too.
  EXPECT_TRUE(surfaceSilhouettes(plane, Light::point({2, 3, 0})).edgeOn);
  EXPECT_FALSE(surfaceSilhouettes(plane, Light::point({2, 3, 1})).edgeOn);
}

TEST(Silhouette, ConeApexGivesNoSpuriousCurve) {
  const auto s = test::cone(1.0, 2.0);
  for (const Light L : {Light::directional(glm::normalize(glm::dvec3(1, 0.1, 0.2))), Light::point({3, 0.5, 1.0})}) {
    FaceSilhouettes r;
    const Check c = checkFace(s, L, 1e-7, kAnalyticGrid, "cone", &r);
    EXPECT_EQ(c.curves, 2);
    EXPECT_NEAR(c.totalLength, 2 * std::sqrt(5.0), 1e-6);  // two rulings of slant length √5
  }
}

TEST(Silhouette, SpherePolesGiveNoSpuriousCurve) {
  // Light perpendicular to the axis: the great circle passes through both poles (collapsed
  // sides); nothing may run along the collapsed sides themselves.
  const auto s = test::sphere(1.0);
  const Check c = checkFace(s, Light::directional({1, 0, 0}), 1e-7, kAnalyticGrid, "sphere through poles");
  EXPECT_NEAR(c.totalLength, 2 * M_PI, 1e-3);
}

TEST(Silhouette, TangentToTheDomainBoundary) {
  // The lower part of the sphere up to the latitude of v = 0.7, lit so that the great
  // circle's highest point is exactly on that boundary.
  const auto full = test::sphere(1.0);
  const auto [low, high] = splitSurfaceV(full, 0.7);
  const double alpha = std::asin(full.eval(0, 0.7).z);
  // The great circle ⊥ V reaches the height sin(angle(V, z)): tilt V from z by alpha.
  const glm::dvec3 V(std::sin(alpha), 0, std::cos(alpha));
  const Check c = checkFace(low, Light::directional(V), 1e-7, kAnalyticGrid, "tangent to boundary", nullptr,
                            full.poleBox().diagonal());
  EXPECT_GE(c.curves, 1);
  EXPECT_LE(c.curves, 2);
  EXPECT_NEAR(c.totalLength, 2 * M_PI, 1e-3);
}

TEST(Silhouette, FarFromTheOriginTolerancesAreRelative) {
  const glm::dvec3 off(1e5, -1e5, 1e5);
  const auto s = test::sphere(1.0, off);
  const glm::dvec3 V = glm::normalize(glm::dvec3(1, 0.3, 0.3));
  FaceSilhouettes r;
  const auto atOrigin = test::sphere(1.0);
  const Check c = checkFace(s, Light::directional(V), 1e-7, 400, "far sphere", &r, 0, off, &atOrigin);
  EXPECT_EQ(c.curves, 1);
  const Check p = checkFace(s, Light::point(off + glm::dvec3(3, 1, 2)), 1e-7, 400, "far sphere point", nullptr, 0, off, &atOrigin);
  EXPECT_EQ(p.curves, 1);
}

/// A seeded face with a light: the surface, the light and a label naming the seed.
struct SeededFace {
  BSplineSurface s;
  Light light;
  std::string what;
};

/// Degree 7–9 rational face whose weights span `decades` either side of 1, lit by a direction.
SeededFace highDegreeFace(uint64_t seed, double decades, const std::string& what) {
  std::mt19937_64 rng(seed);
  BSplineSurface s = test::randomSurface(rng, 7 + static_cast<int>(seed % 3), 7, true);
  std::uniform_real_distribution<double> E(-decades, decades);
  for (auto& P : s.poles) {
    const double w = std::pow(10.0, E(rng));
    P = glm::dvec4(glm::dvec3(P) / P.w * w, w);
  }
  std::uniform_real_distribution<double> D(-3.0, 3.0);
  const glm::dvec3 V = glm::normalize(glm::dvec3(D(rng), D(rng), D(rng)));
  return {s, Light::directional(V), what + " seed " + std::to_string(seed)};
}

/// The random faces of SilhouetteStress.ThousandSeededFaces: degrees 1–7 (seeded), rational for
/// even seeds, a point light for seeds divisible by 3, else a directional one.
SeededFace randomFace(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> D(1, 7);
  const int p = D(rng), q = D(rng);
  BSplineSurface s = test::randomSurface(rng, p, q, seed % 2 == 0);
  std::uniform_real_distribution<double> U(-1, 1);
  const Light L = seed % 3 == 0 ? Light::point(glm::dvec3(U(rng), U(rng), 2 + U(rng)) * 4.0)
                                : Light::directional(glm::normalize(glm::dvec3(U(rng), U(rng), U(rng))));
  return {s, L, "random seed " + std::to_string(seed) + " degree " + std::to_string(p) + "x" + std::to_string(q)};
}

/// The oracles of checkFace on a seeded face at T = 1e-7 with the 256×256 grid.
Check checkSeeded(const SeededFace& f, FaceSilhouettes* keep = nullptr) {
  return checkFace(f.s, f.light, 1e-7, 256, f.what, keep);
}

/// Degree 7–9 rational faces whose weights span `decades` either side of 1, checked against the
/// oracles for 12 seeds.
void highDegreeCase(double decades, const std::string& what) {
  for (uint64_t seed = 1; seed <= 12; ++seed) checkSeeded(highDegreeFace(seed, decades, what));
}

TEST(Silhouette, HighDegreeSevenToNine) { highDegreeCase(0.5, "degree 7-9, weights 0.3..3"); }

/// Issue #4's tolerance sweep on the random faces: every kSweepStride-th seed of the thousand
/// (both light kinds, rational and not, degrees 1-7) at T = 1e-4 and 1e-10, the same oracles.
TEST(SilhouetteStress, ToleranceSweepOnSeededFaces) {
  constexpr uint64_t kSweepStride = 10;
  const int n = std::getenv("SV_RANDOM_FACES") ? std::atoi(std::getenv("SV_RANDOM_FACES")) : 1000;
  int failures = 0;
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(n); seed += kSweepStride)
    for (const double T : {kTols[0], kTols[2]}) {
      const SeededFace f = randomFace(seed);
      const int before = ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
      checkFace(f.s, f.light, T, 256, f.what + " T=" + std::to_string(T));
      if (::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count() != before) ++failures;
      if (failures > 10) FAIL() << "stopping after 10 failing faces";
    }
}

// Regressions from the stress suites, one per cause (each failed before its fix).

TEST(Silhouette, UTurnInsideOneLeafIsFitted) {
  // A piece that turns through 180° inside one leaf, traced at 8 points: projecting across
  // that polygon put the fitter's data out of order along the curve, and no span count fitted
  // them (the face ended unfinished). The trace now refines its polygon until it hugs the
  // curve. Seeds 481 (degree 5×1), 272 (rational 3×1), 833 (3×2, a crease) of the stress suite.
  for (uint64_t seed : {481, 272, 833}) {
    FaceSilhouettes r;
    checkSeeded(randomFace(seed), &r);
    EXPECT_TRUE(r.finished) << "seed " << seed << ": " << r.message;
  }
}

TEST(Silhouette, TightTurnNearASaddleRefinesOnlyItsSpans) {
  // Two branches of a closed loop almost meet near a saddle of F (rational 6×2, point light):
  // the loop turns within 1e-4 of the domain there. Uniform knots refined the whole loop to
  // the work bound (4096 spans) and the face ended unfinished; only the spans that miss are
  // refined now. Seed 600 of the stress suite.
  FaceSilhouettes r;
  checkSeeded(randomFace(600), &r);
  ASSERT_TRUE(r.finished) << r.message;
  for (const auto& cu : r.curves) EXPECT_LT(cu.uv.poleCount(), 2000) << "the whole loop was refined";
}

TEST(Silhouette, ExtremeWeightsFitAtArcLength) {
  // Degree 7, weights 1e-3..1e3: the fit placed its data at the previous fit's own parameter,
  // which keeps the kinks of the first (polygon) parameterisation; between the check points
  // the curve strayed 1.05e-7·diag from the zero set. Data at the previous fit's arc length
  // now. Seed 6 of SilhouetteStress.ExtremeWeightsAndHighDegree.
  checkSeeded(highDegreeFace(6, 3.0, "weights 1e-3..1e3"));
}

TEST(Silhouette, CornerWhereWeightsJumpKeepsItsTinyComponent) {
  // Degree 8×7, weights 1e-3..1e3: at the corner (1, 2) the weight 52 sits next to 0.005 and
  // 0.0013, and a component of the zero set lies within 4e-8 × 1.5e-6 of the corner, 1e-9
  // long in 3D. Splitting the weights along u only made a piece 1.5e-4 wide whose rounding
  // bound hid the corner's sign, and a component that short was dropped as a stub: an oracle
  // point 0.21·diag from every curve. Now found and reported as a point. Seed 4 of
  // SilhouetteStress.ExtremeWeightsAndHighDegree.
  FaceSilhouettes r;
  checkSeeded(highDegreeFace(4, 3.0, "weights 1e-3..1e3"), &r);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_NEAR(r.points[0].uv.x, 1.0, 1e-6);
  EXPECT_NEAR(r.points[0].uv.y, 2.0, 1e-5);
}

TEST(Silhouette, OracleCornersAndFolds) {
  // The oracles' own regressions. Seed 187 (degree 4×1): the silhouette turns onto a crease,
  // a corner that an evenly sampled polyline cut by 1.26e-5·diag (densePolyline keeps the
  // knots). Seed 837 (degree 6×7, point light): the face nearly folds (|n| = 6e-5·|Su||Sv|) by
  // the curve, where the undamped foot slid away and measured 0.045·diag (distanceToZeroSet).
  checkSeeded(randomFace(187));
  checkSeeded(randomFace(837));
  // A C0 corner between knots of the evenly spaced samples is a vertex of the polyline.
  const Curve3 corner = Curve3::fromPoles(1, {0, 0, 0.3337, 1, 1}, {glm::dvec3(0, 0, 0), glm::dvec3(1, 1, 0), glm::dvec3(2, 0, 0)});
  EXPECT_LT(test::distanceToPolyline(glm::dvec3(1, 1, 0), test::densePolyline(corner, 4)), 1e-15);
}

// Stress (ctest label "stress"; scripts/test.sh runs it).
TEST(SilhouetteStress, ExtremeWeightsAndHighDegree) { highDegreeCase(3.0, "weights 1e-3..1e3"); }

/// Random faces: the acceptance's 1,000+ seeded cases (degrees 1–7, rational and polynomial,
/// both light kinds), 256×256 oracle each. Failures name the seed. SV_RANDOM_FACES=N sets the
/// count (default 1000).
TEST(SilhouetteStress, ThousandSeededFaces) {
  const int n = std::getenv("SV_RANDOM_FACES") ? std::atoi(std::getenv("SV_RANDOM_FACES")) : 1000;
  int failures = 0;
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(n); ++seed) {
    const int before = ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
    checkSeeded(randomFace(seed));
    if (::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count() != before) ++failures;
    if (failures > 10) FAIL() << "stopping after 10 failing seeds";
  }
}

}  // namespace
}  // namespace sv
