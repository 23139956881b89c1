/// \file cli_help_test.cpp
/// Help and mistakes on the command line (cli/cli_help.h): --version; `shadowvol help CMD` is
/// `shadowvol CMD --help`; every subcommand's help has examples that are valid command lines
/// (run on a missing model they fail for the missing file, exit 3, never as a usage error) and
/// the exit codes; misspelt subcommands and options get the nearest name; parse errors point
/// to the subcommand's own help.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::vector<std::string> kCommands{"info", "silhouettes", "volume", "render", "access"};

/// The lines of `text` that start with "  shadowvol <command> " (the examples).
std::vector<std::string> examplesIn(const std::string& text, const std::string& command) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  shadowvol " + command + " ", 0) == 0) lines.push_back(line.substr(2));
  return lines;
}

TEST(CliHelp, Version) {
  const Outcome o = runShadowvol("--version");
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out, std::string("shadowvol ") + SV_VERSION + " (OpenCASCADE " + SV_OCCT_VERSION + ")\n");
  EXPECT_TRUE(o.err.empty()) << o.err;
}

TEST(CliHelp, HelpCommandIsTheCommandsHelp) {
  const Outcome top = runShadowvol("help"), topFlag = runShadowvol("--help");
  EXPECT_EQ(top.code, 0);
  EXPECT_EQ(top.out, topFlag.out);
  EXPECT_NE(top.out.find("shadowvol help COMMAND"), std::string::npos) << top.out;
  for (const std::string& c : kCommands) {
    SCOPED_TRACE(c);
    const Outcome help = runShadowvol("help " + c), flag = runShadowvol(c + " --help");
    EXPECT_EQ(help.code, 0) << help.err;
    EXPECT_EQ(flag.code, 0) << flag.err;
    EXPECT_EQ(help.out, flag.out);
    EXPECT_NE(help.out.find("shadowvol " + c), std::string::npos) << help.out;
  }
}

TEST(CliHelp, EveryHelpHasValidExamplesAndTheExitCodes) {
  // The examples name part.step and friends, which must not exist where they are run.
  const std::string dir = cliFolder() + "/examples";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const std::string& c : kCommands) {
    SCOPED_TRACE(c);
    const std::string help = runShadowvol(c + " --help").out;
    EXPECT_NE(help.find("Examples:"), std::string::npos) << help;
    for (const std::string code : {"  0 ", "  2 ", "  3 ", "  4 ", "  5 ", "  6 ", "  130 "})
      EXPECT_NE(help.find("\n" + code), std::string::npos) << "exit code" << code << " not in " << help;
    const std::vector<std::string> examples = examplesIn(help, c);
    EXPECT_GE(examples.size(), 2u) << help;
    EXPECT_LE(examples.size(), 3u) << help;
    for (const std::string& e : examples) {
      SCOPED_TRACE(e);
      const Outcome o = runShadowvol(e.substr(std::string("shadowvol ").size()), dir);
      EXPECT_EQ(o.code, 3) << o.err;
      EXPECT_NE(o.err.find("part.step: no such file"), std::string::npos) << o.err;
    }
    EXPECT_TRUE(fs::is_empty(dir)) << "an example wrote a file";
  }
}

TEST(CliHelp, MisspeltCommandsAndOptionsGetTheNearestName) {
  struct Case {
    std::string args, message;
  };
  const std::string m = quoted(kTorusSphere), o = " -o " + quoted(cliFolder() + "/h.step");
  for (const Case& c : {
           Case{"volum " + m, "shadowvol: 'volum' is not a shadowvol command; did you mean 'volume'? (commands: info, silhouettes, "
                              "volume, render, access; see shadowvol --help)"},
           Case{"silhouette " + m, "did you mean 'silhouettes'?"},
           Case{"acess " + m, "did you mean 'access'?"},
           Case{"help volum", "shadowvol: help: no command 'volum'; did you mean 'volume'?"},
           Case{"frobnicate", "shadowvol: 'frobnicate' is not a shadowvol command (commands: info,"},
           Case{"volume " + m + " --ligth dir:0,0,-1" + o,
                "shadowvol: volume: unknown option '--ligth'; did you mean '--light'? (see shadowvol volume --help)"},
           Case{"access " + m + " --dri 0,0,-1" + o, "access: unknown option '--dri'; did you mean '--dir'? (see shadowvol access --help)"},
           Case{"render " + m + " --light dir:0,0,-1 --shadow-mas m.png -o x.png", "did you mean '--shadow-mask'?"},
           Case{"volume " + m + " --light dir:0,0,-1 --with-modle" + o, "did you mean '--with-model'?"},
           Case{"info " + m + " --jsn", "info: unknown option '--jsn'; did you mean '--json'? (see shadowvol info --help)"},
           Case{"volume " + m + " --light dir:0,0,-1 --zzzzzzzz 3" + o, "volume: unknown option '--zzzzzzzz' (see shadowvol volume --help)"},
           Case{"volume " + m + " --light dir:0,0,-1", "shadowvol: volume: "},
           Case{"", "shadowvol: no command: give one of info, silhouettes, volume, render, access (see shadowvol --help)"},
       }) {
    SCOPED_TRACE(c.args);
    const Outcome r = runShadowvol(c.args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
  // A parse error of a subcommand points to its own help.
  const Outcome missing = runShadowvol("volume " + m + " --light dir:0,0,-1");  // no -o
  EXPECT_NE(missing.err.find("(see shadowvol volume --help)"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace sv::test
