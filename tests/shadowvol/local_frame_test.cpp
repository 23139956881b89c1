// Tests of local_frame.h: the frame is the surface and a point light translated by the pole
// box's centre, point for point (far from the origin, where it matters), directions untouched.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/local_frame.h"

namespace sv {
namespace {

constexpr int kSeeds = 30;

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
