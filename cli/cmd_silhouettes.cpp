/// \file cmd_silhouettes.cpp
/// `shadowvol silhouettes MODEL.step --light SPEC ... -o CURVES.step [--tol T] [--report R.json]
/// [--threads N] [--scene FILE]`: every contour of every light as curves — interior
/// silhouettes (Sec. 3.1 of the paper) as the solver's maximal curves, shared-edge silhouettes
/// and free boundaries (Sec. 3.2) as pieces of their edges. The work is sv::modelContours;
/// this file writes and prints.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.h"
#include "command_runs.h"
#include "report_json.h"
#include "occ_bridge/step_writer.h"
#include "output_files.h"

namespace sv::cli {
namespace {

occ::CurveGroup curveGroup(const LightRun& run, int lightIndex, const Model& model) {
  occ::CurveGroup g;
  g.name = "light " + std::to_string(lightIndex + 1) + " " + run.spec.text;
  for (size_t i = 0; i < run.result.interior.faces.size(); ++i) {
    const int sourceFace = model.faces[i].sourceIndex + 1;
    const auto& curves = run.result.interior.faces[i].curves;
    for (size_t k = 0; k < curves.size(); ++k)
      g.items.push_back({"face " + std::to_string(sourceFace) + " silhouette " + std::to_string(k + 1), curves[k].xyz});
  }
  int k = 0;
  for (const Contour& c : run.result.contours)
    if (c.kind != ContourKind::Silhouette) g.items.push_back({edgeContourName(c, ++k), c.xyz});
  return g;
}

}  // namespace

std::string edgeContourName(const Contour& c, int k) {
  return "edge " + std::to_string(c.sourceEdge + 1) + " " + toString(c.kind) + " " + std::to_string(k);
}

int computeSilhouettes(const SilhouettesOptions& options, ContourJob& job) {
  return runContourJob(options, {options.output, options.report}, job);
}

std::vector<occ::CurveGroup> silhouetteCurveGroups(const ContourJob& job) {
  std::vector<occ::CurveGroup> groups;
  for (size_t li = 0; li < job.runs.size(); ++li) groups.push_back(curveGroup(job.runs[li], static_cast<int>(li), job.read.model));
  return groups;
}

CLI::App* addSilhouettesCommand(CLI::App& app, SilhouettesOptions& options) {
  CLI::App* cmd = app.add_subcommand("silhouettes", "Contour curves (silhouettes, shared-edge silhouettes, boundaries) for one or more lights");
  addContourOptions(*cmd, options, "Output STEP file: one curve group per light");
  return cmd;
}

void addContourOptions(CLI::App& cmd, SilhouettesOptions& options, const std::string& outputHelp) {
  cmd.add_option("model", options.model, "STEP file (AP203/AP214/AP242)")->required();
  cmd.add_option("--light", options.lights,
                 "Light: dir:X,Y,Z (direction the light travels) or point:X,Y,Z (position); repeatable; "
                 "overrides the scene's lights")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd.add_option("-o,--output", options.output, outputHelp)->required();
  cmd.add_option("--tol", options.tol,
                 "Distance tolerance relative to the model's bounding-box diagonal, in [1e-10, 1e-3] (default 1e-7)");
  cmd.add_option("--report", options.report, "Write a JSON report (curves or surfaces, face problems, stats and timing)");
  cmd.add_option("--threads", options.threads, "Worker threads (default: all hardware threads)");
  cmd.add_option("--cache", options.cache,
                 "Model cache directory: the converted model is kept there and reused while the file is unchanged "
                 "(default: $SHADOWVOL_CACHE, else none)");
  cmd.add_option("--face-timeout", options.faceTimeout,
                 "Seconds one face may take before it is reported as not finished (default 60; 0 = no limit)");
  cmd.add_option("--timeout", options.timeout,
                 "Seconds for the whole command: faces not finished by then are reported as not finished, the rest "
                 "completes, exit code 4 (default 0 = no limit)");
  cmd.add_option("--scene", options.scene, "Scene preset (*.scene) whose light lines are used when no --light is given");
  addLimitAndQuietOptions(cmd, options);
}

void addLimitAndQuietOptions(CLI::App& cmd, SilhouettesOptions& options) {
  cmd.add_option("--max-patches", options.maxPatches,
                 "Work bound of the silhouette solver: subdivided patches one face may take before it is reported as not "
                 "finished (default " + std::to_string(SilhouetteOptions{}.maxPatches) + ")");
  cmd.add_flag("-q,--quiet", options.quiet, "No summary lines on success (errors and warnings are still printed)");
}

int runSilhouettes(const SilhouettesOptions& options) {
  if (const int code = checkOutputFiles({{"-o", options.output, {OutputFormat::Step}}, {"--report", options.report, {}}},
                                        {options.model, options.scene});
      code != kExitOk)
    return code;
  ContourJob job;
  if (const int code = computeSilhouettes(options, job); code != kExitOk) return code;

  // Write the curves, then the report (each through a temporary file and a rename).
  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<occ::CurveGroup> groups = silhouetteCurveGroups(job);
  const occ::WriteResult written = occ::writeCurvesStep(options.output, groups);
  if (!written.ok()) {
    reportError(written.message);
    return kExitOutput;
  }
  const double writeMs = msSince(t0);
  const int code = partialCode(job);
  if (!options.report.empty()) {
    nlohmann::json report = silhouettesReport(job, options, writeMs);
    if (const int failed = writeReport(options, report, code); failed != kExitOk) return failed;
  }
  size_t curves = 0;
  for (const occ::CurveGroup& g : groups) curves += g.items.size();
  reportWritten(options, job, options.output,
                counted(curves, "contour curve") + " of " + counted(groups.size(), "light"));
  if (!options.report.empty()) reportWritten(options, job, options.report, std::string("report, status ") + statusOf(code));
  return reportPartial(job, options);
}

}  // namespace sv::cli
