/// Anti-aliasing (`RenderOptions::samplesPerPixel`, issue 19): the sphere over the slab with a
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

}  // namespace
}  // namespace sv::test
