#include "cli_common.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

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

/// Ctrl-C sets gInterrupted, --timeout running out sets gTimedOut; either sets gStop, the flag
/// the solver polls (faces stop at their next check, faces not started are skipped).
std::atomic<bool> gInterrupted{false}, gTimedOut{false}, gStop{false};
extern "C" void onSigint(int) {
  gInterrupted.store(true);
  gStop.store(true);
}

/// Sets gTimedOut and gStop once `seconds` have passed (from construction), unless destroyed
/// first; 0 = never. If the model is still being read then (OpenCASCADE cannot be
/// interrupted, and some of its algorithms take minutes on broken geometry), it ends the
/// process at once with kExitTimeout: nothing has been written yet.
class Watchdog {
 public:
  Watchdog(double seconds, const std::string& model) : seconds_(seconds), model_(model) {
    if (seconds <= 0) return;
    thread_ = std::thread([this] {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!wake_.wait_until(lock, deadline_, [this] { return disarmed_; })) {
        gTimedOut.store(true);
        gStop.store(true);
        int reading = kReading;
        if (phase_.compare_exchange_strong(reading, kExpired)) {
          reportError(readingMessage());
          std::_Exit(kExitTimeout);
        }
      }
    });
  }
  /// Run read() as the reading phase. False when the budget ran out during it (whether the
  /// watchdog saw it first, then it ends the process, or this thread after the read).
  template <class F>
  bool read(F&& read) {
    phase_.store(kReading);
    read();
    int reading = kReading;
    if (!phase_.compare_exchange_strong(reading, kAfter))
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // the watchdog is ending the process
    return !(seconds_ > 0 && std::chrono::steady_clock::now() >= deadline_);
  }
  std::string readingMessage() const {
    return model_ + ": --timeout " + formatNumber(seconds_) + " s ran out while reading the model; nothing written";
  }
  ~Watchdog() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      disarmed_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  static constexpr int kBefore = 0, kReading = 1, kAfter = 2, kExpired = 3;
  const double seconds_;
  const std::string model_;
  const std::chrono::steady_clock::time_point deadline_ =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds_));
  std::atomic<int> phase_{kBefore};
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool disarmed_ = false;
};

