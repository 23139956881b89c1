/// \file real_files_test.cpp
/// Every file of ../shared/data/step through `info`, `silhouettes` and `render` (a small
/// image; `volume` has its own test, tests/volume/volume_real_files_test.cpp): a result, or
/// one-line errors naming the file, never a crash or a hang (--timeout bounds the solving,
/// ctest's TIMEOUT the rest). Label `real`: the Release pass runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "shared_step_dir.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

/// Seconds each computing command may take before it reports its unfinished faces.
constexpr int kCommandTimeout = 120;

std::vector<fs::path> realFiles() {
  std::vector<fs::path> files;
  for (const std::string& f : sharedStepFiles()) files.push_back(f);
  return files;
}

/// Every stderr line is "shadowvol: <something naming the file or an option>: ...".
void expectCleanErrors(const Outcome& o, const fs::path& f) {
  std::istringstream lines(o.err);
  std::string line;
  while (std::getline(lines, line)) {
    EXPECT_EQ(line.rfind("shadowvol: ", 0), 0u) << line;
    EXPECT_NE(line.find(f.filename().string()), std::string::npos) << line;
  }
}

/// 0 = complete, 4 = written with faces reported as not done, 3 = the file is unusable (one
/// line, nothing written).
void expectResultOrClearError(const Outcome& o, const fs::path& f, const std::vector<std::string>& outputs) {
  ASSERT_TRUE(o.code == 0 || o.code == 3 || o.code == 4) << o.code << ": " << o.err;
  expectCleanErrors(o, f);
  if (o.code == 0) EXPECT_TRUE(o.err.empty()) << o.err;
  if (o.code == 3) EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  for (const std::string& p : outputs) EXPECT_EQ(fs::exists(p), o.code != 3) << p;
}

TEST(CliRealFiles, EveryFileThroughInfoSilhouettesAndRender) {
  SV_SKIP_WITHOUT_SHARED_STEP();
  const std::vector<fs::path> files = realFiles();
  const std::string step = cliFolder() + "/real_c.step", json = cliFolder() + "/real.json", png = cliFolder() + "/real.png";
  const std::string limits = " --face-timeout 10 --timeout " + std::to_string(kCommandTimeout);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    for (const std::string& p : {step, json, png}) fs::remove(p);
    // info, text and JSON.
    const Outcome info = runShadowvol("info " + quoted(f.string()));
    expectResultOrClearError(info, f, {});
    const Outcome infoJson = runShadowvol("info --json " + quoted(f.string()));
    EXPECT_EQ(infoJson.code, info.code) << infoJson.err;
    if (infoJson.code != 3) EXPECT_NO_THROW((void)nlohmann::json::parse(infoJson.out));
    // silhouettes, a directional and a point light.
    const Outcome s = runShadowvol("silhouettes " + quoted(f.string()) + " -q --light dir:-0.3,-0.5,-0.8 --light point:1000,800,1200" +
                                   limits + " -o " + quoted(step) + " --report " + quoted(json));
    expectResultOrClearError(s, f, {step, json});
    if (s.code != 3) EXPECT_EQ(nlohmann::json::parse(slurp(json))["lights"].size(), 2u);
    for (const std::string& p : {step, json}) fs::remove(p);
    // render, small, with its shadow volumes computed.
    const Outcome r = runShadowvol("render " + quoted(f.string()) + " -q --light dir:-0.3,-0.5,-0.8 --size 96x64" + limits + " -o " +
                                   quoted(png) + " --report " + quoted(json));
    expectResultOrClearError(r, f, {png, json});
    if (r.code != 3) EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  }
}

}  // namespace
}  // namespace sv::test
