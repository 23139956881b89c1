/// `shadowvol render`: writes a PNG (and mask) of the requested size; shadow surfaces read back
/// from `shadowvol volume` give the same image as computing them; bad input writes nothing.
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

std::string out(const std::string& name) { return cliFolder() + "/" + name; }

/// Width and height from a PNG's IHDR chunk (0, 0 if not a PNG).
std::pair<int, int> pngSize(const std::string& path) {
  const std::string s = slurp(path);
  if (s.size() < 24 || s.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be = [&](size_t at) {
    return (static_cast<unsigned char>(s[at]) << 24) | (static_cast<unsigned char>(s[at + 1]) << 16) |
           (static_cast<unsigned char>(s[at + 2]) << 8) | static_cast<unsigned char>(s[at + 3]);
  };
  return {static_cast<int>(be(16)), static_cast<int>(be(20))};
}

TEST(CliRender, SceneToPngWithMaskAndReport) {
  fs::remove(out("r.png"));
  const Outcome o = runShadowvol("render " + quoted(kTorusSphere) + " --scene " + quoted(kTorusScene) + " --size 240x168 -q -o " +
                                 quoted(out("r.png")) + " --shadow-mask " + quoted(out("m.png")) + " --report " + quoted(out("r.json")));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  EXPECT_EQ(pngSize(out("r.png")), std::make_pair(240, 168));
  EXPECT_EQ(pngSize(out("m.png")), std::make_pair(240, 168));
  const nlohmann::json r = nlohmann::json::parse(slurp(out("r.json")));
  EXPECT_EQ(r["stats"]["shadow_surfaces"].get<int>(), 12);
  EXPECT_EQ(r["stats"]["eye_counts"][0].get<int>(), 0);
}

TEST(CliRender, VolumesFromAFileGiveTheSameImage) {
  const std::string lights = "--light dir:-1,-0.3,-0.5 --light point:6.9,2.1,5";
  ASSERT_EQ(runShadowvol("volume " + quoted(kTorusSphere) + " " + lights + " -o " + quoted(out("v.step"))).code, 0);
  const std::string view = " --eye 5,-9,6 --target -0.8,-0.5,1 --size 160x112 ";
  const Outcome a = runShadowvol("render " + quoted(kTorusSphere) + " " + lights + view + "-o " + quoted(out("a.png")));
  const Outcome b = runShadowvol("render " + quoted(kTorusSphere) + " " + lights + view + "--volumes " + quoted(out("v.step")) +
                                 " -o " + quoted(out("b.png")));
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(slurp(out("a.png")) == slurp(out("b.png"))) << "images differ";
  // Without shadows the image is different (the test can fail).
  ASSERT_EQ(runShadowvol("render " + quoted(kTorusSphere) + " " + lights + view + "--no-shadows -o " + quoted(out("c.png"))).code, 0);
  EXPECT_FALSE(slurp(out("a.png")) == slurp(out("c.png")));
}

TEST(CliRender, SameImageForOneAndTwoThreads) {
  const std::string args = "render " + quoted(kTorusSphere) + " --scene " + quoted(kTorusScene) + " --size 200x140";
  ASSERT_EQ(runShadowvol(args + " --threads 1 -o " + quoted(out("t1.png"))).code, 0);
  ASSERT_EQ(runShadowvol(args + " --threads 2 -o " + quoted(out("t2.png"))).code, 0);
  EXPECT_TRUE(slurp(out("t1.png")) == slurp(out("t2.png"))) << "images differ";
}

TEST(CliRender, AntiAliasedImageKeepsTheMask) {
  // --spp 4: another image (edges smoothed), the same mask (the pixel centres'), the samples in
  // the report.
  const std::string args = "render " + quoted(kTorusSphere) + " --scene " + quoted(kTorusScene) + " --size 200x140 -q";
  ASSERT_EQ(runShadowvol(args + " -o " + quoted(out("s1.png")) + " --shadow-mask " + quoted(out("s1m.png"))).code, 0);
  const Outcome o = runShadowvol(args + " --spp 4 -o " + quoted(out("s4.png")) + " --shadow-mask " + quoted(out("s4m.png")) +
                                 " --report " + quoted(out("s4.json")));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_FALSE(slurp(out("s1.png")) == slurp(out("s4.png")));
  EXPECT_TRUE(slurp(out("s1m.png")) == slurp(out("s4m.png"))) << "masks differ";
  const nlohmann::json r = nlohmann::json::parse(slurp(out("s4.json")));
  EXPECT_EQ(r["stats"]["samples_per_pixel"].get<int>(), 4);
  EXPECT_GT(r["stats"]["pixels_resampled"].get<long>(), 0);
  EXPECT_LT(r["stats"]["pixels_resampled"].get<long>(), 200 * 140 / 2);
}

TEST(CliRender, BadInputWritesNothing) {
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  const std::string m = quoted(kTorusSphere);
  const std::vector<Case> cases = {
      {quoted(out("missing.step")) + " --light dir:0,0,-1", 3, "missing.step"},
      {m + " --light dir:0,0,-1 --size 0x10", 2, "--size"},
      {m + " --light dir:0,0,-1 --size 99999x10", 2, "--size"},
      {m + " --light dir:0,0,-1 --size big", 2, "--size"},
      {m + " --light dir:0,0,-1 --fov 180", 2, "--fov"},
      {m + " --light dir:0,0,-1 --fov nan", 2, "--fov"},
      {m + " --light dir:0,0,-1 --eye 1,2,3", 2, "--target"},
      {m + " --light dir:0,0,-1 --eye 1,2,3 --target 1,2,3", 2, "same point"},
      {m + " --light dir:0,0,-1 --eye 0,0,5 --target 0,0,0 --up 0,0,1", 2, "--up"},
      {m + " --light dir:0,0,-1 --pixel-tol 0", 2, "--pixel-tol"},
      {m + " --light dir:0,0,-1 --shadow-map 3", 2, "--shadow-map"},
      {m + " --light dir:0,0,-1 --spp 0", 2, "--spp"},
      {m + " --light dir:0,0,-1 --spp 65", 2, "--spp"},
      {m + " --light dir:0,0,-1 --ground maybe", 2, "--ground"},
      {m + " --light dir:0,0,-1 --volumes " + m, 3, "not a shadow surface"},
  };
  for (const Case& c : cases) {
    fs::remove(out("bad.png"));
    const Outcome o = runShadowvol("render " + c.args + " -o " + quoted(out("bad.png")));
    EXPECT_EQ(o.code, c.code) << c.args << ": " << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << c.args << ": " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(out("bad.png"))) << c.args;
  }
  const Outcome o = runShadowvol("render " + m + " --light dir:0,0,-1 -o " + quoted(out("nowhere/x.png")));
  EXPECT_EQ(o.code, 5) << o.err;
}

}  // namespace
}  // namespace sv::test
