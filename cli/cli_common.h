#pragma once
/// \file cli_common.h
/// What the contour commands (`silhouettes`, `volume`) share: output checks, atomic writes,
/// progress on a terminal, Ctrl-C, and the run of sv::modelContours over every light.
#include <atomic>
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "light_spec.h"
#include "occ_bridge/step_reader.h"
#include "shadowvol/contours.h"

namespace sv::cli {

/// Milliseconds since t0.
double msSince(std::chrono::steady_clock::time_point t0);

/// Empty when `path` can be written (its folder exists and it is not a folder), else the reason.
std::string outputProblem(const std::string& path);

/// Write text to a temporary file beside `path` and rename it onto `path`; on failure nothing
/// is left behind and the reason is returned.
std::string writeFileAtomically(const std::string& path, const std::string& text);

/// "%g" formatting for messages.
std::string formatNumber(double v);

/// One light's contours.
struct LightRun {
  LightSpec spec;
  LightContours result;
  double solveMs = 0;
};

/// A contour command's input, checked and read.
struct ContourJob {
  std::vector<LightSpec> lights;
  occ::ReadResult read;
  double readMs = 0;
  std::vector<LightRun> runs;
  double solveMs = 0;
  bool timedOut = false;  ///< --timeout ran out while solving (the faces it stopped say so)
};

/// Check the common arguments (tolerance, threads, timeout, lights or scene, output paths),
/// read the model and compute every light's contours. Returns kExitOk to go on, or the exit
/// code after having reported the error (nothing written).
/// `afterRead`, if given, checks what needs the model (e.g. a clip box) before any solving:
/// it reports and returns an exit code to stop, or kExitOk to go on.
/// With solve = false the model is read and nothing computed (job.runs stays empty).
int runContourJob(const SilhouettesOptions& options, const std::vector<std::string>& outputs, ContourJob& job,
                  const std::function<int(const Model&)>& afterRead = {}, bool solve = true);

/// The report's common part for one light: faces edge-on / unfinished, solver and edge stats.
nlohmann::json contourStatsJson(const LightRun& run, const Model& model);

/// The report's common head: model, read status, face counts, faces not converted (1-based),
/// tolerance, diagonal.
nlohmann::json reportHead(const ContourJob& job, const SilhouettesOptions& options);

/// Write the report (atomically); on failure remove the already written output too (both
/// outputs or neither) and return kExitOutput after reporting; else kExitOk.
int writeReport(const SilhouettesOptions& options, const nlohmann::json& report);

/// Report faces not converted and faces not finished (and a --timeout that ran out) on stderr;
/// kExitPartial if any, else kExitOk.
int reportPartial(const ContourJob& job, const SilhouettesOptions& options);

}  // namespace sv::cli
