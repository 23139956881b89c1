/// \file cmd_silhouettes.cpp
/// `shadowvol silhouettes MODEL.step --light SPEC ... -o CURVES.step [--tol T] [--report R.json]
/// [--threads N] [--scene FILE]`: interior silhouettes (Sec. 3.1 of the paper) of every face for
/// every light. The work is sv::modelSilhouettes; this file checks the arguments, reads, writes
/// and prints.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "light_spec.h"
#include "occ_bridge/step_reader.h"
#include "occ_bridge/step_writer.h"
#include "scene_file.h"
#include "shadowvol/model_silhouettes.h"
#include "shadowvol/tolerances.h"

namespace sv::cli {
namespace {

namespace fs = std::filesystem;

/// Range of --tol accepted by the command (relative to the bounding-box diagonal). Narrower
/// than the solver's [tol::kMinModelTol, tol::kMaxModelTol]: below 1e-10 the fitted curves
/// approach the rounding of the surface evaluation on real parts, above 1e-3 they are too
/// coarse to cast shadow surfaces from.
constexpr double kMinCliTol = 1e-10;
constexpr double kMaxCliTol = 1e-3;

std::atomic<bool> gInterrupted{false};
extern "C" void onSigint(int) { gInterrupted.store(true); }

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The folder a file would be written to ("." for a bare name).
fs::path folderOf(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? fs::path(".") : p;
}

/// Empty when `path` can be written (its folder exists and it is not a folder), else the reason.
std::string outputProblem(const std::string& path) {
  std::error_code ec;
  const fs::path folder = folderOf(path);
  if (!fs::is_directory(folder, ec)) return "folder '" + folder.string() + "' does not exist";
  if (fs::is_directory(path, ec)) return "is a folder";
  return {};
}

/// Write text to a temporary file beside `path` and rename it onto `path`; on failure nothing
/// is left behind and the reason is returned.
std::string writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot create '" + tmp + "'";
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      return "cannot write '" + tmp + "'";
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return "cannot rename the temporary file: " + ec.message();
  }
  return {};
}

