/// \file run_concurrency_test.cpp
/// sv::cli::run is reentrant (issue 20): no process-wide mutable state. Three different
/// commands — volume, render and access — run at once on three threads, each with its own
/// RunContext (token, error sink), and their outputs are compared byte for byte with the same
/// commands run one after the other: the STEP files' DATA sections (their headers carry the
/// file name and time), the PNG files whole, the reports without their timings and command
/// lines, and each run's error lines. A cancelled token stops only its own run.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "commands.h"

namespace sv::test {
namespace {

const std::string kSamples = SV_SAMPLES_DIR;

struct Job {
  std::string name;                   ///< output stem
  std::vector<std::string> args;      ///< without -o / --report
  std::string ext;                    ///< the output's extension
};

/// What one run produced, in comparable form.
struct Produced {
  int code = -1;
  std::string output;                 ///< DATA section (STEP) or whole bytes (PNG)
  nlohmann::json report;              ///< timings and command line removed
  std::vector<std::string> lines;     ///< the run's error lines, its folder removed
  bool readingAbandoned = false;      ///< OpenCASCADE left reading on its thread
};

const std::vector<Job>& jobs() {
  static const std::vector<Job> j = {
      {"volume", {"volume", kSamples + "/torus_sphere.step", "--scene", kSamples + "/torus_sphere.scene", "--threads", "2"}, ".step"},
      {"render", {"render", kSamples + "/teapot_mug.step", "--light", "dir:-0.3,-0.5,-0.8", "--light", "point:40,-60,90",
                  "--size", "120x80", "--threads", "2"}, ".png"},
      {"access", {"access", kSamples + "/part_undercut.step", "--dir", "0,0,-1", "--mould", "--threads", "2"}, ".step"},
  };
  return j;
}

Produced runOne(const Job& job, const std::string& folder, const CancelToken* token = nullptr) {
  std::filesystem::create_directories(folder);
  const std::string out = folder + "/" + job.name + job.ext, rep = folder + "/" + job.name + ".json";
  std::vector<std::string> args = job.args;
  args.insert(args.end(), {"-o", out, "--report", rep, "-q"});
  Produced p;
  cli::RunContext context;
  context.cancel = token;
  context.errors = [&p, &folder](const std::string& line) {
    std::string l = line;
    for (size_t at; (at = l.find(folder)) != std::string::npos;) l.erase(at, folder.size());
    p.lines.push_back(l);
  };
  p.code = cli::run(args, context);
  p.readingAbandoned = context.readingAbandoned;
  p.output = job.ext == ".step" ? stepDataSection(out) : slurp(out);
  if (std::filesystem::exists(rep)) {
    p.report = nlohmann::json::parse(slurp(rep));
    p.report.erase("command_line");
    p.report.erase("parting_lines_file");  // a path in the run's folder
    p.report.erase("timing_ms");
    if (p.report.contains("lights"))
      for (auto& l : p.report["lights"]) l.erase("timing_ms");
    if (p.report.contains("directions"))
      for (auto& d : p.report["directions"]) d.erase("timing_ms");
    if (p.report.contains("stats")) p.report["stats"].erase("timing_ms");
  }
  return p;
}

TEST(RunConcurrency, ThreeCommandsAtOnceEqualThemOneAfterTheOther) {
  const std::string base = cliFolder() + "/concurrency";
  std::vector<Produced> sequential, concurrent(jobs().size());
  for (const Job& j : jobs()) sequential.push_back(runOne(j, base + "/seq"));
  std::vector<std::thread> threads;
  for (size_t k = 0; k < jobs().size(); ++k)
    threads.emplace_back([k, &concurrent, &base] { concurrent[k] = runOne(jobs()[k], base + "/par"); });
  for (std::thread& t : threads) t.join();
  for (size_t k = 0; k < jobs().size(); ++k) {
    SCOPED_TRACE(jobs()[k].name);
    EXPECT_EQ(sequential[k].code, 0);
    ASSERT_FALSE(sequential[k].output.empty());
    EXPECT_EQ(concurrent[k].code, sequential[k].code);
    EXPECT_TRUE(concurrent[k].output == sequential[k].output) << "outputs differ";
    EXPECT_EQ(concurrent[k].report, sequential[k].report);
    EXPECT_EQ(concurrent[k].lines, sequential[k].lines);
  }
}

/// A token cancelled before the run stops that run only (130, nothing written), while another
/// run on another thread completes as it does alone. The stopped run starts no reading: a
/// reading abandoned on its thread would outlive this process's main and crash its exit.
TEST(RunConcurrency, ACancelledTokenStopsOnlyItsRun) {
  const std::string base = cliFolder() + "/concurrency_cancel";
  const Produced alone = runOne(jobs()[0], base + "/alone");
  CancelToken cancelled;
  cancelled.cancel();
  Produced stopped, other;
  std::thread a([&] { stopped = runOne(jobs()[1], base + "/stopped", &cancelled); });
  std::thread b([&] { other = runOne(jobs()[0], base + "/other"); });
  a.join();
  b.join();
  EXPECT_EQ(stopped.code, 130);
  EXPECT_FALSE(stopped.readingAbandoned);
  EXPECT_TRUE(stopped.output.empty());
  EXPECT_EQ(stopped.report["status"], "cancelled");
  ASSERT_EQ(stopped.lines.size(), 1u);
  EXPECT_NE(stopped.lines[0].find("interrupted"), std::string::npos) << stopped.lines[0];
  EXPECT_EQ(other.code, 0);
  EXPECT_TRUE(other.output == alone.output);
  EXPECT_EQ(other.report, alone.report);
}

}  // namespace
}  // namespace sv::test
