/// \file bad_input_test.cpp
/// Bad input end to end, for every command (info, silhouettes, volume, render): each case ends
/// with one line on stderr naming the input and the problem, the documented exit code, and no
/// output file left behind (the README's bad-input table lists the same cases).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kData = SV_CLI_DATA_DIR;
const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";

std::string out(const std::string& name) { return cliFolder() + "/" + name; }

std::string writeText(const std::string& name, const std::string& text) {
  const std::string p = out(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// The outputs a command is given (all must be absent after a failure).
struct Command {
  std::string name, outputs;
  std::vector<std::string> files;
};
std::vector<Command> commands() {
  const std::string step = out("bad_out.step"), json = out("bad_out.json"), png = out("bad_out.png"), mask = out("bad_mask.png");
  return {{"info", "", {}},
          {"silhouettes", "-o " + quoted(step) + " --report " + quoted(json), {step, json}},
          {"volume", "-o " + quoted(step) + " --report " + quoted(json), {step, json}},
          {"render", "--size 64x48 -o " + quoted(png) + " --shadow-mask " + quoted(mask) + " --report " + quoted(json), {png, mask, json}}};
}

/// Run `shadowvol <command> <model> [light] <args> <outputs>` and check the outcome.
void expectFailure(const Command& c, const std::string& model, const std::string& args, int code, const std::string& message) {
  for (const std::string& f : c.files) fs::remove(f);
  const std::string light = c.name == "info" ? "" : " --light dir:-0.3,-0.5,-0.8";
  const std::string cmd = c.name + " " + quoted(model) + (args.find("--light") == std::string::npos ? light : "") + " " + args + " " + c.outputs;
  const Outcome o = runShadowvol(cmd);
  SCOPED_TRACE(cmd);
  EXPECT_EQ(o.code, code) << o.err;
  EXPECT_EQ(o.err.rfind("shadowvol: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find(message), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  for (const std::string& f : c.files) EXPECT_FALSE(fs::exists(f)) << f;
}

/// Input files every command refuses (exit 3), with the words the message must carry.
struct FileCase {
  std::string path, message;
};
std::vector<FileCase> badFiles() {
  const std::string one = slurp(kData + "/one_face.step");
  std::vector<FileCase> cases = {
      {out("no_such.step"), "no_such.step: no such file"},
      {cliFolder(), "not a regular file"},
      {writeText("empty.step", ""), "empty.step: empty file"},
      {writeText("text.step", "solid cube\nendsolid\n"), "text.step: not a STEP file"},
      {writeText("half.step", one.substr(0, one.size() / 2)), "half.step: truncated STEP file"},
      {writeText("garbage.step", "ISO-10303-21;\nnot an exchange structure\nEND-ISO-10303-21;\n"), "garbage.step: STEP reader"},
      {writeText("no_data.step",
                 "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('x','2024-01-01T00:00:00',(''),(''),'','','');\n"
                 "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n"),
       "no_data.step: malformed STEP file, not transferred: Undefined Parsing"},
      // Handwritten one-face files (tests/cli/data) whose only face is unusable.
      {kData + "/weight_zero.step", "weight_zero.step: no shape: the STEP transfer produced nothing"},
      {kData + "/weight_negative.step", "weight_negative.step: no shape: the STEP transfer produced nothing"},
      {kData + "/infinite_pole.step", "infinite_pole.step: malformed STEP file, not transferred: entity #37: coordinate inf"},
      {kData + "/huge_pole.step", "huge_pole.step: malformed STEP file, not transferred: entity #37: coordinate 1e+300"},
      {kData + "/nan_pole.step", "nan_pole.step: malformed STEP file, not transferred: Undefined Parsing"},
  };
  // A file that cannot be opened (not testable as root, who reads everything).
  if (::geteuid() != 0) {
    const std::string locked = writeText("locked.step", one);
    fs::permissions(locked, fs::perms::none);
    cases.push_back({locked, "locked.step: cannot open"});
  }
  return cases;
}

TEST(CliBadInput, UnusableFilesForEveryCommand) {
  const std::vector<FileCase> files = badFiles();
  for (const Command& c : commands())
    for (const FileCase& f : files) expectFailure(c, f.path, "", 3, f.message);
}

TEST(CliBadInput, TheHandwrittenFaceIsFineUnspoilt) {
  // The spoilt files above differ from this one in one number each.
  const Outcome o = runShadowvol("info " + quoted(kData + "/one_face.step"));
  EXPECT_EQ(o.code, 0) << o.err;
}

TEST(CliBadInput, BadLightsForEveryComputingCommand) {
  const std::vector<std::pair<std::string, std::string>> lights = {
      {"dir:0,0,0", "zero-length direction"},
      {"dir:nan,0,1", "X 'nan' is not finite"},
      {"dir:0,inf,1", "Y 'inf' is not finite"},
      {"dir:1e999,0,0", "is not finite"},
      {"point:0,0,nan", "Z 'nan' is not finite"},
      {"lamp:1,2,3", "expected 'dir:X,Y,Z' or 'point:X,Y,Z'"},
      {"dir:1,2", "expected three numbers"},
      // The slab of the sample is a solid 12 x 12 x 0.2 under z = 0.
      {"point:0.5,0.5,-0.1", "inside a solid of"},
      {"point:0.5,0.5,0", "on the faces of"},
  };
  for (const Command& c : commands()) {
    if (c.name == "info") continue;
    for (const auto& [spec, message] : lights) expectFailure(c, kTorusSphere, "--light " + spec, 2, message);
  }
}

TEST(CliBadInput, NonsenseNumbersForEveryComputingCommand) {
  const std::vector<std::pair<std::string, std::string>> common = {
      {"--tol 0", "--tol 0: out of range"},
      {"--tol nan", "--tol nan: out of range"},
      {"--tol 1", "--tol 1: out of range"},
      {"--threads -1", "--threads -1: must be 1 or more"},
      {"--face-timeout -1", "--face-timeout"},
      {"--timeout -1", "--timeout -1: must be a number of seconds in [0, 1e9]"},
      {"--timeout inf", "--timeout inf: must be a number of seconds in [0, 1e9]"},
      {"--timeout 1e300", "--timeout 1e+300: must be a number of seconds in [0, 1e9]"},
      {"--tol abc", "--tol"},
  };
  for (const Command& c : commands()) {
    if (c.name == "info") continue;
    for (const auto& [args, message] : common) expectFailure(c, kTorusSphere, args, 2, message);
  }
  // render without the --size of commands(): the cases give their own.
  Command render = commands()[3];
  render.outputs = render.outputs.substr(render.outputs.find(" -o "));
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--size 0x10", "--size 0x10: each side must be in [1, 16384]"},
           {"--size 20000x10", "each side must be in [1, 16384]"},
           {"--size -5x10", "--size '-5x10': expected WxH"},
           {"--fov 0", "--fov 0: must be in (0, 180) degrees"},
           {"--fov 180", "--fov 180: must be in (0, 180) degrees"},
           {"--fov nan", "must be in (0, 180) degrees"},
           {"--pixel-tol 100", "--pixel-tol 100: must be in [0.05, 8] pixels"},
           {"--eye 1,2,3", "--eye given without --target"},
           {"--eye 1,2,3 --target 1,2,3", "the same point"},
           {"--eye 0,0,9 --target 0,0,0 --up 0,0,1", "--up: zero or parallel"},
           {"--eye nan,0,9 --target 0,0,0", "--eye 'nan,0,9': X 'nan' is not finite"},
       })
    expectFailure(render, kTorusSphere, args, 2, message);
}

TEST(CliBadInput, OutputInAMissingFolderForEveryWritingCommand) {
  const std::string nowhere = out("nowhere");
  fs::remove_all(nowhere);
  for (const char* name : {"silhouettes", "volume"}) {
    const Command c{name, "-o " + quoted(nowhere + "/x.step") + " --report " + quoted(out("x.json")), {nowhere + "/x.step", out("x.json")}};
    expectFailure(c, kTorusSphere, "", 5, "nowhere/x.step: folder '" + nowhere + "' does not exist");
    const Command r{name, "-o " + quoted(out("x.step")) + " --report " + quoted(nowhere + "/x.json"), {out("x.step"), nowhere + "/x.json"}};
    expectFailure(r, kTorusSphere, "", 5, "does not exist");
  }
  const Command render{"render", "--size 64x48 -o " + quoted(nowhere + "/x.png"), {nowhere + "/x.png"}};
  expectFailure(render, kTorusSphere, "", 5, "does not exist");
  const Command mask{"render", "--size 64x48 -o " + quoted(out("x.png")) + " --shadow-mask " + quoted(nowhere + "/m.png"),
                     {out("x.png"), nowhere + "/m.png"}};
  expectFailure(mask, kTorusSphere, "", 5, "does not exist");
}

}  // namespace
}  // namespace sv::test
