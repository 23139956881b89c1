// CancelToken (shadowvol/cancel.h) and sv::shadowVolumes (shadowvol/shadow_volumes.h) on seeded
// random multi-face models (no OpenCASCADE): the surfaces against castContour of modelContours
// run separately, the fields against the contours they come from, and a cancel mid-way keeping
// exactly what was finished (the uncancelled run as the oracle) — progress in order.
#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>

#include "random_surfaces.h"
#include "shadowvol/shadow_volumes.h"

namespace sv {
namespace {

constexpr int kFaces = 6;

Model randomModel(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> D(1, 4);
  Model m;
  for (int f = 0; f < kFaces; ++f) {
    Face face;
    face.surface = test::randomSurface(rng, D(rng), D(rng), f % 2 == 0);
    for (glm::dvec4& P : face.surface.poles) P += glm::dvec4(3.0 * f * P.w, 0, 0, 0);
    face.sourceIndex = f;
    m.box.add(face.surface.poleBox());
    m.faces.push_back(std::move(face));
  }
  return m;
}

const std::vector<Light> kLights = {Light::directional({0.3, -0.4, -1}), Light::point({4, 2, 6})};

TEST(CancelToken, ReasonsFromCancelDeadlineAndParent) {
  CancelToken parent;
  CancelToken child(&parent);
  EXPECT_EQ(child.reason(), StopReason::None);
  child.setTimeout(0.02);
  EXPECT_FALSE(child.stopped());
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_EQ(child.reason(), StopReason::TimedOut);
  EXPECT_EQ(parent.reason(), StopReason::None);  // the child's deadline is its own
  child.setTimeout(0);
  EXPECT_FALSE(child.stopped());
  parent.cancel();
  EXPECT_EQ(child.reason(), StopReason::Cancelled);
  EXPECT_TRUE(child.cancelRequested());
  CancelToken late;
  CancelToken under(&late);
  late.setDeadline(CancelToken::Clock::now() - std::chrono::seconds(1));
  EXPECT_EQ(under.reason(), StopReason::TimedOut);  // a parent's deadline
  EXPECT_FALSE(under.cancelRequested());
}

TEST(ShadowVolumes, SurfacesAreTheCastContoursWithTheirFields) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Model m = randomModel(seed);
    const ShadowVolumeSet set = shadowVolumes(m, kLights);
    ASSERT_EQ(set.contours.size(), kLights.size()) << "seed " << seed;
    size_t k = 0;
    for (size_t li = 0; li < kLights.size(); ++li) {
      const LightContours lc = modelContours(m, kLights[li]);  // the oracle: computed apart
      for (size_t c = 0; c < lc.contours.size(); ++c) {
        const CastResult r = castContour(lc.contours[c].xyz, kLights[li], castLength(m.box));
        if (!r.ok) continue;
        ASSERT_LT(k, set.surfaces.size()) << "seed " << seed;
        const ShadowVolume& v = set.surfaces[k++];
        EXPECT_EQ(v.light, static_cast<int>(li));
        EXPECT_EQ(v.contour, static_cast<int>(c));
        EXPECT_EQ(v.kind, lc.contours[c].kind);
        EXPECT_EQ(v.occlusion, lc.contours[c].occlusion);
        EXPECT_EQ(v.sourceFace, lc.contours[c].sourceFace);
        EXPECT_EQ(v.surface.poles, r.surface.poles) << "seed " << seed;
      }
    }
    EXPECT_EQ(k, set.surfaces.size()) << "seed " << seed;
    EXPECT_GT(k, 0u) << "seed " << seed << ": no surface compared";
  }
}

TEST(ShadowVolumes, ACancelKeepsWhatIsFinishedAndSaysSo) {
  const Model m = randomModel(3);
  const ShadowVolumeSet full = shadowVolumes(m, kLights);
  // Cancel from the progress callback once light 1's third face is done (one thread: in order).
  CancelToken token;
  ShadowVolumeOptions opt;
  opt.contours.interior.threads = 1;
  opt.cancel = &token;
  std::vector<std::pair<std::string, int>> seen;
  opt.progress = [&](const std::string& stage, int done, int total) {
    EXPECT_EQ(total, kFaces);
    seen.emplace_back(stage, done);
    if (done == 3) token.cancel();
  };
  const ShadowVolumeSet cut = shadowVolumes(m, kLights, opt);
  EXPECT_EQ(cut.status, ShadowVolumeSet::Status::Cancelled);
  EXPECT_TRUE(cut.surfaces.empty());
  ASSERT_EQ(cut.contours.size(), 1u);  // the second light not started
  const std::vector<std::pair<std::string, int>> expected = {
      {"contours light 1", 1}, {"contours light 1", 2}, {"contours light 1", 3}, {"contours light 1", 4},
      {"contours light 1", 5}, {"contours light 1", 6}};
  EXPECT_EQ(seen, expected);  // the faces after the cancel are counted, not solved
  for (int f = 0; f < kFaces; ++f) {
    const FaceSilhouettes& a = cut.contours[0].interior.faces[f];
    const FaceSilhouettes& b = full.contours[0].interior.faces[f];
    if (f < 3) {
      EXPECT_TRUE(a.finished == b.finished && !a.cancelled) << "face " << f;
      EXPECT_EQ(a.curves.size(), b.curves.size()) << "face " << f;
    } else {
      EXPECT_FALSE(a.finished) << "face " << f;
      EXPECT_TRUE(a.cancelled) << "face " << f;
    }
  }
}

}  // namespace
}  // namespace sv
