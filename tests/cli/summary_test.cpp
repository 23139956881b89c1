/// \file summary_test.cpp
/// What a command says on success: one line per output on stderr, "shadowvol: <path>: <what,
/// counts> (<seconds> s)", the counts equal to those of its report; nothing with -q. Progress
/// on a terminal (run under script(1)): short lines, "direction" for access, directions with
/// few digits.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::string kUndercut = std::string(SV_SAMPLES_DIR) + "/part_undercut.step";

std::string at(const std::string& name) { return cliFolder() + "/" + name; }

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

/// The summary line of `path`: checks its form and returns what it says ("" when missing).
std::string summaryOf(const std::vector<std::string>& lines, const std::string& path) {
  const std::string head = "shadowvol: " + path + ": ";
  for (const std::string& l : lines)
    if (l.rfind(head, 0) == 0) {
      const std::string rest = l.substr(head.size());
      std::smatch m;
      EXPECT_TRUE(std::regex_match(rest, m, std::regex(R"((.*) \(\d+\.\d\d s\))"))) << l;
      return m.size() > 1 ? m[1].str() : rest;
    }
  ADD_FAILURE() << "no summary line for " << path;
  return {};
}

nlohmann::json reportAt(const std::string& p) { return nlohmann::json::parse(slurp(p)); }

TEST(CliSummary, OneLinePerOutputWithTheReportsCounts) {
  const std::string step = at("sum.step"), json = at("sum.json");
  const std::string light = " --light dir:-1,-0.3,-0.5 ";
  // silhouettes
  Outcome o = runShadowvol("silhouettes " + quoted(kTorusSphere) + light + "-o " + quoted(step) + " --report " + quoted(json));
  ASSERT_EQ(o.code, 0) << o.err;
  std::vector<std::string> lines = linesOf(o.err);
  EXPECT_EQ(lines.size(), 2u) << o.err;
  nlohmann::json j = reportAt(json);
  EXPECT_EQ(summaryOf(lines, step), std::to_string(j["lights"][0]["curves"].size()) + " contour curves of 1 light");
  EXPECT_EQ(summaryOf(lines, json), "report, status ok");
  // volume, two lights
  o = runShadowvol("volume " + quoted(kTorusSphere) + light + "--light point:6.9,2.1,5 -o " + quoted(step) + " --report " + quoted(json));
  ASSERT_EQ(o.code, 0) << o.err;
  lines = linesOf(o.err);
  EXPECT_EQ(lines.size(), 2u) << o.err;
  j = reportAt(json);
  EXPECT_EQ(summaryOf(lines, step),
            std::to_string(j["lights"][0]["surfaces"].size() + j["lights"][1]["surfaces"].size()) + " shadow surfaces of 2 lights");
  // render with a mask
  const std::string png = at("sum.png"), mask = at("sum_mask.png");
  o = runShadowvol("render " + quoted(kTorusSphere) + light + "--size 48x32 -o " + quoted(png) + " --shadow-mask " + quoted(mask) +
                   " --report " + quoted(json));
  ASSERT_EQ(o.code, 0) << o.err;
  lines = linesOf(o.err);
  EXPECT_EQ(lines.size(), 3u) << o.err;
  j = reportAt(json);
  EXPECT_EQ(summaryOf(lines, png), "48x32 image, 1 light, " + std::to_string(j["stats"]["shadow_surfaces"].get<int>()) + " shadow surfaces");
  EXPECT_TRUE(std::regex_match(summaryOf(lines, mask), std::regex(R"(48x32 shadow mask, \d+ pixels in shadow)")));
  // access: the pieces of the report, its accessible share
  const std::string lines_ = at("sum_parting_lines.step");
  o = runShadowvol("access " + quoted(kUndercut) + " --dir 0,0,-1 -o " + quoted(step) + " --report " + quoted(json));
  ASSERT_EQ(o.code, 0) << o.err;
  lines = linesOf(o.err);
  EXPECT_EQ(lines.size(), 3u) << o.err;
  j = reportAt(json);
  size_t pieces = 0;
  for (const auto& f : j["faces"]) pieces += f["pieces"].size();
  char share[32];
  std::snprintf(share, sizeof share, "%.1f%%", 100 * j["accessible_area"].get<double>() / j["total_area"].get<double>());
  EXPECT_EQ(summaryOf(lines, step), std::to_string(pieces) + " pieces of " + std::to_string(j["faces"].size()) + " faces, " + share +
                                        " of the area accessible");
  EXPECT_TRUE(std::regex_match(summaryOf(lines, lines_), std::regex(R"(\d+ parting-line curves? of 1 direction)")));
}

TEST(CliSummary, QuietSaysNothingOnSuccess) {
  for (const std::string& args : {"silhouettes " + quoted(kTorusSphere) + " --light dir:-1,-0.3,-0.5 -o " + quoted(at("q.step")),
                                  "volume " + quoted(kTorusSphere) + " --light dir:-1,-0.3,-0.5 --quiet -o " + quoted(at("q.step")),
                                  "render " + quoted(kTorusSphere) + " --light dir:-1,-0.3,-0.5 --size 16x12 -o " + quoted(at("q.png")),
                                  "access " + quoted(kUndercut) + " --dir 0,0,-1 -o " + quoted(at("q.step"))}) {
    const Outcome o = runShadowvol(args + " -q");
    EXPECT_EQ(o.code, 0) << args << ": " << o.err;
    EXPECT_TRUE(o.err.empty()) << args << ": " << o.err;
  }
}

/// The progress lines, as a terminal receives them (script(1) gives the command one).
TEST(CliSummary, ProgressOnATerminalIsShortAndSaysDirection) {
  if (!fs::exists("/usr/bin/script")) GTEST_SKIP() << "script(1) is not installed";
  const std::string cmd = std::string("'") + SHADOWVOL_EXE + "' access " + quoted(kUndercut) + " --dir 0.05,0.03,-1 -q -o " +
                          quoted(at("pr.step"));
  const std::string log = at("progress.txt");
  ASSERT_EQ(std::system(("script -qec " + quoted(cmd) + " /dev/null >" + quoted(log)).c_str()), 0);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("shadowvol: direction 1/1 dir:0.0499,0.0299,-0.998: face "), std::string::npos) << text;
  std::string segment;
  std::istringstream in(text);
  while (std::getline(in, segment, '\r')) {
    const std::string visible = std::regex_replace(segment, std::regex("\033\\[K|\n"), "");
    EXPECT_LT(visible.size(), 80u) << visible;
    EXPECT_FALSE(std::regex_search(visible, std::regex(R"(\d\.\d{5})"))) << "a long number: " << visible;
  }
}

}  // namespace
}  // namespace sv::test
