/// \file silhouettes_test.cpp
/// `shadowvol silhouettes`: curves and report on the torus/sphere sample, determinism across
/// thread counts, and the one-line errors of bad inputs (no output file left behind).
#include <gtest/gtest.h>

#include "cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const std::string kSamples = SV_SAMPLES_DIR;
const std::string kTorusSphere = kSamples + "/torus_sphere.step";
const std::string kTorusScene = kSamples + "/torus_sphere.scene";
constexpr double kTol = 1e-7;  // the command's default

const std::string& folder() { return sv::test::cliFolder(); }
using sv::test::Outcome;
using sv::test::slurp;
Outcome run(const std::string& args) { return sv::test::runShadowvol(args); }
std::string q(const std::string& s) { return sv::test::quoted(s); }
std::string path(const std::string& name) { return folder() + "/" + name; }

void expectOneLine(const Outcome& r, const std::string& prefix) {
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.rfind("shadowvol: " + prefix, 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

// Remove every "timing_ms" member, recursively, and the command line (which names the outputs).
void dropTiming(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("timing_ms");
    j.erase("command_line");
    for (auto& [k, v] : j.items()) dropTiming(v);
  } else if (j.is_array()) {
    for (auto& v : j) dropTiming(v);
  }
}

// The data section of a STEP file (the header carries a time stamp).
std::string stepData(const std::string& p) {
  const std::string s = slurp(p);
  const auto d = s.find("\nDATA;");
  return d == std::string::npos ? std::string() : s.substr(d);
}

struct Solved {
  Outcome outcome;
  nlohmann::json report;
};

Solved solve(const std::string& args, const std::string& stem) {
  const std::string step = path(stem + ".step"), json = path(stem + ".json");
  fs::remove(step);
  fs::remove(json);
  Solved s;
  s.outcome = run("silhouettes " + q(kTorusSphere) + " " + args + " -q -o " + q(step) + " --report " + q(json));
  if (s.outcome.code == 0) s.report = nlohmann::json::parse(slurp(json));
  return s;
}

// Every curve of the report is within the tolerance; returns the silhouettes on torus faces.
// Edge contours carry their edge and occlusion count (2 shared edge, 1 boundary).
std::vector<nlohmann::json> checkCurves(const nlohmann::json& light, double tol, int* sharedEdges = nullptr) {
  std::vector<nlohmann::json> torus;
  for (const auto& c : light["curves"]) {
    if (c["kind"] != "silhouette") {
      EXPECT_EQ(c["kind"], "shared_edge") << c.dump();  // the sample is closed: no boundary
      EXPECT_EQ(c["occlusion_count"].get<int>(), 2) << c.dump();
      EXPECT_GT(c["source_edge"].get<int>(), 0) << c.dump();
      EXPECT_GT(c["length"].get<double>(), 0.0) << c.dump();
      if (sharedEdges) ++*sharedEdges;
      continue;
    }
    EXPECT_LE(c["max_distance_rel"].get<double>(), tol) << c.dump();
    EXPECT_GT(c["poles"].get<int>(), c["degree"].get<int>()) << c.dump();
    EXPECT_GT(c["length"].get<double>(), 0.0) << c.dump();
    if (c["source_type"] == "torus") torus.push_back(c);
  }
  return torus;
}

TEST(CliSilhouettes, TorusSphereSceneLight) {
  const Solved s = solve("--scene " + q(kTorusScene), "scene");
  ASSERT_EQ(s.outcome.code, 0) << s.outcome.err;
  EXPECT_TRUE(s.outcome.err.empty()) << s.outcome.err;  // no progress when stderr is not a terminal
  const nlohmann::json& j = s.report;
  EXPECT_EQ(j["tolerance"].get<double>(), kTol);
  EXPECT_NEAR(j["diagonal"].get<double>(), 17.2696, 1e-3);
  ASSERT_EQ(j["lights"].size(), 1u);
  const nlohmann::json& light = j["lights"][0];
  EXPECT_EQ(light["spec"], "dir:-1,-0.3,-0.5");
  EXPECT_TRUE(light["faces_unfinished"].empty());
  // The torus (one toroidal face) has the outer and the inner silhouette loop; the ground
  // slab (a box: faces +x, +y, +z lit by dir:-1,-0.3,-0.5, the others not) the six edges
  // between lit and unlit faces.
  int shared = 0;
  const auto torus = checkCurves(light, kTol, &shared);
  EXPECT_EQ(shared, 6) << light.dump(1);
  ASSERT_EQ(torus.size(), 2u) << light.dump(1);
  EXPECT_EQ(torus[0]["source_face"], torus[1]["source_face"]);
  for (const auto& c : torus) EXPECT_TRUE(c["closed"].get<bool>()) << c.dump();
  EXPECT_GT(light["stats"]["patches_visited"].get<long>(), 0);
  for (const char* k : {"read", "solve", "write"}) EXPECT_TRUE(j["timing_ms"].contains(k)) << k;
  // The STEP file names the group after the light and the curves after their faces.
  const std::string step = slurp(path("scene.step"));
  EXPECT_NE(step.find("light 1 dir:-1,-0.3,-0.5"), std::string::npos);
  const std::string item = "face " + std::to_string(torus[0]["source_face"].get<int>()) + " silhouette 1";
  EXPECT_NE(step.find(item), std::string::npos) << item;
  EXPECT_FALSE(fs::exists(path("scene.json.tmp-" + std::to_string(::getpid()))));
}

TEST(CliSilhouettes, PointLight) {
  const Solved s = solve("--light point:6.9,2.1,5", "point");
  ASSERT_EQ(s.outcome.code, 0) << s.outcome.err;
  const nlohmann::json& light = s.report["lights"][0];
  EXPECT_EQ(light["spec"], "point:6.9,2.1,5");
  const auto torus = checkCurves(light, kTol);
  ASSERT_FALSE(torus.empty()) << light.dump(1);
  for (const auto& c : torus) EXPECT_TRUE(c["closed"].get<bool>()) << c.dump();
}

TEST(CliSilhouettes, CommandLineLightsOverrideTheScene) {
  const Solved s = solve("--scene " + q(kTorusScene) + " --light dir:0.3,0.5,-0.8 --light point:6.9,2.1,5", "override");
  ASSERT_EQ(s.outcome.code, 0) << s.outcome.err;
  ASSERT_EQ(s.report["lights"].size(), 2u);
  EXPECT_EQ(s.report["lights"][0]["spec"], "dir:0.3,0.5,-0.8");
  EXPECT_EQ(s.report["lights"][1]["spec"], "point:6.9,2.1,5");
  const std::string step = slurp(path("override.step"));
  EXPECT_NE(step.find("light 2 point:6.9,2.1,5"), std::string::npos);
}

TEST(CliSilhouettes, SameOutputForOneAndTwoThreads) {
  const std::string lights = "--light dir:-1,-0.3,-0.5 --light point:6.9,2.1,5 --light dir:-0.3,-0.5,-0.8";
  Solved one = solve(lights + " --threads 1", "threads1");
  Solved two = solve(lights + " --threads 2", "threads2");
  ASSERT_EQ(one.outcome.code, 0) << one.outcome.err;
  ASSERT_EQ(two.outcome.code, 0) << two.outcome.err;
  dropTiming(one.report);
  dropTiming(two.report);
  EXPECT_EQ(one.report.dump(), two.report.dump());
  const std::string a = stepData(path("threads1.step")), b = stepData(path("threads2.step"));
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "STEP data sections differ";
}

TEST(CliSilhouettes, MissingModel) {
  const std::string out = path("missing_out.step");
  const Outcome r = run("silhouettes " + q(path("missing.step")) + " --light dir:0,0,-1 -o " + q(out));
  EXPECT_EQ(r.code, 3);
  expectOneLine(r, path("missing.step") + ": ");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliSilhouettes, BadLightSpecs) {
  for (const std::string spec : {"dir:0,0,0", "dir:1,nan,0", "dir:1,inf,0", "dir:1,2", "dir:1,2,3,4", "spot:1,2,3",
                                 "point:1,x,3", "dir:", "1,2,3"}) {
    SCOPED_TRACE(spec);
    const std::string out = path("badlight.step"), json = path("badlight.json");
    const Outcome r = run("silhouettes " + q(kTorusSphere) + " --light " + q(spec) + " -o " + q(out) + " --report " + q(json));
    EXPECT_EQ(r.code, 2);
    expectOneLine(r, "--light '" + spec + "': ");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(json));
  }
}

