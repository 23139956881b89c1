/// \file output_files_test.cpp
/// What a command may write (cli/output_files.h): an output that is one of the inputs — the
/// same file by another name, through a symbolic or a hard link — is refused for every flag of
/// every subcommand (exit 2, one line, the input's bytes unchanged, nothing written); an output
/// name whose extension is not the flag's format is refused (exit 2, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::string kTorusScene = std::string(SV_SAMPLES_DIR) + "/torus_sphere.scene";

std::string at(const std::string& name) { return cliFolder() + "/" + name; }

/// A fresh copy of `source` at `name` (so that a wrong write could only spoil the copy).
std::string copyOf(const std::string& source, const std::string& name) {
  const std::string p = at(name);
  fs::remove(p);
  fs::copy_file(source, p);
  return p;
}

/// Run the command, expect exit 2 with one line carrying `message`, every file of `unchanged`
/// with its bytes as before, and none of `absent`.
void expectRefused(const std::string& args, const std::string& message, const std::vector<std::string>& unchanged,
                   const std::vector<std::string>& absent) {
  SCOPED_TRACE(args);
  std::vector<std::string> before;
  for (const std::string& f : unchanged) before.push_back(slurp(f));
  for (const std::string& f : absent) fs::remove(f);
  const Outcome o = runShadowvol(args);
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(o.err.rfind("shadowvol: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find(message), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  for (size_t i = 0; i < unchanged.size(); ++i) {
    EXPECT_FALSE(before[i].empty()) << unchanged[i];
    EXPECT_TRUE(slurp(unchanged[i]) == before[i]) << unchanged[i] << " was changed";
  }
  for (const std::string& f : absent) EXPECT_FALSE(fs::exists(f)) << f;
}

TEST(CliOutputFiles, AnOutputThatIsAnInputIsRefusedForEveryFlag) {
  const std::string model = copyOf(kTorusSphere, "in_model.step");
  const std::string scene = copyOf(kTorusScene, "in_model.scene");
  // The same file by other names: a symbolic link, a hard link, a path through "..".
  const std::string symlink = at("in_symlink.step"), hardlink = at("in_hardlink.step");
  fs::remove(symlink);
  fs::remove(hardlink);
  fs::create_symlink(model, symlink);
  fs::create_hard_link(model, hardlink);
  fs::create_directories(at("sub"));
  const std::string dotted = at("sub/../in_model.step");
  const std::string m = quoted(model), light = " --light dir:-0.3,-0.5,-0.8 ";
  const std::string step = at("io_out.step"), json = at("io_out.json"), png = at("io_out.png");
  const std::vector<std::string> inputs{model, scene};

  for (const std::string command : {"silhouettes", "volume"}) {
    for (const std::string& same : {model, symlink, hardlink, dotted}) {
      expectRefused(command + " " + m + light + "-o " + quoted(same) + " --report " + quoted(json), "-o is the input", inputs, {json});
      expectRefused(command + " " + m + light + "-o " + quoted(step) + " --report " + quoted(same), "--report is the input", inputs,
                    {step});
    }
    expectRefused(command + " " + m + " --scene " + quoted(scene) + " -o " + quoted(step) + " --report " + quoted(scene),
                  "--report is the input", inputs, {step});
  }
  // render: its image and mask are PNG, so the model is given a .png name to be one of them.
  const std::string pngModel = copyOf(kTorusSphere, "in_model.png");
  const std::string vol = copyOf(kTorusSphere, "in_volumes.step");
  const std::string r = "render " + m + light + "--size 32x24 ";
  expectRefused("render " + quoted(pngModel) + light + "--size 32x24 -o " + quoted(pngModel), "-o is the input", {pngModel}, {});
  expectRefused("render " + quoted(pngModel) + light + "--size 32x24 -o " + quoted(png) + " --shadow-mask " + quoted(pngModel),
                "--shadow-mask is the input", {pngModel}, {png});
  expectRefused(r + "-o " + quoted(png) + " --report " + quoted(symlink), "--report is the input", inputs, {png});
  expectRefused(r + "--volumes " + quoted(vol) + " -o " + quoted(png) + " --report " + quoted(vol), "--report is the input", {vol},
                {png});
  // access: the split part, the parting lines and the report.
  const std::string a = "access " + m + " --dir dir:0,0,-1 ";
  expectRefused(a + "-o " + quoted(hardlink), "-o is the input", inputs, {});
  expectRefused(a + "-o " + quoted(step) + " --parting-lines " + quoted(symlink), "--parting-lines is the input", inputs, {step});
  expectRefused(a + "-o " + quoted(step) + " --report " + quoted(dotted), "--report is the input", inputs, {step});
  // Two outputs that are one file: a link to a file already there (written before).
  const std::string earlier = at("io_earlier.step"), earlierLink = at("io_earlier_link.step");
  writeFile(earlier, "ISO-10303-21;\n");
  fs::remove(earlierLink);
  fs::create_symlink(earlier, earlierLink);
  expectRefused(a + "-o " + quoted(earlier) + " --parting-lines " + quoted(earlierLink),
                "two outputs name the same file (-o and --parting-lines)", {model, earlier}, {});
}

TEST(CliOutputFiles, AnOutputNameOfAnotherFormatIsRefused) {
  const std::string m = quoted(kTorusSphere), light = " --light dir:-0.3,-0.5,-0.8 ";
  struct Case {
    std::string args, message;
    std::vector<std::string> absent;
  };
  const std::string stl = at("fmt.stl"), jpg = at("fmt.jpg"), png = at("fmt.png"), step = at("fmt.step");
  const std::vector<Case> cases = {
      {"silhouettes " + m + light + "-o " + quoted(stl), "fmt.stl: -o writes STEP: the name must end in .step or .stp (got '.stl')", {stl}},
      {"volume " + m + light + "-o " + quoted(jpg), "-o writes STEP: the name must end in .step or .stp (got '.jpg')", {jpg}},
      {"volume " + m + light + "-o -", "-: -o writes STEP: the name must end in .step or .stp (it has no extension)", {"-"}},
      {"render " + m + light + "-o " + quoted(jpg), "fmt.jpg: -o writes PNG: the name must end in .png (got '.jpg')", {jpg}},
      {"render " + m + light + "-o " + quoted(png) + " --shadow-mask " + quoted(step), "--shadow-mask writes PNG", {png, step}},
      {"render " + m + light + "-o " + quoted(step), "-o writes PNG", {step}},
      {"access " + m + " --dir 0,0,-1 -o " + quoted(at("fmt.obj")), "-o writes STEP", {at("fmt.obj")}},
      {"access " + m + " --dir 0,0,-1 -o " + quoted(step) + " --parting-lines " + quoted(at("fmt.igs")),
       "--parting-lines writes STEP: the name must end in .step or .stp (got '.igs')",
       {step}},
  };
  for (const Case& c : cases) expectRefused(c.args, c.message, {kTorusSphere}, c.absent);
}

TEST(CliOutputFiles, ExtensionsAreCaseInsensitive) {
  const std::string upper = at("fmt_upper.STP");
  fs::remove(upper);
  const Outcome o = runShadowvol("silhouettes " + quoted(kTorusSphere) + " --light dir:-0.3,-0.5,-0.8 -q -o " + quoted(upper));
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(slurp(upper).rfind("ISO-10303-21;", 0), 0u);
}

}  // namespace
}  // namespace sv::test
