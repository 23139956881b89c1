// Tests of bezier_extraction.h: each Bézier patch of a B-spline surface, evaluated by de
// Casteljau at its local parameters, must be the surface at the mapped (u, v) (de Boor, a
// different algorithm), over every knot span.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/bezier_extraction.h"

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

}  // namespace
}  // namespace sv
