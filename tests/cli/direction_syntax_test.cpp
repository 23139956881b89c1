/// \file direction_syntax_test.cpp
/// The light syntax wherever a direction or a position is given: `--dir dir:X,Y,Z`, `--eye` and
/// `--target point:X,Y,Z`, `--up dir:X,Y,Z` (and the scene file's eye, target and up) mean the
/// same as the bare X,Y,Z (the same output, byte for byte); a position where a direction is
/// expected, or the reverse, is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::string kUndercut = std::string(SV_SAMPLES_DIR) + "/part_undercut.step";

std::string at(const std::string& name) { return cliFolder() + "/" + name; }

TEST(CliDirectionSyntax, TaggedAndBareVectorsGiveTheSameOutput) {
  const std::string render = "render " + quoted(kTorusSphere) + " --light dir:-1,-0.3,-0.5 --size 48x32 -q ";
  ASSERT_EQ(runShadowvol(render + "--eye 9,-7,6 --target 0,0,0 --up 0,0,1 -o " + quoted(at("ds_bare.png"))).code, 0);
  const Outcome tagged = runShadowvol(render + "--eye point:9,-7,6 --target point:0,0,0 --up dir:0,0,1 -o " + quoted(at("ds_tag.png")));
  ASSERT_EQ(tagged.code, 0) << tagged.err;
  EXPECT_FALSE(slurp(at("ds_bare.png")).empty());
  EXPECT_TRUE(slurp(at("ds_bare.png")) == slurp(at("ds_tag.png")));

  // The same camera from a scene file, tagged.
  writeFile(at("ds_tag.scene"), "light = dir:-1,-0.3,-0.5\neye = point:9,-7,6\ntarget = point:0,0,0\nup = dir:0,0,1\n");
  const Outcome scene = runShadowvol("render " + quoted(kTorusSphere) + " --scene " + quoted(at("ds_tag.scene")) +
                                     " --size 48x32 -q -o " + quoted(at("ds_scene.png")));
  ASSERT_EQ(scene.code, 0) << scene.err;
  EXPECT_TRUE(slurp(at("ds_bare.png")) == slurp(at("ds_scene.png")));

  const std::string access = "access " + quoted(kUndercut) + " -q ";
  ASSERT_EQ(runShadowvol(access + "--dir 0,0,-1 -o " + quoted(at("ds_bare.step"))).code, 0);
  const Outcome dir = runShadowvol(access + "--dir dir:0,0,-1 -o " + quoted(at("ds_tag.step")));
  ASSERT_EQ(dir.code, 0) << dir.err;
  EXPECT_FALSE(stepDataSection(at("ds_bare.step")).empty());
  EXPECT_TRUE(stepDataSection(at("ds_bare.step")) == stepDataSection(at("ds_tag.step")));
}

TEST(CliDirectionSyntax, APositionIsNoDirectionAndTheReverse) {
  const std::string png = at("ds_bad.png"), step = at("ds_bad.step");
  struct Case {
    std::string args, message;
  };
  const std::string render = "render " + quoted(kTorusSphere) + " --light dir:-1,-0.3,-0.5 -o " + quoted(png) + " ";
  for (const Case& c : {
           Case{"access " + quoted(kUndercut) + " --dir point:0,0,-1 -o " + quoted(step),
                "shadowvol: --dir 'point:0,0,-1': a position, not a direction: write X,Y,Z or dir:X,Y,Z"},
           Case{render + "--eye 9,-7,6 --target 0,0,0 --up point:0,0,1", "--up 'point:0,0,1': a position, not a direction"},
           Case{render + "--eye dir:9,-7,6 --target 0,0,0", "--eye 'dir:9,-7,6': a direction, not a position: write X,Y,Z or point:X,Y,Z"},
           Case{render + "--eye 9,-7,6 --target lamp:0,0,0", "--target 'lamp:0,0,0': expected X,Y,Z or point:X,Y,Z"},
       }) {
    SCOPED_TRACE(c.args);
    fs::remove(png);
    fs::remove(step);
    const Outcome o = runShadowvol(c.args);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(png));
    EXPECT_FALSE(fs::exists(step));
  }
}

}  // namespace
}  // namespace sv::test