TEST(CliSilhouettes, ToleranceOutOfRange) {
  for (const std::string tol : {"1e-2", "1e-11", "0", "-1e-7", "nan"}) {
    SCOPED_TRACE(tol);
    const std::string out = path("badtol.step");
    const Outcome r = run("silhouettes " + q(kTorusSphere) + " --light dir:0,0,-1 --tol " + tol + " -o " + q(out));
    EXPECT_EQ(r.code, 2);
    expectOneLine(r, "--tol ");
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(CliSilhouettes, FaceTimeout) {
  for (const std::string t : {"-1", "nan"}) {
    const std::string out = path("badtimeout.step");
    const Outcome r = run("silhouettes " + q(kTorusSphere) + " --light dir:0,0,-1 --face-timeout " + t + " -o " + q(out));
    EXPECT_EQ(r.code, 2) << t;
    expectOneLine(r, "--face-timeout ");
    EXPECT_FALSE(fs::exists(out));
  }
  // A budget no face can meet: every curved face is reported as not finished, the rest of
  // the run completes, the outputs are written and the exit code says "partial".
  const std::string out = path("timeout.step"), rep = path("timeout.json");
  const Outcome r = run("silhouettes " + q(kTorusSphere) + " --scene " + q(kTorusScene) +
                        " --face-timeout 1e-9 -o " + q(out) + " --report " + q(rep));
  EXPECT_EQ(r.code, 4) << r.err;
  ASSERT_TRUE(fs::exists(rep));
  const auto j = nlohmann::json::parse(slurp(rep));
  EXPECT_FALSE(j["lights"][0]["faces_unfinished"].empty());
}

TEST(CliSilhouettes, OutputIntoAMissingFolder) {
  const std::string out = path("no_such_folder/curves.step");
  const Outcome r = run("silhouettes " + q(kTorusSphere) + " --light dir:0,0,-1 -o " + q(out));
  EXPECT_EQ(r.code, 5);
  expectOneLine(r, out + ": ");
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("no_such_folder")));
  // Likewise for the report: neither file is written.
  const std::string step = path("report_missing.step"), json = path("no_such_folder/r.json");
  const Outcome r2 = run("silhouettes " + q(kTorusSphere) + " --light dir:0,0,-1 -o " + q(step) + " --report " + q(json));
  EXPECT_EQ(r2.code, 5);
  expectOneLine(r2, json + ": ");
  EXPECT_FALSE(fs::exists(step));
}

