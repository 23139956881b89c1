/// \file timeout_test.cpp
/// `--timeout SECONDS` of the computing commands (silhouettes, volume, render): when it runs
/// out while solving, the faces not finished are reported as such (the report gives the
/// reason), the rest completes, the outputs are written and the exit code is 4 (report status
/// "partial", "timeout_ran_out" true); while reading, the command stops with exit code 6 and
/// writes no output, only the report (status "timed_out"); a budget large enough changes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::string kTorusScene = std::string(SV_SAMPLES_DIR) + "/torus_sphere.scene";
const std::string kTeapotMug = std::string(SV_SAMPLES_DIR) + "/teapot_mug.step";

std::string out(const std::string& name) { return cliFolder() + "/" + name; }

/// A budget that runs out while the lights are solved (the teapot and the mug under many
/// lights, one thread: the reading takes a fraction of it, the solving many times more): the
/// faces not finished by then are reported with the reason, the edge contours of every light
/// are complete, the outputs are written, exit code 4.
TEST(CliTimeout, RunsOutWhileSolvingThenReportsTheFacesAndWritesTheRest) {
  constexpr int kLights = 50;
  std::string lights;
  // About 15 s of solving at --tol 1e-9 on one thread here, against 0.4 s of reading (2 s
  // under the sanitizers): the budget runs out while solving.
  for (int k = 0; k < kLights; ++k) lights += " --light dir:" + std::to_string(-0.2 - 0.02 * k) + ",-0.5,-0.8";
  for (const std::string command : {"silhouettes", "volume", "render"}) {
    SCOPED_TRACE(command);
    const std::string result = out(std::string("to_") + command + (command == "render" ? ".png" : ".step"));
    const std::string json = out(std::string("to_") + command + ".json");
    fs::remove(result);
    fs::remove(json);
    const Outcome o = runShadowvol(command + " " + quoted(kTeapotMug) + lights + " --threads 1 --tol 1e-9" +
                                   (command == "render" ? " --size 40x28" : "") + " --timeout 5 -o " + quoted(result) +
                                   " --report " + quoted(json));
    ASSERT_EQ(o.code, 4) << o.err;
    EXPECT_NE(o.err.find("shadowvol: " + kTeapotMug + ": --timeout 5 s ran out; the faces not finished"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("face(s) not finished"), std::string::npos) << o.err;
    ASSERT_TRUE(fs::exists(result));
    ASSERT_TRUE(fs::exists(json));
    const nlohmann::json j = nlohmann::json::parse(slurp(json));
    EXPECT_EQ(j["status"], "partial");
    EXPECT_EQ(j["exit_code"], 4);
    EXPECT_EQ(j["timeout_ran_out"], true);
    if (command == "render") continue;  // its report has no per-face list
    ASSERT_EQ(j["lights"].size(), static_cast<size_t>(kLights));
    int stopped = 0, sharedEdges = 0;
    for (const auto& light : j["lights"]) {
      for (const auto& f : light["faces_unfinished"])
        stopped += f["reason"].get<std::string>().find("--timeout 5 s ran out") != std::string::npos;
      const nlohmann::json& items = command == "volume" ? light["surfaces"] : light["curves"];
      for (const auto& c : items) sharedEdges += c["kind"] == "shared_edge";
    }
    EXPECT_GT(stopped, 0);
    // Every light has its slab's shared-edge silhouettes: they need no face solver.
    EXPECT_GE(sharedEdges, kLights) << "edge contours missing after the timeout";
  }
}

/// A budget that runs out while the model is still being read: OpenCASCADE cannot be
/// interrupted, so the command ends there, exit code 6, no output written; the report says so.
TEST(CliTimeout, RunsOutWhileReadingThenStopsWithNothingWritten) {
  for (const std::string command : {"silhouettes", "volume", "render"}) {
    SCOPED_TRACE(command);
    const std::string result = out("tr_" + command + (command == "render" ? ".png" : ".step")), json = out("tr_" + command + ".json");
    fs::remove(result);
    fs::remove(json);
    const Outcome o = runShadowvol(command + " " + quoted(kTorusSphere) + " --scene " + quoted(kTorusScene) +
                                   " --timeout 1e-6 -o " + quoted(result) + " --report " + quoted(json));
    EXPECT_EQ(o.code, 6) << o.err;
    EXPECT_EQ(o.err, "shadowvol: " + kTorusSphere + ": --timeout 1e-06 s ran out while reading the model; no output written\n");
    EXPECT_FALSE(fs::exists(result));
    ASSERT_TRUE(fs::exists(json));
    const nlohmann::json j = nlohmann::json::parse(slurp(json));
    EXPECT_EQ(j["status"], "timed_out");
    EXPECT_EQ(j["exit_code"], 6);
    EXPECT_EQ(j["outputs_written"], false);
  }
}

TEST(CliTimeout, ALargeBudgetChangesNothing) {
  const std::string args = "silhouettes " + quoted(kTorusSphere) + " --scene " + quoted(kTorusScene);
  ASSERT_EQ(runShadowvol(args + " -o " + quoted(out("plain.step"))).code, 0);
  const Outcome o = runShadowvol(args + " -q --timeout 600 -o " + quoted(out("budget.step")));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  EXPECT_EQ(stepDataSection(out("plain.step")), stepDataSection(out("budget.step")));
}

}  // namespace
}  // namespace sv::test
