/// Every file of ../shared/data/step through `shadowvol volume` (a directional and a point
/// light): a result, or a one-line error naming what failed — never a crash; a written result
/// reads back valid (volume_cli_support.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "shared_step_dir.h"
#include "volume_cli_support.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

TEST(VolumeRealFiles, EveryFileGivesAResultOrAClearError) {
  SV_SKIP_WITHOUT_SHARED_STEP();
  std::vector<fs::path> files;
  for (const std::string& f : sharedStepFiles()) files.push_back(f);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    const std::string step = cliFolder() + "/real.step", json = cliFolder() + "/real.json";
    fs::remove(step);
    fs::remove(json);
    const Outcome o = runShadowvol("volume " + quoted(f.string()) + " --light dir:-0.3,-0.5,-0.8 --light point:1000,800,1200" +
                                   " --face-timeout 10 -o " + quoted(step) + " --report " + quoted(json));
    // 0: complete; 4: written, with faces or contours reported as not done; 3: unreadable input.
    ASSERT_TRUE(o.code == 0 || o.code == 3 || o.code == 4) << o.code << ": " << o.err;
    if (o.code == 3) {
      EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
      EXPECT_NE(o.err.find(f.filename().string()), std::string::npos) << o.err;
      EXPECT_FALSE(fs::exists(step));
      continue;
    }
    ASSERT_TRUE(fs::exists(json)) << o.err;
    const nlohmann::json report = nlohmann::json::parse(slurp(json));
    nlohmann::json all = nlohmann::json::array();
    for (const auto& light : report["lights"]) {
      EXPECT_FALSE(light["surfaces"].empty()) << light["spec"];
      for (const auto& s : light["surfaces"]) all.push_back(s);
    }
    // One check over both lights' compounds (face_index runs on across them); the rulings of
    // the second light point away from it, so check each light's range on its own.
    const auto& first = report["lights"][0]["surfaces"];
    STEPControl_Reader reader;
    ASSERT_EQ(reader.ReadFile(step.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    int faces = 0;
    for (TopExp_Explorer ex(reader.OneShape(), TopAbs_FACE); ex.More(); ex.Next()) ++faces;
    EXPECT_EQ(faces, static_cast<int>(all.size()));
    expectVolumeFile(step, first, Light::directional(glm::dvec3(-0.3, -0.5, -0.8)),
                     faces - static_cast<int>(first.size()));
  }
}

TEST(VolumeRealFiles, LinkrodsFacesWithFoldedBandsOutsideTheirTrimsFinish) {
  // Issue 18: linkrods.step's faces 21, 23, 34 and 36 fold over in a thin band of v (3.601 to
  // 3.616 on face 21: Su and Sv turn nearly parallel, the normal swings round) that their trims
  // cut away; the subdivision spent its work bound (50,000 patches) there, and the four faces
  // were reported unfinished for every light. The patches wholly outside the trims are no
  // longer solved.
  if (const std::string missing = sharedStepFileMissing("linkrods.step"); !missing.empty()) GTEST_SKIP() << missing;
  const fs::path file = sharedStepFile("linkrods.step");
  const std::string step = cliFolder() + "/linkrods.step", json = cliFolder() + "/linkrods.json";
  const Outcome o = runShadowvol("volume " + quoted(file.string()) + " --light dir:-0.3,-0.5,-0.8 --light point:1000,800,1200 -o " +
                                 quoted(step) + " --report " + quoted(json));
  EXPECT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(fs::exists(json)) << o.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  for (const auto& light : report["lights"]) {
    EXPECT_TRUE(light["faces_unfinished"].empty()) << light["spec"] << ": " << light["faces_unfinished"].dump();
    EXPECT_GT(light["stats"]["patches_outside_trim"].get<long>(), 0) << light["spec"];
  }
}

}  // namespace
}  // namespace sv::test
