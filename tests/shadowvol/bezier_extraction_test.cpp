// Tests of bezier_extraction.h and local_frame.h. Each Bézier patch of a B-spline surface,
// evaluated by de Casteljau at its local parameters, must be the surface at the mapped (u, v)
// (de Boor, a different algorithm), over every knot span; the local frame must be the surface
// and the light translated by the pole box's centre, point for point.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/bezier_extraction.h"
#include "shadowvol/local_frame.h"

namespace sv {
namespace {

constexpr int kSeeds = 30;

glm::dvec3 cartesian(const glm::dvec4& h) { return glm::dvec3(h) / h.w; }

TEST(BezierExtraction, PatchesReproduceTheSurfaceOnEverySpan) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> D(1, 4);
    const BSplineSurface s = test::randomSurface(rng, D(rng), D(rng), seed % 2 == 0);
    const PatchGrid<glm::dvec4> grid = bezierPatches(s);
    ASSERT_EQ(grid.spansU(), static_cast<int>(distinctKnots(s.knotsU).size()) - 1) << "seed " << seed;
    ASSERT_EQ(grid.spansV(), static_cast<int>(distinctKnots(s.knotsV).size()) - 1) << "seed " << seed;
    const double scale = s.poleBox().diagonal();
    for (int a = 0; a < grid.spansU(); ++a)
      for (int b = 0; b < grid.spansV(); ++b) {
        const BezierPatch<glm::dvec4>& P = grid.at(a, b);
        EXPECT_EQ(P.du, s.degreeU);
        EXPECT_EQ(P.dv, s.degreeV);
        EXPECT_EQ(P.u0, grid.ubreaks[a]);
        EXPECT_EQ(P.v1, grid.vbreaks[b + 1]);
        for (int i = 0; i <= 4; ++i)
          for (int j = 0; j <= 4; ++j) {
            const double x = i / 4.0, y = j / 4.0;
            const double u = P.u0 + x * (P.u1 - P.u0), v = P.v0 + y * (P.v1 - P.v0);
            EXPECT_LT(glm::length(cartesian(P.evalLocal(x, y)) - s.eval(u, v)), 1e-12 * scale)
                << "seed " << seed << " patch " << a << "," << b;
          }
      }
  }
}

TEST(LocalFrame, SurfaceAndPointLightTranslatedByThePoleBoxCentre) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    BSplineSurface s = test::randomSurface(rng, 3, 2, seed % 2 == 1);
    // Far from the origin, where the frame matters.
    for (auto& P : s.poles) P += glm::dvec4(1e5 * P.w, -2e5 * P.w, 3e5 * P.w, 0.0);
    const glm::dvec3 centre = s.poleBox().center();
    const double diag = s.poleBox().diagonal();
    const Light point = Light::point(centre + glm::dvec3(3, 1, 2));
    const LocalFrame f = localFrame(s, point, diag);
    EXPECT_LT(glm::length(f.centre - centre), 1e-9 * diag) << "seed " << seed;
    EXPECT_LT(glm::length(f.light.v - glm::dvec3(3, 1, 2)), 1e-9) << "seed " << seed;
    EXPECT_GT(f.inputAbs, 0.0);
    for (int k = 0; k <= 6; ++k) {
      const double u = s.u0() + (s.u1() - s.u0()) * k / 6, v = s.v0() + (s.v1() - s.v0()) * (6 - k) / 6;
      EXPECT_LT(glm::length(f.surface.eval(u, v) + f.centre - s.eval(u, v)), 1e-9 * diag) << "seed " << seed;
    }
    const Light dir = Light::directional({0.3, -0.2, -1});
    EXPECT_EQ(localFrame(s, dir, diag).light.v, dir.v);  // directions are not translated
  }
}

}  // namespace
}  // namespace sv
