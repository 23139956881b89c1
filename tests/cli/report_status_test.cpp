/// \file report_status_test.cpp
/// The report's "status" and "exit_code" against the exit code, on every exit path that comes
/// with a report, for every computing command: ok (0), partial (4: here a face stopped by
/// --max-patches, whose reason names the option), timed_out (6: --timeout while reading) and
/// cancelled (130: Ctrl-C while solving); the exit paths without a report (2, 3, 5) write none.
/// Also what every report carries: the version, the command line, the length unit.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::string kTeapotMug = std::string(SV_SAMPLES_DIR) + "/teapot_mug.step";

std::string at(const std::string& name) { return cliFolder() + "/" + name; }

/// `command` with its outputs (in the test folder) and the report's path.
struct CommandRun {
  std::string command;
  std::vector<std::string> outputs;
  std::string report;
};
CommandRun outputsOf(const std::string& command) {
  const std::string stem = at("st_" + command);
  if (command == "render") return {command, {stem + ".png"}, stem + ".json"};
  if (command == "access") return {command, {stem + ".step", stem + "_parting_lines.step"}, stem + ".json"};
  return {command, {stem + ".step"}, stem + ".json"};
}
std::string outputArgs(const CommandRun& r) {
  return (r.command == "render" ? " --size 48x32" : "") + std::string(" -o ") + quoted(r.outputs[0]) + " --report " + quoted(r.report);
}
std::string lightArg(const std::string& command) { return command == "access" ? " --dir dir:0,0,-1" : " --light dir:-1,-0.3,-0.5"; }
void clear(const CommandRun& r) {
  for (const std::string& f : r.outputs) fs::remove(f);
  fs::remove(r.report);
}

/// The report, after checking that its status and exit code are those of `code`.
nlohmann::json expectStatus(const CommandRun& r, const Outcome& o, int code, const std::string& status) {
  SCOPED_TRACE(r.command + ": " + status);
  EXPECT_EQ(o.code, code) << o.err;
  if (!fs::exists(r.report)) {
    ADD_FAILURE() << "no report";
    return {};
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(r.report));
  EXPECT_EQ(j["status"], status);
  EXPECT_EQ(j["exit_code"], o.code);
  EXPECT_EQ(j["version"], std::string("shadowvol ") + SV_VERSION + " (OpenCASCADE " + SV_OCCT_VERSION + ")");
  EXPECT_EQ(j["command_line"][0], "shadowvol");
  EXPECT_EQ(j["command_line"][1], r.command);
  for (const std::string& f : r.outputs) EXPECT_EQ(fs::exists(f), code == 0 || code == 4) << f;
  return j;
}

const std::vector<std::string> kCommands{"silhouettes", "volume", "render", "access"};

TEST(CliReportStatus, OkAndExitZero) {
  for (const std::string& c : kCommands) {
    const CommandRun r = outputsOf(c);
    clear(r);
    const Outcome o = runShadowvol(c + " " + quoted(kTorusSphere) + lightArg(c) + " -q" + outputArgs(r));
    const nlohmann::json j = expectStatus(r, o, 0, "ok");
    EXPECT_EQ(j["length_unit"], "mm");
    EXPECT_EQ(j["command_line"].size(), 10u + (c == "render" ? 2 : 0));
    EXPECT_EQ(j["timeout_ran_out"], false);
  }
}

/// --max-patches 1 stops the torus and the sphere at their first subdivision: exit 4, status
/// partial, the reason names the option on stderr and in the report.
TEST(CliReportStatus, PartialAndExitFour) {
  for (const std::string& c : kCommands) {
    const CommandRun r = outputsOf(c);
    clear(r);
    const Outcome o = runShadowvol(c + " " + quoted(kTorusSphere) + lightArg(c) + " --max-patches 1" + outputArgs(r));
    const nlohmann::json j = expectStatus(r, o, 4, "partial");
    EXPECT_NE(o.err.find("face(s) not finished, first face"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("work bound reached (1 patches); --max-patches raises the bound"), std::string::npos) << o.err;
    if (c == "silhouettes" || c == "volume") {
      ASSERT_FALSE(j["lights"][0]["faces_unfinished"].empty());
      EXPECT_NE(j["lights"][0]["faces_unfinished"][0]["reason"].get<std::string>().find("--max-patches"), std::string::npos);
    }
  }
  // A bound of 0 is no bound: refused.
  const Outcome zero = runShadowvol("volume " + quoted(kTorusSphere) + " --light dir:0,0,-1 --max-patches 0 -o " + quoted(at("z.step")));
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("--max-patches 0: must be 1 or more"), std::string::npos) << zero.err;
}

TEST(CliReportStatus, TimedOutAndExitSix) {
  for (const std::string& c : kCommands) {
    const CommandRun r = outputsOf(c);
    clear(r);
    const Outcome o = runShadowvol(c + " " + quoted(kTorusSphere) + lightArg(c) + " --timeout 1e-6" + outputArgs(r));
    const nlohmann::json j = expectStatus(r, o, 6, "timed_out");
    EXPECT_EQ(j["outputs_written"], false);
    EXPECT_NE(j["message"].get<std::string>().find("ran out while reading"), std::string::npos);
  }
}