TEST(CliSilhouettes, NoLight) {
  const Outcome r = run("silhouettes " + q(kTorusSphere) + " -o " + q(path("nolight.step")));
  EXPECT_EQ(r.code, 2);
  expectOneLine(r, "no light");
}

TEST(CliSilhouettes, BadSceneFiles) {
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : {Case{"light = dir:0,0,0\n", ":1: light: 'dir:0,0,0': zero-length direction"},
                        Case{"# comment\n\ncolour = red\n", ":3: colour: unknown key"},
                        Case{"fov = 40\nfov = 30\n", ":2: fov: given twice"},
                        Case{"eye 1,2,3\n", ":1: expected 'key = value'"},
                        Case{"size = 500by350\n", ":1: size: "}}) {
    SCOPED_TRACE(c.text);
    const std::string scene = path("bad.scene");
    std::ofstream(scene, std::ios::binary) << c.text;
    const Outcome r = run("silhouettes " + q(kTorusSphere) + " --scene " + q(scene) + " -o " + q(path("scene_bad.step")));
    EXPECT_EQ(r.code, 2);
    expectOneLine(r, "--scene " + scene + c.expect);
    EXPECT_FALSE(fs::exists(path("scene_bad.step")));
  }
  const Outcome r = run("silhouettes " + q(kTorusSphere) + " --scene " + q(path("none.scene")) + " -o " + q(path("x.step")));
  EXPECT_EQ(r.code, 2);
  expectOneLine(r, "--scene " + path("none.scene") + ": ");
}

TEST(CliSilhouettes, SceneWithCommentsAndSpaces) {
  const std::string scene = path("ok.scene");
  std::ofstream(scene, std::ios::binary) << "\t light\t=  dir: -1, -0.3 ,-0.5   # trailing comment\r\n"
                                            "light=point:6.9,2.1,5\nsize = 640x480\nup = 0,0,1\neye = 5,-9,6\n"
                                            "target = -0.8,-0.5,1\n";
  const Solved s = solve("--scene " + q(scene), "okscene");
  ASSERT_EQ(s.outcome.code, 0) << s.outcome.err;
  ASSERT_EQ(s.report["lights"].size(), 2u);
  EXPECT_EQ(s.report["lights"][0]["spec"], "dir: -1, -0.3 ,-0.5");
}

}  // namespace
