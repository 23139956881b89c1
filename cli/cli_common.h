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
#include "shadowvol/cancel.h"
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

/// "1 light", "3 lights": a count with its noun (plural by an "s").
std::string counted(size_t n, const std::string& noun);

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
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();  ///< the command's start
};

/// Append a parsed --light to `lights`; when it did not parse, report "--light '<text>': <why>"
/// and return false.
bool acceptLight(const std::string& text, const LightSpecResult& light, std::vector<LightSpec>& lights);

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

/// The report's "status" for the exit code it comes with: "ok" 0, "partial" 4 (also when
/// --timeout ran out while solving: the outputs are written, "timeout_ran_out" is true),
/// "timed_out" 6 (--timeout ran out while reading: no output, only the report), "cancelled"
/// 130 (Ctrl-C: no output, only the report). No other exit code comes with a report.
const char* statusOf(int exitCode);

/// Write the report (atomically) with "status" and "exit_code" for `exitCode` (the code the
/// command then returns); on failure remove the already written output too (both outputs or
/// neither) and return kExitOutput after reporting; else kExitOk.
int writeReport(const SilhouettesOptions& options, nlohmann::json& report, int exitCode);

/// With --report: a report of a run stopped before any output (exit 6 or 130): version,
/// command line, model, status, exit code and the message. Nothing without --report.
void writeStopReport(const SilhouettesOptions& options, int exitCode, const std::string& message);

/// kExitPartial when the run is partial (faces not converted or not finished, contour
/// problems, --timeout ran out while solving), else kExitOk; prints nothing.
int partialCode(const ContourJob& job);

/// Report faces not converted and faces not finished (and a --timeout that ran out) on stderr;
/// partialCode(job).
int reportPartial(const ContourJob& job, const SilhouettesOptions& options);

/// The summary of one output written: "shadowvol: <path>: <what> (<seconds since the
/// command's start> s)" on stderr, unless -q.
/// The model cache's directory for a command: `option` (--cache DIR), else the environment's
/// SHADOWVOL_CACHE, else "" (no cache).
std::string cacheDirectory(const std::string& option);

/// What the model cache did for a read, as one line for stderr ("" when it was not used, hit,
/// or stored a new entry): an entry rebuilt (stale or corrupt) or not written, and why.
std::string cacheWarning(const std::string& model, const occ::ReadResult& r);

void reportWritten(const SilhouettesOptions& options, const ContourJob& job, const std::string& path, const std::string& what);

/// A short form of a light for progress lines and summaries: "dir:0.577,-0.577,0.577" (three
/// significant digits).
std::string shortSpec(const Light& light);

/// How a stoppable read ended.
enum class ReadEnd {
  Done,       ///< the model was read (ReadResult filled)
  Stopped     ///< the token stopped first: no result; the reading goes on, abandoned, on its own thread
};

/// occ::readModel on a thread of its own, the caller waiting until it is done or `token` stops
/// (polled every 20 ms); a token stopped before the call starts no reading (Stopped, nothing
/// abandoned). OpenCASCADE cannot be interrupted, so on a later stop the reading thread is
/// detached — it owns its inputs and its result, and ends when OpenCASCADE does — and
/// `context.readingAbandoned` is set: the process must not run static destructors while it
/// may still run (main ends with std::_Exit then).
ReadEnd readStoppable(const occ::ModelSource& source, const occ::ReadOptions& options, const CancelToken& token, RunContext* context,
                      occ::ReadResult& result);

/// After the caller's token stopped (Ctrl-C, a button, the caller's deadline):
/// "<model>: interrupted; no output written", the stop report, kExitInterrupted; else kExitOk.
int stopIfInterrupted(const SilhouettesOptions& options);

}  // namespace sv::cli
