#include "cli_common.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <condition_variable>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "report_json.h"
#include "scene_file.h"

namespace sv::cli {

namespace {

namespace fs = std::filesystem;

/// Range of --tol accepted by the contour commands (relative to the bounding-box diagonal).
/// Narrower than the solver's [tol::kMinModelTol, tol::kMaxModelTol]: below 1e-10 the fitted
/// curves approach the rounding of the surface evaluation on real parts, above 1e-3 they are
/// too coarse to cast shadow surfaces from.
constexpr double kMinCliTol = 1e-10;
constexpr double kMaxCliTol = 1e-3;
/// Largest --timeout accepted (seconds; about 30 years).
constexpr double kMaxTimeout = 1e9;
/// The unit of every model coordinate: the bridge reads through STEPControl with OpenCASCADE's
/// default "xstep.cascade.unit" (millimetre), which converts the file's own length unit.
constexpr const char* kLengthUnit = "mm";

/// How often a caller waiting for a stoppable read looks at its token.
constexpr std::chrono::milliseconds kReadPoll{20};

/// What a reading thread and the caller waiting for it share; the thread holds it to the end,
/// so the caller may stop waiting and return (see readStoppable).
struct ReadState {
  std::mutex mutex;
  std::condition_variable done;
  bool finished = false;
  occ::ReadResult result;
};

/// The folder a file would be written to ("." for a bare name).
fs::path folderOf(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? fs::path(".") : p;
}

/// Progress on stderr, only for a terminal: one line rewritten in place.
/// Also handed to the run's progress callback (RunContext::progress), when it has one.
struct Progress {
  bool terminal = ::isatty(STDERR_FILENO) == 1;
  const ProgressFn* callback = nullptr;
  bool enabled = terminal || callback != nullptr;
  explicit Progress(const RunContext* context)
      : callback(context != nullptr && context->progress ? &context->progress : nullptr), enabled(terminal || callback != nullptr) {}
  void show(const std::string& noun, int light, int lights, const std::string& spec, int done, int total) const {
    if (callback != nullptr) (*callback)(noun + " " + std::to_string(light) + "/" + std::to_string(lights) + " " + spec, done, total);
    if (!terminal) return;
    std::fprintf(stderr, "\r\033[Kshadowvol: %s %d/%d %s: face %d/%d", noun.c_str(), light, lights, spec.c_str(), done, total);
    std::fflush(stderr);
  }
  void clear() const {
    if (!terminal) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
};

/// The reasons of the faces not finished, for the user: the faces the timeout stopped say so
/// (the solver only knows it was cancelled), and every limit a reason names gets the option
/// that sets it (told by the face's own statistics).
void explainUnfinished(ContourJob& job, const SilhouettesOptions& options, bool timedOut) {
  for (LightRun& run : job.runs)
    for (FaceSilhouettes& f : run.result.interior.faces) {
      if (f.finished) continue;
      if (timedOut && f.cancelled) {
        f.message = "--timeout " + formatNumber(options.timeout) + " s ran out (" + f.message + ")";
        job.timedOut = true;
      } else if (f.stats.patchesVisited > options.maxPatches) {
        f.message += "; --max-patches raises the bound";
      } else if (options.faceTimeout > 0 && f.stats.millis >= options.faceTimeout * 1000) {
        f.message += "; --face-timeout " + formatNumber(options.faceTimeout) + " s ran out (raise it, 0 = no limit)";
      }
    }
}

}  // namespace

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string outputProblem(const std::string& path) {
  std::error_code ec;
  const fs::path folder = folderOf(path);
  if (!fs::is_directory(folder, ec)) return "folder '" + folder.string() + "' does not exist";
  if (fs::is_directory(path, ec)) return "is a folder";
  return {};
}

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

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string counted(size_t n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

std::string cacheDirectory(const std::string& option) {
  if (!option.empty()) return option;
  const char* env = std::getenv("SHADOWVOL_CACHE");
  return env != nullptr ? std::string(env) : std::string();
}

std::string cacheWarning(const std::string& model, const occ::ReadResult& r) {
  if (r.cache == occ::CacheUse::Rebuilt) return model + ": model cache entry rebuilt: " + r.cacheNote;
  if (r.cache == occ::CacheUse::Failed) return model + ": model cache entry not written: " + r.cacheNote;
  return {};
}

namespace {

/// The arguments runContourJob checks before reading anything; fills job.lights. kExitOk to go
/// on, else the exit code after reporting.
int checkContourArguments(const SilhouettesOptions& options, const std::vector<std::string>& outputs, ContourJob& job) {
  if (!(options.tol >= kMinCliTol && options.tol <= kMaxCliTol)) {
    reportError("--tol " + formatNumber(options.tol) + ": out of range [1e-10, 1e-3] (relative to the bounding-box diagonal)");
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
  if (options.maxPatches < 1) {
    reportError("--max-patches " + std::to_string(options.maxPatches) + ": must be 1 or more (the subdivided patches one face may take)");
    return kExitUsage;
  }
  if (!(options.timeout >= 0 && options.timeout <= kMaxTimeout)) {
    reportError("--timeout " + formatNumber(options.timeout) + ": must be a number of seconds in [0, 1e9] (0 = no limit)");
    return kExitUsage;
  }
  for (const LightSpecResult& l : options.lightValues)
    if (!acceptLight(l.spec.text, l, job.lights)) return kExitUsage;
  for (const std::string& text : options.lightValues.empty() ? options.lights : std::vector<std::string>{})
    if (!acceptLight(text, parseLightSpec(text), job.lights)) return kExitUsage;
  if (!options.scene.empty()) {
    const SceneResult s = readSceneFile(options.scene);
    if (!s.ok) {
      reportError("--scene " + s.error);
      return kExitUsage;
    }
    if (job.lights.empty()) job.lights = s.scene.lights;  // command-line lights override the scene's
  }
  if (job.lights.empty()) {
    reportError(options.scene.empty() ? "no light: give --light SPEC or --scene FILE"
                                      : "no light: " + options.scene + " has no light line and no --light was given");
    return kExitUsage;
  }
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t j = i + 1; j < outputs.size(); ++j)
      if (!outputs[i].empty() && !outputs[j].empty() && fs::absolute(outputs[i]) == fs::absolute(outputs[j])) {
        reportError(outputs[j] + ": two outputs name the same file");
        return kExitUsage;
      }
  for (const std::string& out : outputs) {
    if (out.empty()) continue;
    const std::string problem = outputProblem(out);
    if (!problem.empty()) {
      reportError(out + ": " + problem);
      return kExitOutput;
    }
  }
  return kExitOk;
}

/// Read the model for runContourJob (stoppable: `timed` carries --timeout under the caller's
/// token) and place the point lights against it. kExitOk to go on, else the exit code after
/// reporting (6: --timeout ran out while reading, 130: the caller's token stopped).
int readContourModel(const SilhouettesOptions& options, const CancelToken& timed, ContourJob& job) {
  // Point lights are placed against the model while it is read: one inside a solid or on the
  // faces has no meaningful shadow volume (usage error).
  const auto t0 = std::chrono::steady_clock::now();
  occ::ReadOptions readOptions;
  readOptions.threads = options.threads;
  readOptions.cacheDir = cacheDirectory(options.cache);
  for (const LightSpec& l : job.lights)
    if (l.light.kind == Light::Kind::Point) readOptions.probes.push_back(l.light.v);
  const occ::ModelSource file{occ::ModelSource::Kind::StepFile, options.model, {}};
  if (readStoppable(options.source != nullptr ? *options.source : file, readOptions, timed, options.context, job.read) ==
      ReadEnd::Stopped) {
    const bool interrupted = stopRequested(options.cancel);
    const std::string message =
        options.model + (interrupted ? ": interrupted while reading the model; no output written"
                                     : ": --timeout " + formatNumber(options.timeout) + " s ran out while reading the model; no output written");
    reportError(message);
    writeStopReport(options, interrupted ? kExitInterrupted : kExitTimeout, message);
    return interrupted ? kExitInterrupted : kExitTimeout;
  }
  if (timed.deadlinePassed() && !stopRequested(options.cancel)) {  // the read ended after the budget
    const std::string message = options.model + ": --timeout " + formatNumber(options.timeout) + " s ran out while reading the model; no output written";
    reportError(message);
    writeStopReport(options, kExitTimeout, message);
    return kExitTimeout;
  }
  job.readMs = msSince(t0);
  if (const std::string note = cacheWarning(options.model, job.read); !note.empty()) reportInfo(note);
  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  if (!occ::hasModel(job.read.status)) {
    reportError(job.read.message);
    return kExitInput;
  }
  for (size_t li = 0, k = 0; li < job.lights.size(); ++li) {
    if (job.lights[li].light.kind != Light::Kind::Point || k >= job.read.probes.size()) continue;
    const occ::Placement where = job.read.probes[k++];
    if (where == occ::Placement::Outside) continue;
    reportError("--light '" + job.lights[li].text + "': " +
                (where == occ::Placement::InsideSolid ? "inside a solid of " : "on the faces of ") + options.model);
    return kExitUsage;
  }
  return kExitOk;
}

/// Every light's contours: the caller's token stops at the next face and nothing is written;
/// --timeout (`timed`) stops the faces not finished, the edge contours of every light still
/// complete.
int solveContours(const SilhouettesOptions& options, const CancelToken& timed, ContourJob& job) {
  const Model& model = job.read.model;
  const Progress progress(options.context);
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t li = 0; li < job.lights.size() && !stopRequested(options.cancel); ++li) {
    ContourOptions opt;
    opt.interior.face.tol = options.tol;
    opt.interior.face.diagonal = model.box.diagonal();
    opt.interior.face.timeBudgetMs = options.faceTimeout * 1000;
    opt.interior.threads = options.threads;
    opt.interior.cancel = &timed;
    const int lightNo = static_cast<int>(li) + 1, lightCount = static_cast<int>(job.lights.size());
    opt.interior.face.maxPatches = options.maxPatches;
    const std::string spec = shortSpec(job.lights[li].light);
    if (progress.enabled)
      opt.interior.progress = [&progress, &options, lightNo, lightCount, &spec](int done, int total) {
        progress.show(options.progressNoun, lightNo, lightCount, spec, done, total);
      };
    const auto tl = std::chrono::steady_clock::now();
    LightRun run{job.lights[li], modelContours(model, job.lights[li].light, opt), 0};
    run.solveMs = msSince(tl);
    job.runs.push_back(std::move(run));
  }
  job.solveMs = msSince(t0);
  progress.clear();
  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  explainUnfinished(job, options, timed.deadlinePassed());
  return kExitOk;
}

}  // namespace

ReadEnd readStoppable(const occ::ModelSource& source, const occ::ReadOptions& options, const CancelToken& token, RunContext* context,
                      occ::ReadResult& result) {
  // A token stopped before the read starts no reading thread (nothing left running).
  if (token.stopped()) return ReadEnd::Stopped;
  auto state = std::make_shared<ReadState>();
  std::thread([state, source, options] {
    occ::ReadResult r = occ::readModel(source, options);
    const std::lock_guard<std::mutex> lock(state->mutex);
    state->result = std::move(r);
    state->finished = true;
    state->done.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(state->mutex);
  while (!state->done.wait_for(lock, kReadPoll, [&] { return state->finished; }))
    if (token.stopped()) {
      if (context != nullptr) context->readingAbandoned = true;
      return ReadEnd::Stopped;
    }
  result = std::move(state->result);
  return ReadEnd::Done;
}

bool acceptLight(const std::string& text, const LightSpecResult& light, std::vector<LightSpec>& lights) {
  if (!light.ok) {
    reportError("--light '" + text + "': " + light.error);
    return false;
  }
  lights.push_back(light.spec);
  return true;
}

int runContourJob(const SilhouettesOptions& options, const std::vector<std::string>& outputs, ContourJob& job,
                  const std::function<int(const Model&)>& afterRead, bool solve) {
  if (const int code = checkContourArguments(options, outputs, job); code != kExitOk) return code;
  // --timeout counts from here (reading included): a token of its own under the caller's.
  CancelToken timed(options.cancel);
  timed.setTimeout(options.timeout);
  if (const int code = readContourModel(options, timed, job); code != kExitOk) return code;
  if (afterRead)
    if (const int code = afterRead(job.read.model); code != kExitOk) return code;
  if (!solve) return kExitOk;
  return solveContours(options, timed, job);
}

nlohmann::json contourStatsJson(const LightRun& run, const Model& model) {
  nlohmann::json edgeOn = nlohmann::json::array(), unfinished = nlohmann::json::array(), points = nlohmann::json::array();
  long singular = 0;
  double facesMs = 0;
  for (size_t i = 0; i < run.result.interior.faces.size(); ++i) {
    const FaceSilhouettes& f = run.result.interior.faces[i];
    const int sourceFace = model.faces[i].sourceIndex + 1;  // 1-based, as in the file
    if (f.edgeOn) edgeOn.push_back(sourceFace);
    if (!f.finished) unfinished.push_back({{"face", sourceFace}, {"reason", f.message}});
    singular += static_cast<long>(f.singularPoints.size());
    // Zero-set components within the tolerance of a point: no curve, listed here.
    for (const SilhouettePoint& p : f.points)
      points.push_back({{"face", sourceFace}, {"uv", {p.uv.x, p.uv.y}}, {"xyz", {p.xyz.x, p.xyz.y, p.xyz.z}}});
    facesMs += f.stats.millis;
  }
  const SilhouetteStats& t = run.result.interior.total;
  const EdgeContourStats& e = run.result.edges;
  return {{"faces_edge_on", edgeOn},
          {"faces_unfinished", unfinished},
          {"singular_points", singular},
          {"point_components", points},
          {"contour_problems", run.result.problems},
          {"stats",
           {{"patches_visited", t.patchesVisited},
            {"patches_pruned", t.patchesPruned},
            {"leaves", t.leaves},
            {"singular_boxes", t.singularBoxes},
            {"patches_outside_trim", t.patchesOutsideTrim},
            {"newton_steps", t.newtonSteps},
            {"shared_edges", e.edgesShared},
            {"shared_edges_skipped", e.edgesSkipped},
            {"free_edges", e.edgesFree},
            {"coedges_composed", e.coedgesComposed},
            {"coedges_certain", e.coedgesCertain},
            {"cusp_splits", run.result.cuspSplits}}},
          {"timing_ms", {{"solve", run.solveMs}, {"faces_sum", facesMs}, {"edges", e.millis}}}};
}

nlohmann::json reportHead(const ContourJob& job, const SilhouettesOptions& options) {
  const Model& model = job.read.model;
  nlohmann::json notConverted = nlohmann::json::array();
  for (const FaceProblem& p : model.problems) notConverted.push_back({{"face", p.face + 1}, {"reason", p.reason}});
  return {{"version", versionText()},
          {"command_line", options.commandLine},
          {"model", options.model},
          {"length_unit", kLengthUnit},
          {"read_status", occ::toString(job.read.status)},
          {"timeout_ran_out", job.timedOut},
          {"faces", model.faces.size() + model.problems.size()},
          {"faces_not_converted", notConverted},
          {"tolerance", options.tol},
          {"diagonal", model.box.diagonal()}};
}

const char* statusOf(int exitCode) {
  switch (exitCode) {
    case kExitOk: return "ok";
    case kExitPartial: return "partial";
    case kExitTimeout: return "timed_out";
    case kExitInterrupted: return "cancelled";
    default: return "failed";  // no report is written with any other code
  }
}

int writeReport(const SilhouettesOptions& options, nlohmann::json& report, int exitCode) {
  stampReport(report, exitCode);
  const std::string problem = writeFileAtomically(options.report, report.dump(2) + "\n");
  if (problem.empty()) return kExitOk;
  std::remove(options.output.c_str());  // both outputs or neither
  reportError(options.report + ": " + problem);
  return kExitOutput;
}

void writeStopReport(const SilhouettesOptions& options, int exitCode, const std::string& message) {
  if (options.report.empty()) return;
  const nlohmann::json report = {{"version", versionText()},       {"command_line", options.commandLine},
                                 {"model", options.model},         {"status", statusOf(exitCode)},
                                 {"exit_code", exitCode},          {"message", message},
                                 {"outputs_written", false}};
  // Best effort: a report that cannot be written is no reason for another exit code.
  (void)writeFileAtomically(options.report, report.dump(2) + "\n");
}

int partialCode(const ContourJob& job) {
  bool partial = job.timedOut || job.read.status == occ::ReadStatus::Partial;
  for (const LightRun& run : job.runs) partial = partial || !run.result.problems.empty() || run.result.interior.unfinishedFaces > 0;
  return partial ? kExitPartial : kExitOk;
}

void reportWritten(const SilhouettesOptions& options, const ContourJob& job, const std::string& path, const std::string& what) {
  if (options.quiet) return;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f", msSince(job.start) / 1000);
  reportInfo(path + ": " + what + " (" + seconds + " s)");
}

std::string shortSpec(const Light& light) {
  char b[96];
  std::snprintf(b, sizeof b, "%s:%.3g,%.3g,%.3g", light.kind == Light::Kind::Point ? "point" : "dir", light.v.x, light.v.y, light.v.z);
  return b;
}

int stopIfInterrupted(const SilhouettesOptions& options) {
  if (!stopRequested(options.cancel)) return kExitOk;
  reportError(options.model + ": interrupted; no output written");
  writeStopReport(options, kExitInterrupted, options.model + ": interrupted");
  return kExitInterrupted;
}

int reportPartial(const ContourJob& job, const SilhouettesOptions& options) {
  const Model& model = job.read.model;
  int code = kExitOk;
  if (job.timedOut) {
    reportError(options.model + ": --timeout " + formatNumber(options.timeout) +
                " s ran out; the faces not finished by then are reported, everything else is complete");
    code = kExitPartial;
  }
  if (job.read.status == occ::ReadStatus::Partial) {
    reportError(job.read.message);
    code = kExitPartial;
  }
  // "light 2 dir:-0.3,-0.5,-0.8" as given; a direction of access (computed) with few digits.
  auto label = [&](size_t li) {
    const LightRun& run = job.runs[li];
    return options.progressNoun + " " + std::to_string(li + 1) + " " +
           (options.progressNoun == "light" ? run.spec.text : shortSpec(run.spec.light));
  };
  for (size_t li = 0; li < job.runs.size(); ++li) {
    const auto& problems = job.runs[li].result.problems;
    if (!problems.empty()) {
      reportError(options.model + ": " + label(li) + ": " + std::to_string(problems.size()) + " contour problem(s), first: " + problems.front() +
                  (options.report.empty() && !options.reportReturned ? "" : " (listed in the report)"));
      code = kExitPartial;
    }
    const int n = job.runs[li].result.interior.unfinishedFaces;
    if (n == 0) continue;
    int first = -1;
    std::string why;
    for (size_t i = 0; i < job.runs[li].result.interior.faces.size() && first < 0; ++i)
      if (!job.runs[li].result.interior.faces[i].finished) {
        first = model.faces[i].sourceIndex + 1;
        why = job.runs[li].result.interior.faces[i].message;
      }
    reportError(options.model + ": " + label(li) + ": " + std::to_string(n) + " face(s) not finished, first face " + std::to_string(first) + ": " + why +
                (options.report.empty() && !options.reportReturned ? "" : " (listed in the report)"));
    code = kExitPartial;
  }
  if (code != partialCode(job)) reportError("internal error: the exit code and the report's status disagree");
  return code;
}

}  // namespace sv::cli