/// The folder a file would be written to ("." for a bare name).
fs::path folderOf(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? fs::path(".") : p;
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

int runContourJob(const SilhouettesOptions& options, const std::vector<std::string>& outputs, ContourJob& job,
                  const std::function<int(const Model&)>& afterRead, bool solve) {
  // Check the arguments before reading anything.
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
  if (!(options.timeout >= 0 && options.timeout <= kMaxTimeout)) {
    reportError("--timeout " + formatNumber(options.timeout) + ": must be a number of seconds in [0, 1e9] (0 = no limit)");
    return kExitUsage;
  }
  for (const std::string& text : options.lights) {
    const LightSpecResult l = parseLightSpec(text);
    if (!l.ok) {
      reportError("--light '" + text + "': " + l.error);
      return kExitUsage;
    }
    job.lights.push_back(l.spec);
  }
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

  // --timeout counts from here (reading included; OpenCASCADE's reading itself cannot be
  // stopped, the solving after it starts stopped then).
  gTimedOut.store(false);
  gStop.store(false);
  Watchdog watchdog(options.timeout, options.model);

  // Read the model; a partial model is still processed.
  // Point lights are placed against the model while it is read: one inside a solid or on the
  // faces has no meaningful shadow volume (usage error).
  auto t0 = std::chrono::steady_clock::now();
  occ::ReadOptions readOptions;
  readOptions.threads = options.threads;
  for (const LightSpec& l : job.lights)
    if (l.light.kind == Light::Kind::Point) readOptions.probes.push_back(l.light.v);
  if (!watchdog.read([&] { job.read = occ::readStep(options.model, readOptions); })) {
    reportError(watchdog.readingMessage());
    return kExitTimeout;
  }
  job.readMs = msSince(t0);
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
  const Model& model = job.read.model;
  if (afterRead)
    if (const int code = afterRead(model); code != kExitOk) return code;
  if (!solve) return kExitOk;

  // Every light; Ctrl-C stops at the next face and writes nothing; --timeout stops the faces
  // not finished, the edge contours of every light still complete.
  gInterrupted.store(false);
  auto previous = std::signal(SIGINT, onSigint);
  const Progress progress;
  t0 = std::chrono::steady_clock::now();
  for (size_t li = 0; li < job.lights.size() && !gInterrupted.load(); ++li) {
    ContourOptions opt;
    opt.interior.face.tol = options.tol;
    opt.interior.face.diagonal = model.box.diagonal();
    opt.interior.face.timeBudgetMs = options.faceTimeout * 1000;
    opt.interior.threads = options.threads;
    opt.interior.cancel = &gStop;
    const int lightNo = static_cast<int>(li) + 1, lightCount = static_cast<int>(job.lights.size());
    const std::string& spec = job.lights[li].text;
    if (progress.enabled)
      opt.interior.progress = [&progress, lightNo, lightCount, &spec](int done, int total) {
        progress.show(lightNo, lightCount, spec, done, total);
      };
    const auto tl = std::chrono::steady_clock::now();
    LightRun run{job.lights[li], modelContours(model, job.lights[li].light, opt), 0};
    run.solveMs = msSince(tl);
    job.runs.push_back(std::move(run));
  }
  job.solveMs = msSince(t0);
  progress.clear();
  std::signal(SIGINT, previous);
  if (gInterrupted.load()) {
    reportError(options.model + ": interrupted; nothing written");
    return kExitInterrupted;
  }
  // Faces the timeout stopped say so (the solver only knows it was cancelled).
  if (gTimedOut.load())
    for (LightRun& run : job.runs)
      for (FaceSilhouettes& f : run.result.interior.faces)
        if (!f.finished && f.message.find("cancel") != std::string::npos) {
          f.message = "--timeout " + formatNumber(options.timeout) + " s ran out (" + f.message + ")";
          job.timedOut = true;
        }
  return kExitOk;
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
  return {{"model", options.model},
          {"status", occ::toString(job.read.status)},
          {"faces", model.faces.size() + model.problems.size()},
          {"faces_not_converted", notConverted},
          {"tolerance", options.tol},
          {"diagonal", model.box.diagonal()}};
}

int writeReport(const SilhouettesOptions& options, const nlohmann::json& report) {
  const std::string problem = writeFileAtomically(options.report, report.dump(2) + "\n");
  if (problem.empty()) return kExitOk;
  std::remove(options.output.c_str());  // both outputs or neither
  reportError(options.report + ": " + problem);
  return kExitOutput;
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
  for (size_t li = 0; li < job.runs.size(); ++li) {
    const auto& problems = job.runs[li].result.problems;
    if (!problems.empty()) {
      reportError(options.model + ": light " + std::to_string(li + 1) + " " + job.runs[li].spec.text + ": " +
                  std::to_string(problems.size()) + " contour problem(s), first: " + problems.front() +
                  (options.report.empty() ? "" : " (listed in the report)"));
      code = kExitPartial;
    }
    const int n = job.runs[li].result.interior.unfinishedFaces;
    if (n == 0) continue;
    int first = -1;
    for (size_t i = 0; i < job.runs[li].result.interior.faces.size() && first < 0; ++i)
      if (!job.runs[li].result.interior.faces[i].finished) first = model.faces[i].sourceIndex + 1;
    reportError(options.model + ": light " + std::to_string(li + 1) + " " + job.runs[li].spec.text + ": " +
                std::to_string(n) + " face(s) not finished, first face " + std::to_string(first) +
                (options.report.empty() ? "" : " (listed in the report)"));
    code = kExitPartial;
  }
  return code;
}

}  // namespace sv::cli
