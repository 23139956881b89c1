/// \file info_test.cpp
/// `shadowvol info`: exit codes, summary and one-line errors, on generated and bad files.
#include <gtest/gtest.h>

#include "cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "occ_bridge/step_writer.h"

namespace {

namespace fs = std::filesystem;

const std::string& folder() { return sv::test::cliFolder(); }
using sv::test::Outcome;
using sv::test::slurp;
Outcome run(const std::string& args) { return sv::test::runShadowvol(args); }
using sv::test::quoted;

// A two-face STEP file written by the bridge.
const std::string& goodFile() {
  static const std::string path = [] {
    sv::BSplineSurface s;
    s.degreeU = s.degreeV = 1;
    s.knotsU = s.knotsV = {0, 0, 1, 1};
    s.nu = s.nv = 2;
    s.poles = {{0, 0, 0, 1}, {0, 1, 0, 1}, {1, 0, 0, 1}, {1, 1, 0.5, 1}};
    sv::BSplineSurface t = s;
    for (auto& p : t.poles) p.z += 2;
    const std::string p = folder() + "/good.step";
    const sv::occ::WriteResult w = sv::occ::writeSurfacesStep(p, {{"g", {{"a", s, std::nullopt, false}, {"b", t, std::nullopt, false}}}});
    EXPECT_TRUE(w.ok()) << w.message;
    return p;
  }();
  return path;
}

std::string writeText(const std::string& name, const std::string& text) {
  const std::string p = folder() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// stderr is exactly one line "shadowvol: <file>: <reason>".
void expectOneLineError(const Outcome& r, const std::string& file) {
  const std::string prefix = "shadowvol: " + file + ": ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
  EXPECT_GT(r.err.size(), prefix.size() + 1) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST(CliInfo, SummaryOfAGoodFile) {
  const Outcome r = run("info " + quoted(goodFile()));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("faces:       2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("free 8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("diagonal"), std::string::npos) << r.out;
}

TEST(CliInfo, Json) {
  const Outcome r = run("info --json " + quoted(goodFile()));
  EXPECT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["faces"]["total"], 2);
  EXPECT_EQ(j["edges"]["free"], 8);
  EXPECT_EQ(j["status"], "ok");
}

TEST(CliInfo, MissingFile) {
  const std::string p = folder() + "/missing.step";
  const Outcome r = run("info " + quoted(p));
  EXPECT_EQ(r.code, 3);
  expectOneLineError(r, p);
  EXPECT_TRUE(r.out.empty());
}

TEST(CliInfo, NotStep) {
  const std::string p = writeText("notes.txt", "hello\n");
  const Outcome r = run("info " + quoted(p));
  EXPECT_EQ(r.code, 3);
  expectOneLineError(r, p);
}

TEST(CliInfo, EmptyFile) {
  const std::string p = writeText("empty.step", "");
  const Outcome r = run("info " + quoted(p));
  EXPECT_EQ(r.code, 3);
  expectOneLineError(r, p);
}

TEST(CliInfo, Truncated) {
  const std::string text = slurp(goodFile());
  const std::string p = writeText("half.step", text.substr(0, text.size() / 2));
  const Outcome r = run("info " + quoted(p));
  EXPECT_EQ(r.code, 3);
  expectOneLineError(r, p);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
}

TEST(CliUsage, NoSubcommand) {
  const Outcome r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("shadowvol: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST(CliUsage, UnknownSubcommand) { EXPECT_EQ(run("frobnicate x").code, 2); }
TEST(CliUsage, InfoWithoutFile) { EXPECT_EQ(run("info").code, 2); }
TEST(CliUsage, UnknownOption) { EXPECT_EQ(run("info --bogus " + quoted(goodFile())).code, 2); }
TEST(CliUsage, Help) {
  const Outcome r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("info"), std::string::npos);
}

}  // namespace

namespace {

// --cache DIR (and SHADOWVOL_CACHE): a second `silhouettes` run on the same file reads its model
// from the cache ("from the model cache" in `info`) and writes the same bytes (STEP data
// section and report's curves) as a run without the cache; a corrupted entry is reported as
// rebuilt and gives the same output again.
TEST(CliCache, SameOutputsWithAndWithoutTheCacheAndACorruptEntryRebuilt) {
  const std::string model = std::string(SV_SAMPLES_DIR) + "/part_undercut.step";
  const std::string cache = folder() + "/model_cache";
  fs::remove_all(cache);
  const std::string light = " --light dir:0.2,0.1,-1 ";
  auto silhouettes = [&](const std::string& out, const std::string& extra) {
    const Outcome o = run("silhouettes " + quoted(model) + light + "-o " + quoted(out) + extra);
    EXPECT_EQ(o.code, 0) << o.err;
    return o;
  };
  const std::string plain = folder() + "/cache_plain.step";
  silhouettes(plain, "");
  const std::string data = sv::test::stepDataSection(plain);
  ASSERT_FALSE(data.empty());
  for (int k = 0; k < 2; ++k) {  // stored, then hit
    const std::string out = folder() + "/cache_" + std::to_string(k) + ".step";
    silhouettes(out, " --cache " + quoted(cache));
    EXPECT_EQ(sv::test::stepDataSection(out), data) << "run " << k;
  }
  const Outcome info = run("info " + quoted(model) + " --cache " + quoted(cache));
  EXPECT_NE(info.out.find("(from the model cache)"), std::string::npos) << info.out;
  // SHADOWVOL_CACHE names the cache when --cache is not given; neither: no cache.
  ::setenv("SHADOWVOL_CACHE", cache.c_str(), 1);
  const Outcome env = run("info " + quoted(model));
  ::unsetenv("SHADOWVOL_CACHE");
  EXPECT_NE(env.out.find("(from the model cache)"), std::string::npos) << env.out;
  const Outcome none = run("info " + quoted(model));
  EXPECT_EQ(none.out.find("(from the model cache)"), std::string::npos) << none.out;
  // Corrupt the entry: one byte flipped.
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache)) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 1u);
  std::string bytes = slurp(entries[0].string());
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0x11);
  std::ofstream(entries[0], std::ios::binary | std::ios::trunc) << bytes;
  const std::string rebuilt = folder() + "/cache_rebuilt.step";
  const Outcome o = silhouettes(rebuilt, " --cache " + quoted(cache));
  EXPECT_NE(o.err.find("model cache entry rebuilt: checksum mismatch"), std::string::npos) << o.err;
  EXPECT_EQ(sv::test::stepDataSection(rebuilt), data);
  fs::remove_all(cache);
}

}  // namespace
