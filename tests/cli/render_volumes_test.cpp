/// \file render_volumes_test.cpp
/// `render --volumes V.step` against the lights: V.step names the lights it was computed for
/// (its compounds "light N SPEC", written by `shadowvol volume`); other lights, another count or
/// another order are refused (exit 2, one line naming both lists, no image); the same lights,
/// even written differently, render.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";

std::string at(const std::string& name) { return cliFolder() + "/" + name; }

/// V.step computed by `shadowvol volume` for `lights`.
std::string volumesFor(const std::string& lights, const std::string& name) {
  const std::string v = at(name);
  fs::remove(v);
  const Outcome o = runShadowvol("volume " + quoted(kTorusSphere) + " " + lights + " -q -o " + quoted(v));
  EXPECT_EQ(o.code, 0) << o.err;
  return v;
}

Outcome renderWith(const std::string& volumes, const std::string& lights, const std::string& png) {
  fs::remove(png);
  return runShadowvol("render " + quoted(kTorusSphere) + " " + lights + " --volumes " + quoted(volumes) + " --size 48x32 -q -o " +
                      quoted(png));
}

TEST(CliRenderVolumes, OtherLightsAreRefusedNamingBothLists) {
  const std::string one = volumesFor("--light dir:-1,-0.3,-0.5", "rv_one.step");
  const std::string two = volumesFor("--light dir:-1,-0.3,-0.5 --light point:6.9,2.1,5", "rv_two.step");
  const std::string png = at("rv.png");
  struct Case {
    std::string volumes, lights, fileList, givenList;
  };
  for (const Case& c : {Case{one, "--light dir:0,0,-1", "[dir:-1,-0.3,-0.5]", "[dir:0,0,-1]"},
                        Case{one, "--light point:-1,-0.3,-0.5", "[dir:-1,-0.3,-0.5]", "[point:-1,-0.3,-0.5]"},
                        Case{one, "--light dir:-1,-0.3,-0.5 --light dir:0,0,-1", "[dir:-1,-0.3,-0.5]", "[dir:-1,-0.3,-0.5, dir:0,0,-1]"},
                        Case{two, "--light dir:-1,-0.3,-0.5", "[dir:-1,-0.3,-0.5, point:6.9,2.1,5]", "[dir:-1,-0.3,-0.5]"},
                        Case{two, "--light point:6.9,2.1,5 --light dir:-1,-0.3,-0.5", "[dir:-1,-0.3,-0.5, point:6.9,2.1,5]",
                             "[point:6.9,2.1,5, dir:-1,-0.3,-0.5]"}}) {
    SCOPED_TRACE(c.lights);
    const Outcome o = renderWith(c.volumes, c.lights, png);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_EQ(o.err, "shadowvol: --volumes " + c.volumes + ": its shadow surfaces are for the lights " + c.fileList +
                         ", the lights given are " + c.givenList +
                         "; give the same lights in the same order, or compute the volumes again with `shadowvol volume`\n");
    EXPECT_FALSE(fs::exists(png));
  }
}

TEST(CliRenderVolumes, TheSameLightsWrittenDifferentlyRenderTheSameImage) {
  const std::string one = volumesFor("--light dir:-1,-0.3,-0.5", "rv_same.step");
  const Outcome a = renderWith(one, "--light dir:-1,-0.3,-0.5", at("rv_a.png"));
  ASSERT_EQ(a.code, 0) << a.err;
  const Outcome b = renderWith(one, "--light dir:-2,-0.6,-1", at("rv_b.png"));  // the same direction, twice as long
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_FALSE(slurp(at("rv_a.png")).empty());
  EXPECT_TRUE(slurp(at("rv_a.png")) == slurp(at("rv_b.png")));
}

}  // namespace
}  // namespace sv::test
