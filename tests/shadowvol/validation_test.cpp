// Validation at the solver's entry points (shadowvol/validation.h): what it does not accept is
// reported, never solved; and the per-face time budget also bounds the curve fitting (issue 9).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "random_surfaces.h"
#include "shadowvol/contours.h"
#include "shadowvol/silhouette.h"
#include "shadowvol/validation.h"

namespace sv {
namespace {

BSplineSurface bump() {
  std::mt19937_64 rng(3);
  return test::randomSurface(rng, 3, 3, true);
}

TEST(Validation, SurfacesOutsideTheLimitsAreNamed) {
  EXPECT_EQ(surfaceProblem(bump()), "");
  auto spoilt = [](auto f) {
    BSplineSurface s = bump();
    f(s);
    return surfaceProblem(s);
  };
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles[4].x = NAN; }).find("not finite"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles[4].y = INFINITY; }).find("not finite"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles[4].w = 0; }).find("weight 0"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles[4].w = -1; }).find("weight -1"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles[4] *= 1e14; }).find("ratio"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles[4].z = 1e31 * s.poles[4].w; }).find("beyond"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.knotsU[1] = 5; }).find("knot vector in u"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.knotsV.back() = NAN; }).find("knot in v"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.degreeU = 0; }).find("degree in u 0"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) { s.poles.pop_back(); }).find("poles for a"), std::string::npos);
  EXPECT_NE(spoilt([](BSplineSurface& s) {
              for (double& k : s.knotsU) k *= 1e-12;
            }).find("too narrow"),
            std::string::npos);
}

TEST(Validation, LightsOutsideTheLimitsAreNamed) {
  EXPECT_EQ(lightProblem(Light::directional({0, 0, -1})), "");
  EXPECT_EQ(lightProblem(Light::point({0, 0, 0})), "");
  EXPECT_NE(lightProblem(Light::directional({0, 0, 0})).find("zero length"), std::string::npos);
  EXPECT_NE(lightProblem(Light::directional({NAN, 0, 1})).find("not finite"), std::string::npos);
  EXPECT_NE(lightProblem(Light::point({0, INFINITY, 1})).find("not finite"), std::string::npos);
}

TEST(Validation, TheSolverReportsInvalidInputInsteadOfSolvingIt) {
  BSplineSurface s = bump();
  s.poles[5].x = NAN;
  const FaceSilhouettes r = surfaceSilhouettes(s, Light::directional({0, 0, -1}));
  EXPECT_FALSE(r.finished);
  EXPECT_NE(r.message.find("invalid surface"), std::string::npos) << r.message;
  const FaceSilhouettes l = surfaceSilhouettes(bump(), Light::directional({0, 0, 0}));
  EXPECT_FALSE(l.finished);
  EXPECT_NE(l.message.find("invalid light"), std::string::npos) << l.message;
  // A model whose loop names a co-edge that does not exist.
  Model m;
  m.faces.push_back({});
  m.faces[0].surface = bump();
  m.faces[0].loops.push_back({{7}, true});
  m.box = m.faces[0].surface.poleBox();
  ASSERT_FALSE(modelProblems(m).empty());
  const FaceSilhouettes f = faceSilhouettes(m.faces[0], &m, Light::directional({0, 0, -1}));
  EXPECT_FALSE(f.finished);
  EXPECT_NE(f.message.find("invalid face"), std::string::npos) << f.message;
  const LightContours c = modelContours(m, Light::directional({0, 0, -1}));
  EXPECT_EQ(c.interior.unfinishedFaces, 1);
  ASSERT_FALSE(c.problems.empty());
  EXPECT_NE(c.problems.front().find("face 1"), std::string::npos) << c.problems.front();
  EXPECT_TRUE(c.contours.empty());
}

// Found by fuzz_solver: the time budget was only checked between curves, and one fit of a
// high-degree rational face at a tight tolerance ran for tens of seconds past it. Faces of
// degree 7-9 with weights over three decades: each must stop within seconds of a 5 ms budget, and
// those that do not finish in time say so.
TEST(Validation, TheTimeBudgetAlsoStopsTheFitting) {
  int stopped = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    BSplineSurface s = test::randomSurface(rng, 7 + static_cast<int>(seed % 3), 7, true);
    std::uniform_real_distribution<double> E(-3.0, 3.0), D(-3.0, 3.0);
    for (auto& P : s.poles) {
      const double w = std::pow(10.0, E(rng));
      P = glm::dvec4(glm::dvec3(P) / P.w * w, w);
    }
    SilhouetteOptions opt;
    opt.tol = 1e-10;
    opt.timeBudgetMs = 5;
    const auto t0 = std::chrono::steady_clock::now();
    const FaceSilhouettes r = surfaceSilhouettes(s, Light::directional(glm::dvec3(D(rng), D(rng), D(rng))), opt);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // Generous: sanitizer builds are ten times slower, and one fitting round or the fields of a
    // patch grid finish before the budget is polled again.
    EXPECT_LT(ms, 4000) << "seed " << seed << ": a 5 ms budget took " << ms << " ms";
    if (!r.finished) {
      EXPECT_NE(r.message.find("time budget"), std::string::npos) << "seed " << seed << ": " << r.message;
      ++stopped;
    }
  }
  EXPECT_GT(stopped, 0);
}

}  // namespace
}  // namespace sv
