/// The render options of issue 19: anti-aliasing, the ground and the automatic framing.
///
/// Anti-aliasing (`RenderOptions::samplesPerPixel`): the sphere over the slab with a
/// cast shadow, drawn with 1 and 4 samples per pixel (adaptive: the other samples only at the
/// centres' edges) against a reference of 16 samples in every pixel. The mean absolute
/// difference (8-bit channels) with the reference must fall well below the one-sample image's
/// (the anti-aliased image is closer to the converged one), the masks and per-light occlusion
/// stay the pixel centres' (the same as with one sample), and the image is the same for one and
/// two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "render/renderer.h"
#include "sphere_over_slab.h"

namespace sv::test {
namespace {

/// Mean over every pixel and channel of |a − b| (0..255).
double meanAbsDiff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0;
  for (size_t k = 0; k < a.size(); ++k) sum += std::abs(static_cast<int>(a[k]) - static_cast<int>(b[k]));
  return sum / static_cast<double>(a.size());
}

TEST(Render, AntiAliasingApproachesTheSixteenSampleReference) {
  const Model model = sphereOverSlab();
  const std::vector<render::SceneLight> lights{sceneLight(model, Light::directional(glm::dvec3(-0.6, 0.3, -0.75)))};
  render::Camera cam;
  cam.width = 200;
  cam.height = 140;
  cam.eye = {7, -9, 9};
  cam.target = {0.3, -0.2, 0.6};
  render::RenderOptions one, four, ref;
  four.samplesPerPixel = 4;
  ref.samplesPerPixel = 16;
  ref.adaptiveSamples = false;
  render::RenderStats s1, s4, s16;
  const render::Image a = render::renderScene(model, lights, cam, one, &s1);
  const render::Image b = render::renderScene(model, lights, cam, four, &s4);
  const render::Image r = render::renderScene(model, lights, cam, ref, &s16);
  const double mad1 = meanAbsDiff(a.rgb, r.rgb), mad4 = meanAbsDiff(b.rgb, r.rgb);
  std::printf("mean absolute difference with 16 samples: 1 sample %.3f, 4 samples %.3f (%ld pixels resampled of %zu)\n", mad1,
              mad4, s4.pixelsResampled, a.mask.size());
  EXPECT_LT(mad4, 0.6 * mad1) << "1 sample " << mad1 << ", 4 samples " << mad4;
  EXPECT_GT(mad1, 0.1) << "the view should have edges to anti-alias";
  EXPECT_EQ(s4.samplesPerPixel, 4);
  EXPECT_GT(s4.pixelsResampled, 0);
  EXPECT_LT(s4.pixelsResampled, static_cast<long>(a.mask.size()) / 2) << "samples only at edges";
  EXPECT_EQ(s16.pixelsResampled, static_cast<long>(a.mask.size()));
  // Masks and occlusion are the centres'.
  EXPECT_EQ(a.mask, b.mask);
  EXPECT_EQ(a.occluded, b.occluded);
  EXPECT_EQ(a.mask, r.mask);
  EXPECT_NE(a.rgb, b.rgb);
  // One thread or two: the same image.
  render::RenderOptions fourOneThread = four;
  fourOneThread.threads = 1;
  four.threads = 2;
  EXPECT_EQ(render::renderScene(model, lights, cam, fourOneThread).rgb, render::renderScene(model, lights, cam, four).rgb);
}

TEST(Render, SampleOffsetsStayInThePixel) {
  // Sample 0 at the centre; the first 64 inside [−0.5, 0.5)², balanced about the centre (the
  // R2 sequence: its mean tends to 0), no two alike.
  EXPECT_EQ(render::sampleOffset(0), glm::dvec2(0.0));
  glm::dvec2 mean(0.0);
  for (int n = 0; n < render::kMaxSamplesPerPixel; ++n) {
    const glm::dvec2 o = render::sampleOffset(n);
    EXPECT_TRUE(o.x >= -0.5 && o.x < 0.5 && o.y >= -0.5 && o.y < 0.5) << n;
    for (int m = 0; m < n; ++m) EXPECT_GT(glm::length(o - render::sampleOffset(m)), 0.01) << n << " " << m;
    mean += o / static_cast<double>(render::kMaxSamplesPerPixel);
  }
  EXPECT_LT(glm::length(mean), 0.05);
}

TEST(Render, GroundShowsTheShadowOfThePart) {
  // The sphere alone over the automatic ground (render::groundFace under its box): the ground's
  // shadow against an analytic oracle — per pixel the ray meets the sphere or the square plane
  // first; a ground point is shadowed when the ray from it toward the light meets the sphere, a
  // sphere point when it faces away from the light.
  const Model model = sphereOverSlab(false);
  const glm::dvec3 dir(-0.6, 0.3, -0.75);
  const std::vector<render::SceneLight> lights{sceneLight(model, Light::directional(dir))};
  render::Camera cam;
  cam.width = 200;
  cam.height = 140;
  cam.eye = kSphereC + glm::dvec3(3, -5, 3);
  cam.target = kSphereC - glm::dvec3(0.5, 0, 1.2);
  render::RenderOptions opt;
  opt.ground = true;
  const render::Image img = render::renderScene(model, lights, cam, opt);
  const double d = model.box.diagonal(), h = 0.5 * render::kGroundSideRel * d;
  const double zg = model.box.lo.z - render::kGroundGapRel * d;
  const glm::dvec3 c = model.box.center(), l = -glm::normalize(dir);
  const render::View view = render::makeView(cam, 0.0);
  std::vector<int> oracle(img.mask.size(), 0);
  int ground = 0, groundShadowed = 0, uncovered = 0;
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i) {
      const glm::dvec3 r = view.ray(i, j);
      const double ts = sphereHit(cam.eye, r), tg = r.z < 0 ? (zg - cam.eye.z) / r.z : INFINITY;
      const glm::dvec3 q = cam.eye + tg * r;
      const bool onGround = std::isfinite(tg) && tg < ts && std::abs(q.x - c.x) <= h && std::abs(q.y - c.y) <= h;
      const size_t k = static_cast<size_t>(j) * cam.width + i;
      if (onGround) {
        oracle[k] = std::isfinite(sphereHit(q, l)) ? 2 : 1;
        ++ground;
        groundShadowed += oracle[k] == 2;
      } else if (std::isfinite(ts)) {
        const double nl = glm::dot((cam.eye + ts * r - kSphereC) / kSphereR, l);
        oracle[k] = std::abs(nl) < kGrazingCos ? 3 : (nl < 0 ? 2 : 1);
      }
      uncovered += oracle[k] != 0 && !img.covered[k];
    }
  EXPECT_LT(uncovered, 0.01 * ground) << "pixels the oracle sees a surface at, drawn empty";
  EXPECT_GT(ground, static_cast<int>(img.mask.size()) / 3) << "the ground should fill much of the view";
  EXPECT_GT(groundShadowed, 200) << "the sphere's shadow should fall on the ground in view";
  const Comparison cmp = compareShadows(cam.width, cam.height, img.covered, img.occluded[0], oracle);
  EXPECT_GT(cmp.common, ground);
  EXPECT_LE(cmp.outside, 0.001 * cmp.common) << cmp.outside << " of " << cmp.common << ":" << cmp.where;
  // Without the ground those pixels show the background.
  const render::Image bare = render::renderScene(model, lights, cam, render::RenderOptions{});
  int bareCovered = 0;
  for (std::uint8_t v : bare.covered) bareCovered += v;
  EXPECT_LT(bareCovered, static_cast<int>(img.mask.size()) - ground + 10);
}

TEST(Render, FramingFillsEightyPercent) {
  // frameBox: the box's corners, projected, reach 80 % of the image's tighter half side, and the
  // eye is outside the box's bounding sphere.
  Box box;
  box.add(glm::dvec3(-3, 1, 0));
  box.add(glm::dvec3(5, 2.5, 0.4));  // a flat, long part
  for (const auto& [w, h] : {std::pair<int, int>{500, 350}, {300, 600}}) {
    const render::Camera cam = render::frameBox(box, w, h);
    const render::View v = render::makeView(cam, 0.0);
    double fill = 0;
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 q((k & 1) ? box.hi.x : box.lo.x, (k & 2) ? box.hi.y : box.lo.y, (k & 4) ? box.hi.z : box.lo.z);
      const glm::dvec3 s = v.project(q);
      ASSERT_GT(s.z, 0);
      fill = std::max({fill, std::abs(s.x - 0.5 * w) / (0.5 * w), std::abs(s.y - 0.5 * h) / (0.5 * h)});
    }
    EXPECT_NEAR(fill, render::kFrameFill, 0.005) << w << "x" << h;
    EXPECT_GT(glm::length(cam.eye - box.center()), 0.5 * box.diagonal());
  }
}

}  // namespace
}  // namespace sv::test
