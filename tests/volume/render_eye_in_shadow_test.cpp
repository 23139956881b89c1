/// The eye inside a sphere's shadow column (issue 18): a sphere over a ground slab, the light
/// straight down, the eye between the slab and the sphere, looking outward and down at the slab
/// with a wide field of view; and ten lights at once (issue 19: one byte of bits per pixel
/// folded lights 8 and up into bit 7). The oracle is analytic (sphere_over_slab.h). Outside a
/// one-pixel band around the oracle's shadow and coverage edges, at most 0.1 % of the surface
/// pixels may disagree (issue 6's bar).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "sphere_over_slab.h"

namespace sv::test {
namespace {

constexpr double kMaxOutsideBandFraction = 0.001;

/// The lights (directions of travel) with their shadow surfaces, equally bright.
std::vector<render::SceneLight> sceneLights(const Model& model, const std::vector<glm::dvec3>& dirs) {
  std::vector<render::SceneLight> lights;
  for (const glm::dvec3& d : dirs) lights.push_back(sceneLight(model, Light::directional(d), 1.0 / std::sqrt(dirs.size())));
  return lights;
}

/// Renders with the lights and checks every light's shadow and the mask against the oracle;
/// eyeCounts: the expected count of the eye per light (empty: any); each light's shadowed
/// fraction of the surface pixels must lie in (minShadow, maxShadow).
void expectMatch(const Model& model, const std::vector<render::SceneLight>& lights, const render::Camera& cam,
                 const std::vector<int>& eyeCounts, double minShadow, double maxShadow) {
  std::vector<glm::dvec3> dirs;
  for (const render::SceneLight& l : lights) dirs.push_back(l.light.v);
  render::RenderStats stats;
  const render::Image img = render::renderScene(model, lights, cam, render::RenderOptions{}, &stats);
  const std::vector<std::vector<int>> oracle = analyticShadows(cam, dirs);
  ASSERT_EQ(img.occluded.size(), dirs.size());
  ASSERT_EQ(stats.eyeCounts.size(), dirs.size());
  for (size_t li = 0; li < eyeCounts.size(); ++li) EXPECT_EQ(stats.eyeCounts[li], eyeCounts[li]) << "light " << li;
  // Each light's own shadow.
  for (size_t li = 0; li < dirs.size(); ++li) {
    const Comparison c = compareShadows(cam.width, cam.height, img.covered, img.occluded[li], oracle[li]);
    EXPECT_GT(c.common, cam.width * cam.height / 4);
    EXPECT_GT(c.shadowed, minShadow * c.common) << "light " << li << ": the view should show the sphere's shadow";
    EXPECT_LT(c.shadowed, maxShadow * c.common) << "light " << li << ": the view should show lit surface";
    EXPECT_LE(c.outside, kMaxOutsideBandFraction * c.common)
        << "light " << li << ": " << c.outside << " of " << c.common << " outside the band:" << c.where;
  }
  // The mask: 0 no surface, 100 in some light's shadow, 255 lit by every light; judged where
  // every light's oracle decides.
  const size_t npix = img.mask.size();
  std::vector<int> any(npix, 0);
  std::vector<std::uint8_t> mine(npix, 0);
  for (size_t k = 0; k < npix; ++k) {
    EXPECT_TRUE(img.mask[k] == render::kMaskNoSurface || img.mask[k] == render::kMaskShadowed || img.mask[k] == render::kMaskLit);
    EXPECT_EQ(img.mask[k] == render::kMaskNoSurface, img.covered[k] == 0);
    mine[k] = img.mask[k] == render::kMaskShadowed;
    bool shadowed = false, undecided = false;
    for (const auto& o : oracle) {
      shadowed = shadowed || o[k] == 2;
      undecided = undecided || o[k] == 3 || o[k] == 0;
    }
    any[k] = undecided ? 3 : (shadowed ? 2 : 1);
  }
  const Comparison c = compareShadows(cam.width, cam.height, img.covered, mine, any);
  EXPECT_LE(c.outside, kMaxOutsideBandFraction * c.common) << "mask: " << c.outside << " of " << c.common << ":" << c.where;
}

TEST(Render, EyeInsideASphereShadowLookingAway) {
  const Model model = sphereOverSlab();
  render::Camera cam;
  cam.width = 200;
  cam.height = 140;
  cam.fovDeg = 100;
  // Off the sphere's axis, looking outward and down: the sphere's disc fills the bottom.
  cam.eye = kSphereC + glm::dvec3(0.25, 0.1, -1.7);
  cam.target = cam.eye + glm::dvec3(3, 1, -1.2);
  const std::vector<render::SceneLight> down = sceneLights(model, {{0, 0, -1}});
  expectMatch(model, down, cam, {2}, 0.05, 0.6);
  // On the axis, straight under the sphere's pole, looking the other way (the segment from the
  // eye to the light passes through both poles, where the faces' patches meet).
  cam.eye = kSphereC + glm::dvec3(0, 0, -1.5);
  cam.target = cam.eye + glm::dvec3(-2, 3, -1.5);
  expectMatch(model, down, cam, {2}, 0.05, 0.6);
}

TEST(Render, TenLightsEachCastItsOwnShadow) {
  // Ten directional lights 40 to 76 degrees high, all around: each light's shadow of the sphere
  // falls elsewhere on the slab, and lights 8 and 9 must shadow (and light) on their own.
  const Model model = sphereOverSlab();
  std::vector<glm::dvec3> dirs;
  for (int k = 0; k < 10; ++k) {
    const double a = 2 * M_PI * k / 10 + 0.3, e = (40 + 4 * k) * M_PI / 180;
    dirs.push_back(-glm::dvec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)));
  }
  const std::vector<render::SceneLight> lights = sceneLights(model, dirs);
  render::Camera cam;
  cam.width = 160;
  cam.height = 112;
  cam.eye = {7, -9, 9};
  cam.target = {0.3, -0.2, 0.6};
  expectMatch(model, lights, cam, std::vector<int>(10, 0), 0.005, 0.5);
  // The eye under the sphere, inside the shadow of some of the lights (some of their shadows
  // out of view: no least shadowed fraction).
  cam.eye = kSphereC + glm::dvec3(0.1, 0.05, -1.9);
  cam.target = cam.eye + glm::dvec3(2, -3, -1.4);
  cam.fovDeg = 100;
  expectMatch(model, lights, cam, {}, -1, 0.9);
}

}  // namespace
}  // namespace sv::test