/// Ctrl-C while the lights are solved (the teapot and the mug under fifty lights on one thread
/// take many seconds, the reading a fraction of one): exit 130, "interrupted" on stderr, no
/// output, the report's status cancelled.
TEST(CliReportStatus, CancelledAndExit130) {
  // One command (3 s each): the others solve through the same runContourJob.
  for (const std::string c : {"volume"}) {
    const CommandRun r = outputsOf(c);
    clear(r);
    std::vector<std::string> args{c, kTeapotMug, "--threads", "1", "--tol", "1e-9", "-o", r.outputs[0], "--report", r.report};
    for (int k = 0; k < 50; ++k) args.insert(args.end(), {"--light", "dir:" + std::to_string(-0.2 - 0.02 * k) + ",-0.5,-0.8"});
    const Outcome o = runShadowvolInterrupted(args, 3.0);
    const nlohmann::json j = expectStatus(r, o, 130, "cancelled");
    EXPECT_EQ(o.err, "shadowvol: " + kTeapotMug + ": interrupted; no output written\n");
    EXPECT_EQ(j["outputs_written"], false);
  }
}

/// Ctrl-C while OpenCASCADE reads the model (0.03 s after the command's handler is in place; the
/// teapot and the mug take about 0.3 s to read since the direct conversion — 0.2 s landed after
/// the reading sometimes — more under the sanitizers): the command ends at once, exit 130, the
/// report says cancelled. (OpenCASCADE's own handlers, installed while it reads, used to
/// swallow it: the command then ran to the end.)
TEST(CliReportStatus, CancelledWhileReading) {
  for (const std::string c : {"volume", "access"}) {
    const CommandRun r = outputsOf(c);
    clear(r);
    std::vector<std::string> args{c, kTeapotMug, "-o", r.outputs[0], "--report", r.report};
    if (c == "access") args.insert(args.end(), {"--dir", "0,0,-1"});
    else args.insert(args.end(), {"--light", "dir:0,0,-1"});
    const Outcome o = runShadowvolInterrupted(args, 0.03);
    const nlohmann::json j = expectStatus(r, o, 130, "cancelled");
    EXPECT_EQ(o.err, "shadowvol: " + kTeapotMug + ": interrupted while reading the model; no output written\n");
  }
}

/// The length unit of the report: coordinates are millimetres whatever the file declares. The
/// sample in metres (its SI_UNIT(.MILLI.,.METRE.) made SI_UNIT($,.METRE.)) has a diagonal a
/// thousand times the sample's.
TEST(CliReportStatus, LengthUnitIsTheMillimetre) {
  std::string text = slurp(kTorusSphere);
  const std::string mm = "SI_UNIT(.MILLI.,.METRE.)", m = "SI_UNIT($,.METRE.)";
  int replaced = 0;
  for (size_t p; (p = text.find(mm)) != std::string::npos; ++replaced) text.replace(p, mm.size(), m);
  ASSERT_GT(replaced, 0);
  const std::string metres = at("in_metres.step");
  writeFile(metres, text);
  double diagonal[2] = {0, 0};
  int k = 0;
  for (const std::string& model : {kTorusSphere, metres}) {
    const std::string json = at("unit.json");
    fs::remove(json);
    const Outcome o = runShadowvol("silhouettes " + quoted(model) + " --light dir:-1,-0.3,-0.5 --tol 1e-4 -q -o " + quoted(at("unit.step")) +
                                   " --report " + quoted(json));
    ASSERT_EQ(o.code, 0) << o.err;
    const nlohmann::json j = nlohmann::json::parse(slurp(json));
    EXPECT_EQ(j["length_unit"], "mm");
    diagonal[k++] = j["diagonal"].get<double>();
  }
  EXPECT_NEAR(diagonal[1], 1000 * diagonal[0], 1e-9 * diagonal[1]);
}

TEST(CliReportStatus, NoReportWithoutAResult) {
  const CommandRun r = outputsOf("volume");
  struct Case {
    std::string args;
    int code;
  };
  for (const Case& c : {Case{quoted(kTorusSphere) + " --light dir:0,0,0", 2}, Case{quoted(at("missing.step")) + " --light dir:0,0,-1", 3},
                        Case{quoted(kTorusSphere) + " --light dir:0,0,-1 --report " + quoted(at("nowhere/r.json")), 5}}) {
    clear(r);
    const Outcome o = runShadowvol("volume " + c.args + " -o " + quoted(r.outputs[0]) +
                                   (c.code == 5 ? "" : " --report " + quoted(r.report)));
    EXPECT_EQ(o.code, c.code) << o.err;
    EXPECT_FALSE(fs::exists(r.report));
    EXPECT_FALSE(fs::exists(r.outputs[0]));
  }
}

}  // namespace
}  // namespace sv::test
