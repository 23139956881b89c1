/// Cancelling a render while it tessellates (issue 20): the token is checked per grid row in
/// the tessellation and per batch of triangles in the raster stage, not only between faces, so
/// a 1600x1100 render of a real part stops soon after its token does. The bound is generous
/// (kStopWithinSeconds, against about 2 s late when only faces were checked); the measured
/// latency is printed.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "occ_bridge/step_reader.h"
#include "render/renderer.h"
#include "shadowvol/cancel.h"

namespace sv::test {
namespace {

/// The acceptance bound on the latency of a stop (seconds from the deadline to the return).
constexpr double kStopWithinSeconds = 1.5;
/// The deadline, after the tessellation starts.
constexpr double kCancelAfterSeconds = 0.05;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(RenderCancel, StopsSoonAfterTheTokenWhileTessellating) {
  const occ::ReadResult r = occ::readStep(std::string(SV_SAMPLES_DIR) + "/teapot_mug.step");
  ASSERT_TRUE(occ::hasModel(r.status)) << r.message;
  const render::Camera cam = render::frameBox(r.model.box, 1600, 1100, 40);
  render::RenderOptions o;
  o.shadows = false;
  o.tolPixels = 0.05;  // the finest screen tolerance: the longest tessellation
  o.threads = 1;

  // The whole render once: how long its tessellation takes (the cancel below must fall in it).
  render::RenderStats full;
  (void)render::renderScene(r.model, {}, cam, o, &full);
  std::printf("tessellation alone: %.0f ms, raster %.0f ms\n", full.tessellateMs, full.rasterMs);
  if (full.tessellateMs < 2000 * kCancelAfterSeconds)
    GTEST_SKIP() << "the tessellation (" << full.tessellateMs << " ms) is too short to be cancelled in its midst";

  // The deadline set when the tessellation starts, kCancelAfterSeconds later.
  CancelToken token;
  std::chrono::steady_clock::time_point due{};
  o.cancel = &token;
  o.progress = [&](const std::string& stage, int, int) {
    if (stage != "tessellate") return;
    token.setTimeout(kCancelAfterSeconds);
    due = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                 std::chrono::duration<double>(kCancelAfterSeconds));
  };
  render::RenderStats stats;
  (void)render::renderScene(r.model, {}, cam, o, &stats);
  const double late = secondsSince(due);
  std::printf("stopped %.3f s after the deadline (tessellation %.0f ms of %.0f; then raster %.0f, shadows %.0f, shade %.0f ms)\n", late,
              stats.tessellateMs, full.tessellateMs, stats.rasterMs, stats.shadowMs, stats.shadeMs);
  EXPECT_TRUE(stats.cancelled);
  EXPECT_LT(late, kStopWithinSeconds);
}

}  // namespace
}  // namespace sv::test