/// Progress on stderr, only for a terminal: one line rewritten in place.
struct Progress {
  bool enabled = ::isatty(STDERR_FILENO) == 1;
  void show(int light, int lights, const std::string& spec, int done, int total) const {
    if (!enabled) return;
    std::fprintf(stderr, "\rshadowvol: light %d/%d %s: face %d/%d", light, lights, spec.c_str(), done, total);
    std::fflush(stderr);
  }
  void clear() const {
    if (!enabled) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
};

/// What one light produced, in face order.
struct LightRun {
  LightSpec spec;
  ModelSilhouettes result;
  double solveMs = 0;
};

nlohmann::json lightReport(const LightRun& run, const Model& model, double diagonal) {
  nlohmann::json curves = nlohmann::json::array(), edgeOn = nlohmann::json::array(),
                 unfinished = nlohmann::json::array();
  long singular = 0;
  double facesMs = 0;
  for (size_t i = 0; i < run.result.faces.size(); ++i) {
    const FaceSilhouettes& f = run.result.faces[i];
    const int sourceFace = model.faces[i].sourceIndex + 1;  // 1-based, as in the file
    for (size_t k = 0; k < f.curves.size(); ++k) {
      const SilhouetteCurve& c = f.curves[k];
      curves.push_back({{"kind", "silhouette"},
                        {"name", "face " + std::to_string(sourceFace) + " silhouette " + std::to_string(k + 1)},
                        {"source_face", sourceFace},
                        {"source_type", toString(model.faces[i].originalType)},
                        {"degree", c.xyz.degree},
                        {"poles", c.xyz.poleCount()},
                        {"closed", c.closed},
                        {"start", c.closed ? "closed" : toString(c.startEnd)},
                        {"end", c.closed ? "closed" : toString(c.endEnd)},
                        {"max_residual", c.maxResidual},
                        {"max_distance", c.maxDistance},
                        {"max_distance_rel", diagonal > 0 ? c.maxDistance / diagonal : 0.0},
                        {"length", c.length}});
    }
    if (f.edgeOn) edgeOn.push_back(sourceFace);
    if (!f.finished) unfinished.push_back({{"face", sourceFace}, {"reason", f.message}});
    singular += static_cast<long>(f.singularPoints.size());
    facesMs += f.stats.millis;
  }
  const SilhouetteStats& t = run.result.total;
  return {{"spec", run.spec.text},
          {"curves", curves},
          {"faces_edge_on", edgeOn},
          {"faces_unfinished", unfinished},
          {"singular_points", singular},
          {"stats",
           {{"patches_visited", t.patchesVisited},
            {"patches_pruned", t.patchesPruned},
            {"leaves", t.leaves},
            {"singular_boxes", t.singularBoxes},
            {"newton_steps", t.newtonSteps}}},
          {"timing_ms", {{"solve", run.solveMs}, {"faces_sum", facesMs}}}};
}

occ::CurveGroup curveGroup(const LightRun& run, int lightIndex, const Model& model) {
  occ::CurveGroup g;
  g.name = "light " + std::to_string(lightIndex + 1) + " " + run.spec.text;
  for (size_t i = 0; i < run.result.faces.size(); ++i) {
    const int sourceFace = model.faces[i].sourceIndex + 1;
    const auto& curves = run.result.faces[i].curves;
    for (size_t k = 0; k < curves.size(); ++k)
      g.items.push_back({"face " + std::to_string(sourceFace) + " silhouette " + std::to_string(k + 1), curves[k].xyz});
  }
  return g;
}

std::string formatTol(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

}  // namespace

CLI::App* addSilhouettesCommand(CLI::App& app, SilhouettesOptions& options) {
  CLI::App* cmd = app.add_subcommand("silhouettes", "Interior silhouette curves of every face for one or more lights");
  cmd->add_option("model", options.model, "STEP file (AP203/AP214/AP242)")->required();
  cmd->add_option("--light", options.lights,
                  "Light: dir:X,Y,Z (direction the light travels) or point:X,Y,Z (position); repeatable; "
                  "overrides the scene's lights")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-o,--output", options.output, "Output STEP file: one curve group per light")->required();
  cmd->add_option("--tol", options.tol,
                  "Distance tolerance relative to the model's bounding-box diagonal, in [1e-10, 1e-3] (default 1e-7)");
  cmd->add_option("--report", options.report, "Write a JSON report of every curve, face problems, stats and timing");
  cmd->add_option("--threads", options.threads, "Worker threads (default: all hardware threads)");
  cmd->add_option("--face-timeout", options.faceTimeout,
                  "Seconds one face may take before it is reported as not finished (default 60; 0 = no limit)");
  cmd->add_option("--scene", options.scene, "Scene preset (*.scene) whose light lines are used when no --light is given");
  return cmd;
}

int runSilhouettes(const SilhouettesOptions& options) {
  // Check the arguments before reading anything.
  if (!(options.tol >= kMinCliTol && options.tol <= kMaxCliTol)) {
    reportError("--tol " + formatTol(options.tol) + ": out of range [1e-10, 1e-3] (relative to the bounding-box diagonal)");
    return kExitUsage;
  }
  if (options.threads < 0) {
    reportError("--threads " + std::to_string(options.threads) + ": must be 1 or more (0 = all hardware threads)");
    return kExitUsage;
  }
  if (!(options.faceTimeout >= 0) || !std::isfinite(options.faceTimeout)) {
    reportError("--face-timeout " + std::to_string(options.faceTimeout) + ": must be a number of seconds >= 0");
    return kExitUsage;
  }
  std::vector<LightSpec> lights;
  for (const std::string& text : options.lights) {
    const LightSpecResult l = parseLightSpec(text);
    if (!l.ok) {
      reportError("--light '" + text + "': " + l.error);
      return kExitUsage;
    }
    lights.push_back(l.spec);
  }
  if (!options.scene.empty()) {
    const SceneResult s = readSceneFile(options.scene);
    if (!s.ok) {
      reportError("--scene " + s.error);
      return kExitUsage;
    }
    if (lights.empty()) lights = s.scene.lights;  // command-line lights override the scene's
  }
  if (lights.empty()) {
    reportError(options.scene.empty() ? "no light: give --light SPEC or --scene FILE"
                                      : "no light: " + options.scene + " has no light line and no --light was given");
    return kExitUsage;
  }
  if (!options.report.empty() && fs::absolute(options.report) == fs::absolute(options.output)) {
    reportError(options.report + ": --report and -o name the same file");
    return kExitUsage;
  }
  for (const std::string* out : {&options.output, &options.report}) {
    if (out->empty()) continue;
    const std::string problem = outputProblem(*out);
    if (!problem.empty()) {
      reportError(*out + ": " + problem);
      return kExitOutput;
    }
  }

  // Read the model; a partial model is still processed.
  auto t0 = std::chrono::steady_clock::now();
  const occ::ReadResult read = occ::readStep(options.model);
  const double readMs = msSince(t0);
  if (!occ::hasModel(read.status)) {
    reportError(read.message);
    return kExitInput;
  }
  const Model& model = read.model;
  const double diagonal = model.box.diagonal();

  // Solve every light; Ctrl-C stops at the next face and writes nothing.
  gInterrupted.store(false);
  auto previous = std::signal(SIGINT, onSigint);
  const Progress progress;
  std::vector<LightRun> runs;
  t0 = std::chrono::steady_clock::now();
  for (size_t li = 0; li < lights.size() && !gInterrupted.load(); ++li) {
    ModelSilhouetteOptions opt;
    opt.face.tol = options.tol;
    opt.face.diagonal = diagonal;
    opt.face.timeBudgetMs = options.faceTimeout * 1000;
    opt.threads = options.threads;
    opt.cancel = &gInterrupted;
    const int lightNo = static_cast<int>(li) + 1, lightCount = static_cast<int>(lights.size());
    const std::string& spec = lights[li].text;
    if (progress.enabled)
      opt.progress = [&progress, lightNo, lightCount, &spec](int done, int total) {
        progress.show(lightNo, lightCount, spec, done, total);
      };
    const auto tl = std::chrono::steady_clock::now();
    LightRun run{lights[li], modelSilhouettes(model, lights[li].light, opt), 0};
    run.solveMs = msSince(tl);
    runs.push_back(std::move(run));
  }
  const double solveMs = msSince(t0);
  progress.clear();
  std::signal(SIGINT, previous);
  if (gInterrupted.load()) {
    reportError(options.model + ": interrupted; nothing written");
    return kExitInterrupted;
  }

  // Write the curves, then the report (each through a temporary file and a rename).
  t0 = std::chrono::steady_clock::now();
  std::vector<occ::CurveGroup> groups;
  for (size_t li = 0; li < runs.size(); ++li) groups.push_back(curveGroup(runs[li], static_cast<int>(li), model));
  const occ::WriteResult written = occ::writeCurvesStep(options.output, groups);
  if (!written.ok()) {
    reportError(written.message);
    return kExitOutput;
  }
  const double writeMs = msSince(t0);
  if (!options.report.empty()) {
    nlohmann::json lightsJson = nlohmann::json::array();
    for (const LightRun& run : runs) lightsJson.push_back(lightReport(run, model, diagonal));
    nlohmann::json notConverted = nlohmann::json::array();
    for (const FaceProblem& p : model.problems) notConverted.push_back({{"face", p.face + 1}, {"reason", p.reason}});
    const nlohmann::json report = {{"model", options.model},
                                   {"status", occ::toString(read.status)},
                                   {"faces", model.faces.size() + model.problems.size()},
                                   {"faces_not_converted", notConverted},
                                   {"tolerance", options.tol},
                                   {"diagonal", diagonal},
                                   {"lights", lightsJson},
                                   {"timing_ms", {{"read", readMs}, {"solve", solveMs}, {"write", writeMs}}}};
    const std::string problem = writeFileAtomically(options.report, report.dump(2) + "\n");
    if (!problem.empty()) {
      std::remove(options.output.c_str());  // both outputs or neither
      reportError(options.report + ": " + problem);
      return kExitOutput;
    }
  }

  // Partial results: faces not converted, or faces the solver did not finish.
  int code = kExitOk;
  if (read.status == occ::ReadStatus::Partial) {
    reportError(read.message);
    code = kExitPartial;
  }
  for (size_t li = 0; li < runs.size(); ++li) {
    const int n = runs[li].result.unfinishedFaces;
    if (n == 0) continue;
    int first = -1;
    for (size_t i = 0; i < runs[li].result.faces.size() && first < 0; ++i)
      if (!runs[li].result.faces[i].finished) first = model.faces[i].sourceIndex + 1;
    reportError(options.model + ": light " + std::to_string(li + 1) + " " + runs[li].spec.text + ": " +
                std::to_string(n) + " face(s) not finished, first face " + std::to_string(first) +
                (options.report.empty() ? "" : " (listed in the report)"));
    code = kExitPartial;
  }
  return code;
}

}  // namespace sv::cli
