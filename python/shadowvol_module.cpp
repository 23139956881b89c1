/// \file shadowvol_module.cpp
/// The Python module `shadowvol` (pybind11): the `shadowvol` commands `silhouettes`, `volume`,
/// `render` and `access` as functions. Each call fills the command's typed options and runs
/// its typed run (cli/command_runs.h: computeSilhouettes, computeVolume, computeRender,
/// computeAccess — the same checks, algorithms and messages as the command), then takes the
/// results as values: the report from the command's own builder (cli/report_json.h) as a dict,
/// shapes as OpenCASCADE BREP text built by the bridge in memory (FreeCAD:
/// `Part.Shape().importBrepFromString(text)`) with the names (and, for `access`, the pieces'
/// classes as fields and colours) of their faces in `Shape.Faces` order, images as PNG bytes.
/// No command line, no temporary file, no name parsed. A failure raises `shadowvol.Error` whose
/// text is the command's own error lines ("shadowvol: <input>: <what is wrong>") and whose
/// `exit_code` is the command's exit code; exit 4 (partial) returns with `partial` True and the
/// lines in `warnings`. The report's command_line is ["python", "shadowvol.<function>", model]
/// and access's parting_lines_file is "" (no file).
///
/// Models are given as a path (STEP, or BREP with a .brep/.brp name), as STEP or BREP text, or
/// as any object with `exportBrepToString()` (a FreeCAD `Part.Shape`): text is read by the
/// bridge from memory (occ::readModel). The binding itself has no OpenCASCADE type.
///
/// Every function takes `timeout=` (seconds for the whole call, reading included: it raises
/// shadowvol.TimeoutError, nothing returned) and `progress=` (a callable(stage, done, total),
/// called on the caller's thread in order), and Ctrl-C (KeyboardInterrupt) stops it within
/// tens of milliseconds — the interpreter goes on (the command runs on a thread of its own
/// under a cancellation token; see CommandCall::run). Calls on several Python threads run at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <thread>
#include <tuple>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command_runs.h"
#include "commands.h"
#include "report_json.h"
#include "light_spec.h"
#include "occ_bridge/brep_exchange.h"
#include "occ_bridge/step_reader.h"
#include "render/renderer.h"
#include "shadowvol/accessibility.h"
#include "shadowvol/cancel.h"
#include "shadowvol/shadow_volumes.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

/// Exit codes the functions return from instead of raising (sv::cli::ExitCode).
bool returns(int code) { return code == sv::cli::kExitOk || code == sv::cli::kExitPartial; }

/// shadowvol.Error (a RuntimeError) and shadowvol.TimeoutError (an Error and a TimeoutError),
/// created at import (the module's types, not mutable state).
PyObject* gErrorType = nullptr;
PyObject* gTimeoutType = nullptr;

/// How often a call waiting for its command looks at Python's signals and at the progress.
constexpr std::chrono::milliseconds kPoll{20};

/// "%.17g" (exact round trip) for numbers put on the command line and in messages.
std::string number(double v);

/// Raise shadowvol.TimeoutError(text) (exit_code 130: stopped, nothing written).
[[noreturn]] void raiseTimeout(const std::string& text, const std::vector<std::string>& lines) {
  py::object error = py::reinterpret_borrow<py::object>(gTimeoutType)(text);
  error.attr("exit_code") = static_cast<int>(sv::cli::kExitInterrupted);
  error.attr("messages") = py::cast(lines);
  PyErr_SetObject(gTimeoutType, error.ptr());
  throw py::error_already_set();
}

/// Raise shadowvol.Error(text) with exit_code and messages (the command's lines).
[[noreturn]] void raiseError(int code, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += (text.empty() ? "" : "\n") + l;
  if (text.empty()) text = "shadowvol: the command failed (exit code " + std::to_string(code) + ")";
  if (code == sv::cli::kExitInterrupted) {
    PyErr_SetString(PyExc_KeyboardInterrupt, text.c_str());
    throw py::error_already_set();
  }
  py::object error = py::reinterpret_borrow<py::object>(gErrorType)(text);
  error.attr("exit_code") = code;
  error.attr("messages") = py::cast(lines);
  PyErr_SetObject(gErrorType, error.ptr());
  throw py::error_already_set();
}

std::string readFile(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  return ok ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}

bool endsWithNoCase(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b)); });
}

/// True when the text starts (after blanks and a UTF-8 BOM) with the STEP header.
bool looksLikeStep(const std::string& text) {
  size_t p = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
  return text.compare(p, 12, "ISO-10303-21") == 0;
}

/// What a worker thread and the Python thread waiting for it share (held by both, so the
/// waiting thread may stop waiting first).
struct Channel {
  std::mutex mutex;
  std::condition_variable changed;
  bool finished = false;
  std::vector<std::tuple<std::string, int, int>> progress;

  /// A progress callback for the worker: queues (stage, done, total) for the waiting thread.
  static sv::ProgressFn progressInto(const std::shared_ptr<Channel>& ch) {
    return [ch](const std::string& stage, int done, int total) {
      const std::lock_guard<std::mutex> lock(ch->mutex);
      ch->progress.emplace_back(stage, done, total);
      ch->changed.notify_all();
    };
  }
  void finish() {
    const std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    changed.notify_all();
  }
};

/// How a wait ended besides the work finishing.
struct WaitEnd {
  bool interrupted = false;         ///< KeyboardInterrupt (or a signal handler's exception) is pending
  bool timedOut = false;            ///< timeout= ran out (then the token was cancelled)
  std::exception_ptr callbackError;  ///< the progress callback raised this
};

/// Wait, without the GIL, for the worker sharing `ch` to finish; every kPoll take the GIL to
/// hand on the progress that arrived (in order) and to run Python's signal handlers
/// (PyErr_CheckSignals). KeyboardInterrupt or a raising callback cancel `token`, and the wait
/// goes on until the worker, stopping at its next check, finishes — or, with `abandonOnStop`
/// (OpenCASCADE reading, which no token stops), ends at once, the worker left to finish alone.
WaitEnd waitFor(Channel& ch, sv::CancelToken& token, const py::object& progress, bool abandonOnStop) {
  WaitEnd end;
  for (bool finished = false; !finished;) {
    std::vector<std::tuple<std::string, int, int>> arrived;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(ch.mutex);
      ch.changed.wait_for(lock, kPoll, [&] { return ch.finished || !ch.progress.empty(); });
      arrived.swap(ch.progress);
      finished = ch.finished;
    }
    if (!end.interrupted && PyErr_CheckSignals() != 0) {
      end.interrupted = true;
      token.cancel();
    }
    // timeout= ran out: an explicit cancel too, which also stops what a deadline leaves whole
    // for the command's --timeout (the edge contours).
    if (!finished && !end.timedOut && token.deadlinePassed()) {
      end.timedOut = true;
      token.cancel();
    }
    if (!end.interrupted && !end.callbackError && !progress.is_none())
      for (const auto& [stage, done, total] : arrived) try {
          progress(stage, done, total);
        } catch (...) {  // the callback raised: stop the work, raise it afterwards
          end.callbackError = std::current_exception();
          token.cancel();
          break;
        }
    if ((end.interrupted || end.callbackError || token.stopped()) && abandonOnStop) break;
  }
  // The work may have seen the deadline and finished before this loop did: still a timeout
  // (the call took longer than timeout=).
  if (!end.interrupted && !end.callbackError && token.deadlinePassed()) end.timedOut = true;
  return end;
}

/// After a wait: the pending KeyboardInterrupt, the callback's exception, or
/// shadowvol.TimeoutError when the token's deadline stopped the work; else nothing.
void raiseIfStopped(const WaitEnd& end, std::optional<double> timeout,
                    const std::vector<std::string>& lines) {
  if (end.interrupted) throw py::error_already_set();
  if (end.callbackError) std::rethrow_exception(end.callbackError);
  if (end.timedOut)
    raiseTimeout("shadowvol: timeout=" + number(*timeout) + " s ran out; no output written", lines);
}

/// The token of one call, with `timeout=` as its deadline.
void startTimeout(sv::CancelToken& token, std::optional<double> timeout) {
  if (!timeout) return;
  if (!(*timeout > 0)) throw py::value_error("timeout: must be a number of seconds > 0");
  token.setTimeout(*timeout);
}

/// "%.17g" (exact round trip) for numbers put on the command line.
std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// "X,Y,Z" from a string (as it is) or a sequence of three numbers.
std::string vectorText(const py::handle& v, const char* what) {
  if (py::isinstance<py::str>(v)) return py::cast<std::string>(v);
  const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
  if (!py::isinstance<py::sequence>(v) || py::len(s) != 3)
    throw py::type_error(std::string(what) + ": expected 'X,Y,Z' or a sequence of three numbers");
  return number(py::cast<double>(s[0])) + "," + number(py::cast<double>(s[1])) + "," + number(py::cast<double>(s[2]));
}

bool isNumber(const py::handle& h) { return py::isinstance<py::float_>(h) || py::isinstance<py::int_>(h); }

/// "X,Y,Z" of a vector ("%.17g": exact round trip), as the command's spec of a direction.
std::string vectorText(const glm::dvec3& v) { return number(v.x) + "," + number(v.y) + "," + number(v.z); }

/// A lights or dirs argument: a string (a light spec, or "X,Y,Z"), three numbers, or a list of
/// them; `what` names the argument in type errors.
std::vector<sv::cli::VectorArgument> vectorArguments(const py::handle& arg, const std::string& what) {
  std::vector<sv::cli::VectorArgument> out;
  if (arg.is_none()) return out;
  auto one = [&what](const py::handle& l) {
    if (py::isinstance<py::str>(l)) return sv::cli::VectorArgument{py::cast<std::string>(l), std::nullopt};
    const py::sequence v = py::reinterpret_borrow<py::sequence>(l);
    if (!py::isinstance<py::sequence>(l) || py::len(v) != 3)
      throw py::type_error(what + ": expected a string or a sequence of three numbers");
    const glm::dvec3 value(py::cast<double>(v[0]), py::cast<double>(v[1]), py::cast<double>(v[2]));
    return sv::cli::VectorArgument{vectorText(value), value};  // the text names it in messages
  };
  if (py::isinstance<py::str>(arg)) return {one(arg)};
  if (!py::isinstance<py::sequence>(arg)) throw py::type_error(what + ": expected a string, a direction or a list of them");
  const py::sequence s = py::reinterpret_borrow<py::sequence>(arg);
  if (py::len(s) == 3 && isNumber(s[0])) return {one(arg)};
  for (const py::handle l : s) out.push_back(one(l));
  return out;
}

/// A report (nlohmann::json) as Python values: objects as dicts, arrays as lists, numbers as
/// int or float as json.loads would give them (a non-finite number as None, as it is written).
py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& v : j) l.append(toPython(v));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = toPython(it.value());
      return std::move(d);
    }
    default: return py::none();
  }
}

/// One call of a command function on the commands' typed runs (command_runs.h): the model's
/// source, the token, the progress callback and the lines the command reported.
struct CommandCall {
  sv::occ::ModelSource source;
  std::vector<std::string> lines;  ///< the command's error and warning lines
  sv::CancelToken token;           ///< stops the run: KeyboardInterrupt, timeout= (a deadline)
  py::object progress = py::none();  ///< progress=: called on the calling thread, in order

  /// The model argument (see the file comment): a STEP path as it is (the file's checks and
  /// messages), STEP text named "<name>.step", BREP text or a BREP file or a shape named `name`.
  void setModel(const py::handle& input, const std::string& name) {
    using Kind = sv::occ::ModelSource::Kind;
    if (py::hasattr(input, "exportBrepToString")) {
      source = {Kind::BrepText, py::cast<std::string>(input.attr("exportBrepToString")()), name};
      return;
    }
    std::string text;
    if (py::isinstance<py::bytes>(input))
      text = py::cast<std::string>(input);
    else if (py::isinstance<py::str>(input) || py::hasattr(input, "__fspath__"))
      text = py::cast<std::string>(py::module_::import("os").attr("fsdecode")(input));
    else
      throw py::type_error("model: expected a path, STEP or BREP text, or an object with exportBrepToString() (got " +
                           py::cast<std::string>(py::str(input.get_type())) + ")");
    if (text.find('\n') != std::string::npos) {
      source = looksLikeStep(text) ? sv::occ::ModelSource{Kind::StepText, std::move(text), name + ".step"}
                                   : sv::occ::ModelSource{Kind::BrepText, std::move(text), name};
      return;
    }
    if (!(endsWithNoCase(text, ".brep") || endsWithNoCase(text, ".brp"))) {
      source = {Kind::StepFile, text, {}};
      return;
    }
    std::error_code ec;
    if (!fs::is_regular_file(text, ec))
      raiseError(sv::cli::kExitInput, {"shadowvol: " + text + ": " + (fs::exists(text, ec) ? "not a regular file" : "no such file")});
    bool ok = false;
    std::string brep = readFile(text, ok);
    if (!ok) raiseError(sv::cli::kExitInput, {"shadowvol: " + text + ": cannot open the file for reading"});
    source = {Kind::BrepText, std::move(brep), name};
  }

  /// The options every contour command shares, for `command` (named in the report's
  /// command_line): the model, the lights (spec strings or directions), scene, tol, threads,
  /// face_timeout; the report returned, not written.
  void contourOptions(sv::cli::SilhouettesOptions& o, const std::string& command, const std::vector<sv::cli::VectorArgument>& lights,
                      const std::optional<std::string>& scene, std::optional<double> tol, std::optional<int> threads,
                      std::optional<double> faceTimeout) const {
    o.model = source.name();
    if (source.kind != sv::occ::ModelSource::Kind::StepFile) o.source = &source;
    o.commandLine = {"python", "shadowvol." + command, o.model};
    if (scene) o.scene = *scene;
    if (tol) o.tol = *tol;
    if (threads) o.threads = *threads;
    if (faceTimeout) o.faceTimeout = *faceTimeout;
    o.reportReturned = true;
    o.quiet = true;
    for (const sv::cli::VectorArgument& l : lights)
      o.lightValues.push_back(l.value ? sv::cli::directionalLightSpec(*l.value, "dir:" + l.text)
                                          : sv::cli::parseLightSpec(l.text));
  }

  /// Run `body` (a command's typed run, given the run's context) on a thread of its own while
  /// this one, without the GIL, waits (waitFor: progress handed on in order, KeyboardInterrupt
  /// and timeout= cancel the token; the run stops at its next check, also while OpenCASCADE
  /// reads, whose reading is then left to finish on its own thread). The body's reportError
  /// lines go to `lines`. Raises unless it returns 0 or 4.
  int run(const std::function<int(sv::cli::RunContext&)>& body, std::optional<double> timeout) {
    startTimeout(token, timeout);
    struct Shared : Channel {
      int code = sv::cli::kExitOk;
      std::string thrown;
      std::vector<std::string> lines;
    };
    auto shared = std::make_shared<Shared>();
    sv::cli::RunContext context;
    context.cancel = &token;
    context.errors = [shared](const std::string& line) {
      const std::lock_guard<std::mutex> lock(shared->mutex);
      shared->lines.push_back(line);
    };
    if (!progress.is_none()) context.progress = Channel::progressInto(shared);
    std::thread worker([&body, &context, shared] {
      try {
        const sv::cli::ErrorSinkScope sink(context.errors);
        shared->code = body(context);
      } catch (const std::exception& e) {
        shared->thrown = e.what();
      }
      shared->finish();
    });
    const WaitEnd end = waitFor(*shared, token, progress, false);
    {
      py::gil_scoped_release release;
      worker.join();
    }
    lines = shared->lines;
    raiseIfStopped(end, timeout, lines);
    if (!shared->thrown.empty()) raiseError(1, {"shadowvol: " + shared->thrown});
    if (!returns(shared->code)) raiseError(shared->code, lines);
    return shared->code;
  }

  py::dict result(int code, const nlohmann::json& report) const {
    py::dict d;
    d["report"] = toPython(report);
    d["partial"] = code == sv::cli::kExitPartial;
    d["warnings"] = lines;
    return d;
  }
};

/// A BREP output that could not be made: reported as the command reports an output it could
/// not write (exit 5).
int outputFailed(const std::string& message) {
  sv::cli::reportError(message);
  return sv::cli::kExitOutput;
}

py::dict shapeDict(const sv::occ::BrepShape& s) {
  py::dict d;
  d["name"] = s.name;
  d["brep"] = s.brep;
  d["faces"] = s.faceNames;
  py::list colors;
  for (const auto& c : s.faceColors) colors.append(c ? py::cast(*c) : py::none());
  d["face_colors"] = colors;
  d["edge_count"] = s.edgeCount;
  return d;
}

py::dict silhouettesCommand(const py::object& model, const py::object& lights, std::optional<double> tol, std::optional<int> threads,
                     std::optional<double> faceTimeout, std::optional<std::string> scene, std::optional<double> timeout, const py::object& progress, const std::string& name) {
  CommandCall call;
  call.progress = progress;
  call.setModel(model, name);
  sv::cli::SilhouettesOptions o;
  call.contourOptions(o, "silhouettes", vectorArguments(lights, "lights"), scene, tol, threads, faceTimeout);
  // `shadowvol silhouettes` to its outputs (computeSilhouettes); the curves as BREP shapes.
  sv::cli::ContourJob job;
  sv::occ::StepAsBrep shapes;
  nlohmann::json report;
  const int code = call.run(
      [&](sv::cli::RunContext& context) {
        o.context = &context;
        o.cancel = context.cancel;
        if (const int c = sv::cli::computeSilhouettes(o, job); c != sv::cli::kExitOk) return c;
        if (const int c = sv::cli::stopIfInterrupted(o); c != sv::cli::kExitOk) return c;
        const auto t0 = std::chrono::steady_clock::now();
        shapes = sv::occ::curvesAsBrep(sv::cli::silhouetteCurveGroups(job));
        if (!shapes.ok()) return outputFailed(shapes.message);
        report = sv::cli::silhouettesReport(job, o, sv::cli::msSince(t0));
        sv::cli::stampReport(report, sv::cli::partialCode(job));
        return sv::cli::reportPartial(job, o);
      },
      timeout);
  py::list perLight;
  for (size_t i = 0; i < shapes.shapes.size(); ++i) {
    py::dict d = shapeDict(shapes.shapes[i]);
    py::list names;
    if (i < report["lights"].size())
      for (const nlohmann::json& c : report["lights"][i]["curves"]) names.append(c["name"].get<std::string>());
    d["curves"] = names;  // the report's curves, in the compound's order
    perLight.append(d);
  }
  py::dict r = call.result(code, report);
  r["lights"] = perLight;
  return r;
}

py::dict volumeCommand(const py::object& model, const py::object& lights, std::optional<double> tol, std::optional<int> threads,
                std::optional<double> faceTimeout, std::optional<std::string> scene, const py::object& clipBox, bool withModel,
                std::optional<double> timeout, const py::object& progress, const std::string& name) {
  CommandCall call;
  call.progress = progress;
  call.setModel(model, name);
  sv::cli::VolumeOptions vo;
  call.contourOptions(vo.contour, "volume", vectorArguments(lights, "lights"), scene, tol, threads, faceTimeout);
  if (py::isinstance<py::str>(clipBox)) {
    vo.clipBox = py::cast<std::string>(clipBox);
  } else if (!clipBox.is_none()) {
    if (!py::isinstance<py::sequence>(clipBox) || py::len(clipBox) != 6)
      throw py::type_error("clip_box: expected a string or a sequence of 6 numbers");
    std::array<double, 6> box{};
    for (size_t k = 0; k < 6; ++k) box[k] = py::cast<double>(clipBox[py::int_(k)]);
    vo.clipBoxValue = box;
    for (size_t k = 0; k < 6; ++k) vo.clipBox += (k ? "," : "") + number(box[k]);  // names it in messages
  }
  vo.withModel = withModel;
  // `shadowvol volume` to its outputs (computeVolume); the surfaces (and the model) as BREP.
  sv::cli::VolumeRun run;
  sv::occ::StepAsBrep shapes;
  nlohmann::json report;
  const int code = call.run(
      [&](sv::cli::RunContext& context) {
        sv::cli::SilhouettesOptions& o = vo.contour;
        o.context = &context;
        o.cancel = context.cancel;
        if (const int c = sv::cli::computeVolume(vo, run); c != sv::cli::kExitOk) return c;
        if (const int c = sv::cli::stopIfInterrupted(o); c != sv::cli::kExitOk) return c;
        const auto t0 = std::chrono::steady_clock::now();
        shapes = sv::occ::surfacesAsBrep(run.groups, withModel ? &call.source : nullptr);
        if (!shapes.ok()) return outputFailed(shapes.message);
        report = sv::cli::volumeReport(run, vo, sv::cli::msSince(t0));
        sv::cli::stampReport(report, run.code());
        sv::cli::reportPartial(run.job, o);
        for (const std::string& p : run.castProblems) sv::cli::reportError(p);
        return run.code();
      },
      timeout);
  py::list perLight;
  py::dict r = call.result(code, report);
  for (size_t i = 0; i < shapes.shapes.size(); ++i) {
    py::dict d = shapeDict(shapes.shapes[i]);
    if (i < run.groups.size())
      perLight.append(d);
    else
      r["model"] = d;
  }
  r["lights"] = perLight;
  return r;
}

/// A camera argument: "X,Y,Z" text as the command reads it, or three numbers as a value.
void cameraVector(const py::object& v, const char* what, std::string& text, std::optional<glm::dvec3>& value) {
  if (v.is_none()) return;
  const std::vector<sv::cli::VectorArgument> a = vectorArguments(v, what);
  if (a.size() != 1) throw py::type_error(std::string(what) + ": expected 'X,Y,Z' or a sequence of three numbers");
  text = a[0].text;
  value = a[0].value;
}

/// The PNG of an image (kExitOutput after reporting when libpng fails).
int encodeImage(const sv::render::Image& img, const std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>& png) {
  const std::string problem = sv::render::encodePng(img.width, img.height, rgb, png);
  return problem.empty() ? static_cast<int>(sv::cli::kExitOk) : outputFailed("the image: " + problem);
}

py::dict renderCommand(const py::object& model, const py::object& lights, const py::object& size, const py::object& eye,
                const py::object& target, const py::object& up, std::optional<double> fov, std::optional<std::string> scene,
                std::optional<std::string> volumes, bool shadowMask, bool noShadows, std::optional<double> pixelTol,
                std::optional<int> shadowMap, std::optional<double> tol, std::optional<int> threads,
                std::optional<double> faceTimeout, std::optional<double> timeout, const py::object& progress, const std::string& name) {
  CommandCall call;
  call.progress = progress;
  call.setModel(model, name);
  sv::cli::RenderCommandOptions ro;
  call.contourOptions(ro.contour, "render", vectorArguments(lights, "lights"), scene, tol, threads, faceTimeout);
  if (py::isinstance<py::str>(size)) ro.size = py::cast<std::string>(size);
  else if (!size.is_none()) {
    if (!py::isinstance<py::sequence>(size) || py::len(size) != 2) throw py::type_error("size: expected 'WxH' or (W, H)");
    ro.sizeValue = std::make_pair(py::cast<int>(size[py::int_(0)]), py::cast<int>(size[py::int_(1)]));
  }
  cameraVector(eye, "eye", ro.eye, ro.eyeValue);
  cameraVector(target, "target", ro.target, ro.targetValue);
  cameraVector(up, "up", ro.up, ro.upValue);
  ro.fov = fov;
  if (volumes) ro.volumes = *volumes;
  ro.noShadows = noShadows;
  if (pixelTol) ro.pixelTol = *pixelTol;
  if (shadowMap) ro.shadowMap = *shadowMap;
  // `shadowvol render` to its outputs (computeRender); the image and the mask as PNG bytes.
  sv::cli::RenderRun run;
  std::vector<std::uint8_t> png, mask;
  nlohmann::json report;
  const int code = call.run(
      [&](sv::cli::RunContext& context) {
        sv::cli::SilhouettesOptions& o = ro.contour;
        o.context = &context;
        o.cancel = context.cancel;
        if (const int c = sv::cli::computeRender(ro, run); c != sv::cli::kExitOk) return c;
        if (const int c = sv::cli::stopIfInterrupted(o); c != sv::cli::kExitOk) return c;
        if (const int c = encodeImage(run.image, run.image.rgb, png); c != sv::cli::kExitOk) return c;
        if (shadowMask)
          if (const int c = encodeImage(run.image, sv::cli::maskRgb(run.image), mask); c != sv::cli::kExitOk) return c;
        report = sv::cli::renderReport(run, o);
        sv::cli::stampReport(report, run.code());
        sv::cli::reportRenderProblems(o, run);
        return run.code();
      },
      timeout);
  py::dict r = call.result(code, report);
  r["png"] = py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
  r["width"] = run.image.width;
  r["height"] = run.image.height;
  r["shadow_mask"] = shadowMask ? py::object(py::bytes(reinterpret_cast<const char*>(mask.data()), mask.size())) : py::object(py::none());
  return r;
}

py::dict accessCommand(const py::object& model, const py::object& dirs, bool mould, bool search, std::optional<double> tol,
                std::optional<int> threads, std::optional<double> faceTimeout, std::optional<double> timeout, const py::object& progress, const std::string& name) {
  CommandCall call;
  call.progress = progress;
  call.setModel(model, name);
  sv::cli::AccessCommandOptions ao;
  sv::cli::SilhouettesOptions& o = ao.contour;
  o.tol = sv::cli::kAccessTol;  // as `shadowvol access`
  o.progressNoun = "direction";
  call.contourOptions(o, "access", {}, std::nullopt, tol, threads, faceTimeout);
  ao.dirValues = vectorArguments(dirs, "dirs");
  ao.mould = mould;
  ao.search = search;
  // `shadowvol access` to its outputs (computeAccess); the split part and the parting lines as BREP.
  sv::cli::AccessRun run;
  sv::occ::PiecesAsBrep part;
  sv::occ::StepAsBrep partingLines;
  const int code = call.run(
      [&](sv::cli::RunContext& context) {
        o.context = &context;
        o.cancel = context.cancel;
        if (const int c = sv::cli::computeAccess(ao, run); c != sv::cli::kExitOk) return c;
        if (const int c = sv::cli::stopIfInterrupted(o); c != sv::cli::kExitOk) return c;
        part = sv::occ::piecesAsBrep(run.job.read.model, sv::cli::accessPartName(o), run.pieces, ao.solids);
        if (!part.shapes.ok() || part.shapes.shapes.empty()) return outputFailed(part.shapes.message);
        partingLines = sv::occ::curvesAsBrep(run.partingLines);
        if (!partingLines.ok()) return outputFailed(partingLines.message);
        const int c = sv::cli::finishAccessReport(run, part.warnings, "");
        sv::cli::reportAccessProblems(o, run, part.warnings);
        return c;
      },
      timeout);
  py::dict r = call.result(code, run.report);
  // The split part: per face of Shape.Faces its piece's class (the typed pieces, in face order).
  py::dict partDict = shapeDict(part.shapes.shapes.front());
  py::list classes;
  for (const int k : part.facePieces) classes.append(k >= 0 ? run.pieceClasses[static_cast<size_t>(k)] : std::string());
  partDict["classes"] = classes;
  r["part"] = partDict;
  py::list lines;
  for (const auto& shape : partingLines.shapes) lines.append(shapeDict(shape));
  r["parting_lines"] = lines;
  return r;
}

// ---- The typed API: Model objects and results as objects with attributes and NumPy arrays ----
// (no argument strings, no temporary files, no names parsed: the library's calls themselves).

/// A model read by read_step: shared, immutable (results refer to its faces by index).
struct PyModel {
  std::shared_ptr<const sv::Model> model;
  sv::occ::ReadStatus status = sv::occ::ReadStatus::Ok;
  std::string message;
};

/// Run work(token, progress) on a worker thread while Python waits (waitFor); stops as the
/// token does. The work must own or outlive-proof what it uses unless !abandonOnStop.
template <class Result, class Work>
Result runTyped(Work work, std::optional<double> timeout, const py::object& progress, bool abandonOnStop) {
  struct Shared : Channel {
    sv::CancelToken token;
    Result result;
    std::string thrown;
  };
  auto shared = std::make_shared<Shared>();
  startTimeout(shared->token, timeout);
  const sv::ProgressFn onProgress = progress.is_none() ? sv::ProgressFn() : Channel::progressInto(shared);
  std::thread worker([shared, work, onProgress]() mutable {
    try {
      shared->result = work(shared->token, onProgress);
    } catch (const std::exception& e) {
      shared->thrown = e.what();
    }
    shared->finish();
  });
  const WaitEnd end = waitFor(*shared, shared->token, progress, abandonOnStop);
  bool finished;
  {
    const std::lock_guard<std::mutex> lock(shared->mutex);
    finished = shared->finished;
  }
  if (finished || !abandonOnStop) {
    py::gil_scoped_release release;
    worker.join();
  } else {
    worker.detach();  // OpenCASCADE still reading: it finishes on its own, its result dropped
  }
  raiseIfStopped(end, timeout, {});
  if (!shared->thrown.empty()) raiseError(1, {"shadowvol: " + shared->thrown});
  return std::move(shared->result);
}

PyModel readStepTyped(const std::string& path, std::optional<int> threads, bool heal, std::optional<double> timeout) {
  sv::occ::ReadOptions ro;
  ro.threads = threads.value_or(0);
  ro.heal = heal;
  auto r = runTyped<std::shared_ptr<sv::occ::ReadResult>>(
      [path, ro](const sv::CancelToken&, const sv::ProgressFn&) { return std::make_shared<sv::occ::ReadResult>(sv::occ::readStep(path, ro)); },
      timeout, py::none(), true);
  if (!sv::occ::hasModel(r->status)) raiseError(sv::cli::kExitInput, {"shadowvol: " + r->message});
  PyModel m;
  m.status = r->status;
  m.message = r->message;
  m.model = std::make_shared<const sv::Model>(std::move(r->model));
  return m;
}

std::vector<sv::Light> typedLights(const py::handle& lights) {
  std::vector<sv::Light> out;
  for (const sv::cli::VectorArgument& a : vectorArguments(lights, "lights")) {
    const sv::cli::LightSpecResult l = a.value ? sv::cli::directionalLightSpec(*a.value, "dir:" + a.text)
                                                   : sv::cli::parseLightSpec(a.text);
    if (!l.ok) throw py::value_error("light '" + l.spec.text + "': " + l.error);
    out.push_back(l.spec.light);
  }
  if (out.empty()) throw py::value_error("lights: give at least one light");
  return out;
}

/// Homogeneous poles (nu, nv, 4) of a surface; (n, 4) of a curve.
py::array_t<double> polesArray(const sv::BSplineSurface& s) {
  py::array_t<double> a({s.nu, s.nv, 4});
  auto v = a.mutable_unchecked<3>();
  for (int i = 0; i < s.nu; ++i)
    for (int j = 0; j < s.nv; ++j)
      for (int k = 0; k < 4; ++k) v(i, j, k) = s.hpole(i, j)[k];
  return a;
}
py::array_t<double> polesArray(const sv::Curve3& c) {
  const int n = c.poleCount();
  py::array_t<double> a({n, 4});
  auto v = a.mutable_unchecked<2>();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) v(i, k) = c.poles[static_cast<size_t>(i)][k];
  return a;
}

sv::ContourOptions contourOptions(const sv::Model& model, double tol, int threads, double faceTimeout) {
  sv::ContourOptions co;
  co.interior.face.tol = tol;
  co.interior.face.diagonal = model.box.diagonal();
  co.interior.face.timeBudgetMs = faceTimeout * 1000;
  co.interior.threads = threads;
  return co;
}

std::shared_ptr<sv::ShadowVolumeSet> shadowVolumesTyped(const PyModel& m, const py::object& lights, double tol, int threads,
                                                        double faceTimeout, std::optional<double> timeout, const py::object& progress) {
  sv::ShadowVolumeOptions opt;
  opt.contours = contourOptions(*m.model, tol, threads, faceTimeout);
  const std::vector<sv::Light> ls = typedLights(lights);
  const std::shared_ptr<const sv::Model> model = m.model;
  return runTyped<std::shared_ptr<sv::ShadowVolumeSet>>(
      [model, ls, opt](const sv::CancelToken& token, const sv::ProgressFn& onProgress) mutable {
        opt.cancel = &token;
        opt.progress = onProgress;
        return std::make_shared<sv::ShadowVolumeSet>(sv::shadowVolumes(*model, ls, opt));
      },
      timeout, progress, false);
}

/// render(Model, ...): the image as a NumPy array (height, width, 3) of uint8, and the mask.
py::dict renderTyped(const PyModel& m, const py::object& lights, std::pair<int, int> size, const py::object& eye, const py::object& target,
                     double fov, bool noShadows, double pixelTol, double tol, int threads, double faceTimeout,
                     const std::string& ground, std::optional<double> timeout, const py::object& progress) {
  if (ground != "on" && ground != "off" && ground != "auto") throw py::value_error("ground: '" + ground + "' is not on, off or auto");
  const std::vector<sv::Light> ls = typedLights(lights);
  sv::render::Camera cam = sv::render::frameBox(m.model->box, size.first, size.second, fov);
  if (!eye.is_none() && !target.is_none()) {
    std::string error;
    if (!sv::cli::parseVector3(vectorText(eye, "eye"), cam.eye, error) || !sv::cli::parseVector3(vectorText(target, "target"), cam.target, error))
      throw py::value_error("eye/target: " + error);
  }
  sv::render::RenderOptions ro;
  ro.tolPixels = pixelTol;
  ro.shadows = !noShadows;
  ro.threads = threads;
  // As the command's --ground: auto draws it when the camera is framed on the model.
  ro.ground = ground == "on" || (ground == "auto" && (eye.is_none() || target.is_none()));
  sv::ShadowVolumeOptions opt;
  opt.contours = contourOptions(*m.model, tol, threads, faceTimeout);
  const std::shared_ptr<const sv::Model> model = m.model;
  auto image = runTyped<std::shared_ptr<sv::render::Image>>(
      [model, ls, opt, cam, ro, noShadows](const sv::CancelToken& token, const sv::ProgressFn& onProgress) mutable {
        std::vector<sv::render::SceneLight> scene;
        for (const sv::Light& l : ls) scene.push_back({l, glm::dvec3(1.0 / std::sqrt(static_cast<double>(ls.size()))), {}});
        if (!noShadows) {
          opt.cancel = &token;
          opt.progress = onProgress;
          const sv::ShadowVolumeSet set = sv::shadowVolumes(*model, ls, opt);
          if (set.status == sv::ShadowVolumeSet::Status::Cancelled) return std::shared_ptr<sv::render::Image>();
          for (const sv::ShadowVolume& v : set.surfaces) scene[v.light].shadows.push_back({v.surface, v.occlusion});
        }
        ro.cancel = &token;
        return std::make_shared<sv::render::Image>(sv::render::renderScene(*model, scene, cam, ro));
      },
      timeout, progress, false);
  py::array_t<std::uint8_t> rgb({image->height, image->width, 3});
  std::copy(image->rgb.begin(), image->rgb.end(), rgb.mutable_data());
  py::array_t<std::uint8_t> mask({image->height, image->width});
  std::copy(image->mask.begin(), image->mask.end(), mask.mutable_data());
  py::dict d;
  d["rgb"] = rgb;
  d["mask"] = mask;
  d["width"] = image->width;
  d["height"] = image->height;
  return d;
}

std::shared_ptr<sv::AccessResult> accessTyped(const PyModel& m, const py::object& dirs, double tol, int threads,
                                              std::optional<double> timeout, const py::object& progress) {
  std::vector<glm::dvec3> ds;
  for (const sv::cli::VectorArgument& a : vectorArguments(dirs, "dirs")) {
    glm::dvec3 d = a.value.value_or(glm::dvec3(0));
    std::string error;
    if (!a.value && !sv::cli::parseVector3(a.text, d, error)) throw py::value_error("dir '" + a.text + "': " + error);
    ds.push_back(d);
  }
  if (ds.empty()) throw py::value_error("dirs: give at least one direction");
  sv::AccessOptions ao;
  ao.tolRel = tol;
  ao.threads = threads;
  const std::shared_ptr<const sv::Model> model = m.model;
  auto r = runTyped<std::shared_ptr<sv::AccessResult>>(
      [model, ds, ao](const sv::CancelToken& token, const sv::ProgressFn& onProgress) mutable {
        ao.cancel = &token;
        ao.progress = onProgress;
        return std::make_shared<sv::AccessResult>(sv::accessibility(*model, ds, ao));
      },
      timeout, progress, false);
  return r;
}

const char* statusText(sv::ShadowVolumeSet::Status s) {
  return s == sv::ShadowVolumeSet::Status::Ok ? "ok" : s == sv::ShadowVolumeSet::Status::Partial ? "partial" : "cancelled";
}
const char* statusText(sv::AccessResult::Status s) {
  return s == sv::AccessResult::Status::Ok ? "ok" : s == sv::AccessResult::Status::Partial ? "partial" : "cancelled";
}

/// The typed API's classes: Model and the results.
void bindTypedClasses(py::module_& m) {
  using py::arg;
  const py::none none;
  py::class_<PyModel>(m, "Model", "A model read by read_step: faces as B-spline surfaces, names and colours as fields.")
      .def_property_readonly("source", [](const PyModel& p) { return p.model->source; })
      .def_property_readonly("partial", [](const PyModel& p) { return p.status == sv::occ::ReadStatus::Partial; })
      .def_property_readonly("message", [](const PyModel& p) { return p.message; })
      .def_property_readonly("face_count", [](const PyModel& p) { return p.model->faces.size(); })
      .def_property_readonly("face_names", [](const PyModel& p) {
        std::vector<std::string> n;
        for (const sv::Face& f : p.model->faces) n.push_back(f.name);
        return n;
      })
      .def_property_readonly("face_colors", [](const PyModel& p) {
        py::list l;
        for (const sv::Face& f : p.model->faces) l.append(f.color ? py::cast(*f.color) : py::none());
        return l;
      })
      .def_property_readonly("box", [](const PyModel& p) {
        py::array_t<double> a({2, 3});
        auto v = a.mutable_unchecked<2>();
        for (int k = 0; k < 3; ++k) v(0, k) = p.model->box.lo[k], v(1, k) = p.model->box.hi[k];
        return a;
      })
      .def_property_readonly("problems", [](const PyModel& p) {
        py::list l;
        for (const sv::FaceProblem& f : p.model->problems) l.append(py::make_tuple(f.face, f.reason));
        return l;
      })
      .def("face_poles", [](const PyModel& p, size_t i) { return polesArray(p.model->faces.at(i).surface); }, arg("face"),
           "Homogeneous poles (nu, nv, 4) of face i's B-spline surface.");
  py::class_<sv::ShadowVolume>(m, "ShadowSurface", "One shadow surface: its light, kind, occlusion count and source as fields.")
      .def_readonly("light", &sv::ShadowVolume::light)
      .def_property_readonly("kind", [](const sv::ShadowVolume& v) { return std::string(sv::toString(v.kind)); })
      .def_readonly("occlusion", &sv::ShadowVolume::occlusion)
      .def_readonly("source_face", &sv::ShadowVolume::sourceFace)
      .def_readonly("other_face", &sv::ShadowVolume::otherFace)
      .def_readonly("source_edge", &sv::ShadowVolume::sourceEdge)
      .def_readonly("contour", &sv::ShadowVolume::contour)
      .def_property_readonly("degrees", [](const sv::ShadowVolume& v) { return py::make_tuple(v.surface.degreeU, v.surface.degreeV); })
      .def_property_readonly("knots_u", [](const sv::ShadowVolume& v) { return py::array_t<double>(v.surface.knotsU.size(), v.surface.knotsU.data()); })
      .def_property_readonly("knots_v", [](const sv::ShadowVolume& v) { return py::array_t<double>(v.surface.knotsV.size(), v.surface.knotsV.data()); })
      .def_property_readonly("poles", [](const sv::ShadowVolume& v) { return polesArray(v.surface); })
      .def("eval", [](const sv::ShadowVolume& v, double u, double w) {
        const glm::dvec3 p = v.surface.eval(u, w);
        return py::make_tuple(p.x, p.y, p.z);
      });
  py::class_<sv::ShadowVolumeSet, std::shared_ptr<sv::ShadowVolumeSet>>(m, "ShadowVolumes", "shadow_volumes' result.")
      .def_property_readonly("status", [](const sv::ShadowVolumeSet& s) { return statusText(s.status); })
      .def_readonly("surfaces", &sv::ShadowVolumeSet::surfaces)
      .def_property_readonly("problems", [](const sv::ShadowVolumeSet& s) {
        py::list l;
        for (const sv::CastProblem& p : s.problems) l.append(py::make_tuple(p.light, p.contour, p.message));
        return l;
      })
      .def_property_readonly("unfinished_faces", [](const sv::ShadowVolumeSet& s) {
        std::vector<int> n;
        for (const sv::LightContours& c : s.contours) n.push_back(c.interior.unfinishedFaces);
        return n;
      })
      .def_property_readonly("contours", [](const sv::ShadowVolumeSet& s) {
        py::list perLight;
        for (const sv::LightContours& lc : s.contours) {
          py::list l;
          for (const sv::Contour& c : lc.contours) {
            py::dict d;
            d["kind"] = sv::toString(c.kind);
            d["occlusion"] = c.occlusion;
            d["source_face"] = c.sourceFace;
            d["degree"] = c.xyz.degree;
            d["knots"] = py::array_t<double>(c.xyz.knots.size(), c.xyz.knots.data());
            d["poles"] = polesArray(c.xyz);
            l.append(d);
          }
          perLight.append(l);
        }
        return perLight;
      });
  py::class_<sv::AccessResult, std::shared_ptr<sv::AccessResult>>(m, "Access", "access(Model, ...)'s result.")
      .def_property_readonly("status", [](const sv::AccessResult& r) { return statusText(r.status); })
      .def_property_readonly("pieces", [](const sv::AccessResult& r) {
        py::list l;
        for (const sv::AccessPiece& p : r.pieces) {
          py::dict d;
          d["face"] = p.face;
          d["area"] = p.region.area;
          py::list classes;
          for (sv::AccessClass c : p.classes) classes.append(sv::toString(c));
          d["classes"] = classes;
          d["point"] = py::make_tuple(p.point.x, p.point.y, p.point.z);
          l.append(d);
        }
        return l;
      })
      .def_readonly("face_areas", &sv::AccessResult::faceAreas)
      .def_readonly("problems", &sv::AccessResult::problems);

}

/// The typed functions (beside the command-line ones, which keep their names).
void bindTypedFunctions(py::module_& m) {
  using py::arg;
  const py::none none;
  m.def("read_step", &readStepTyped,
        "read_step(path, *, threads=None, heal=True, timeout=None) -> Model\n\n"
        "Read a STEP file (the bridge's readStep). Raises shadowvol.Error (exit_code 3) for a file without a model; "
        "timeout= and Ctrl-C stop waiting for OpenCASCADE, which cannot be interrupted (its thread finishes alone).",
        arg("path"), py::kw_only(), arg("threads") = none, arg("heal") = true, arg("timeout") = none);
  m.def("shadow_volumes", &shadowVolumesTyped,
        "shadow_volumes(model, lights, *, tol=1e-7, threads=0, face_timeout=60, timeout=None, progress=None) -> ShadowVolumes\n\n"
        "sv::shadowVolumes on a Model: surfaces with light, kind, occlusion, source_face (index into the model's faces), "
        "poles (NumPy (nu, nv, 4), homogeneous), knots.",
        arg("model"), arg("lights"), py::kw_only(), arg("tol") = 1e-7, arg("threads") = 0, arg("face_timeout") = 60.0,
        arg("timeout") = none, arg("progress") = none);
  m.def("render_image", &renderTyped,
        "render_image(model, lights, *, size=(500, 350), eye=None, target=None, fov=40, no_shadows=False, pixel_tol=0.5, "
        "tol=1e-7, threads=0, face_timeout=60, ground='auto', timeout=None, progress=None) -> dict\n\n"
        "sv::shadowVolumes + render::renderScene on a Model: {'rgb': uint8 array (height, width, 3), 'mask': (height, width), "
        "'width', 'height'}; the camera framed on the model unless eye and target are given; ground: a plane under the part "
        "that shows its shadows, 'on', 'off' or 'auto' (on when the camera is framed), as the command's --ground.",
        arg("model"), arg("lights"), py::kw_only(), arg("size") = std::make_pair(500, 350), arg("eye") = none,
        arg("target") = none, arg("fov") = 40.0, arg("no_shadows") = false, arg("pixel_tol") = 0.5, arg("tol") = 1e-7,
        arg("threads") = 0, arg("face_timeout") = 60.0, arg("ground") = "auto", arg("timeout") = none, arg("progress") = none);
  m.def("accessibility", &accessTyped,
        "accessibility(model, dirs, *, tol=1e-6, threads=0, timeout=None, progress=None) -> Access\n\n"
        "sv::accessibility on a Model: pieces with face, area, classes per direction, point.",
        arg("model"), arg("dirs"), py::kw_only(), arg("tol") = 1e-6, arg("threads") = 0, arg("timeout") = none,
        arg("progress") = none);
}

}  // namespace

PYBIND11_MODULE(shadowvol, m) {
  m.doc() = "Shadow volumes, silhouettes, shadowed renders and accessibility of STEP B-spline models "
            "(the `shadowvol` command's silhouettes, volume, render and access as functions).";
  gErrorType = PyErr_NewExceptionWithDoc(
      "shadowvol.Error",
      "A shadowvol command failed: the text is the command's error lines ('shadowvol: <input>: <what is wrong>'), "
      "exit_code its exit code (2 usage, 3 input, 5 output), messages the lines as a list.",
      PyExc_RuntimeError, nullptr);
  m.attr("Error") = py::handle(gErrorType);
  PyObject* timeoutBases = PyTuple_Pack(2, gErrorType, PyExc_TimeoutError);
  gTimeoutType = PyErr_NewExceptionWithDoc("shadowvol.TimeoutError",
                                           "The call's timeout= ran out (reading included): it stopped and returned nothing; "
                                           "exit_code 130.",
                                           timeoutBases, nullptr);
  Py_DECREF(timeoutBases);
  m.attr("TimeoutError") = py::handle(gTimeoutType);
  m.attr("__version__") = SV_VERSION;
  bindTypedClasses(m);
  bindTypedFunctions(m);
  using py::arg;
  const py::none none;

  m.def("silhouettes", &silhouettesCommand,
        "silhouettes(model, lights=None, *, tol=None, threads=None, face_timeout=None, scene=None, timeout=None, progress=None, name='model') -> dict\n\n"
        "Every contour of every light (`shadowvol silhouettes`). model: a STEP/BREP path, STEP or BREP text, or an object "
        "with exportBrepToString() (FreeCAD Part.Shape). lights: 'dir:X,Y,Z' / 'point:X,Y,Z', a direction (X, Y, Z) or a "
        "list of them (or scene=FILE). Returns {'report': dict (the --report JSON), 'lights': [{'name', 'brep' (a compound "
        "of edges), 'curves' (their names, in order), 'edge_count', ...}], 'partial', 'warnings'}.",
        arg("model"), arg("lights") = none, py::kw_only(), arg("tol") = none, arg("threads") = none,
        arg("face_timeout") = none, arg("scene") = none, arg("timeout") = none, arg("progress") = none, arg("name") = "model");
  m.def("volume", &volumeCommand,
        "volume(model, lights=None, *, tol=None, threads=None, face_timeout=None, scene=None, clip_box=None, "
        "with_model=False, timeout=None, progress=None, name='model') -> dict\n\n"
        "The shadow surfaces of every light (`shadowvol volume`). Returns {'report', 'lights': [{'name', 'brep' (a "
        "compound of faces), 'faces' (their names in Shape.Faces order), ...}], 'model' (with with_model), 'partial', "
        "'warnings'}.",
        arg("model"), arg("lights") = none, py::kw_only(), arg("tol") = none, arg("threads") = none,
        arg("face_timeout") = none, arg("scene") = none, arg("clip_box") = none, arg("with_model") = false,
        arg("timeout") = none, arg("progress") = none, arg("name") = "model");
  m.def("render", &renderCommand,
        "render(model, lights=None, *, size=None, eye=None, target=None, up=None, fov=None, scene=None, volumes=None, "
        "shadow_mask=False, no_shadows=False, pixel_tol=None, shadow_map=None, tol=None, threads=None, "
        "face_timeout=None, timeout=None, progress=None, name='model') -> dict\n\n"
        "The model rendered with exact hard shadows (`shadowvol render`). size: 'WxH' or (W, H); eye/target/up: "
        "'X,Y,Z' or three numbers. Returns {'report', 'png': bytes, 'width', 'height', 'shadow_mask': PNG bytes "
        "(every channel of a pixel: 0 no surface, 255 surface lit by every light, 100 surface in the shadow of at "
        "least one light) or None, 'partial', 'warnings'}.",
        arg("model"), arg("lights") = none, py::kw_only(), arg("size") = none, arg("eye") = none, arg("target") = none,
        arg("up") = none, arg("fov") = none, arg("scene") = none, arg("volumes") = none, arg("shadow_mask") = false,
        arg("no_shadows") = false, arg("pixel_tol") = none, arg("shadow_map") = none, arg("tol") = none,
        arg("threads") = none, arg("face_timeout") = none, arg("timeout") = none, arg("progress") = none, arg("name") = "model");
  m.def("access", &accessCommand,
        "access(model, dirs=None, *, mould=False, search=False, tol=None, threads=None, face_timeout=None, "
        "timeout=None, progress=None, name='model') -> dict\n\n"
        "Accessibility from directions of access (`shadowvol access`). dirs: 'X,Y,Z', a direction or a list of them. "
        "Returns {'report', 'part': {'brep' (the split part), 'faces' (piece names), 'classes' (per face of "
        "Shape.Faces: accessible, shadowed, back_facing; mould: direction1, direction2, both, undercut, zero_draft), "
        "'face_colors' (the command's RGB per class)}, 'parting_lines': [{'name', 'brep'}], 'partial', 'warnings'}.",
        arg("model"), arg("dirs") = none, py::kw_only(), arg("mould") = false, arg("search") = false, arg("tol") = none,
        arg("threads") = none, arg("face_timeout") = none, arg("timeout") = none, arg("progress") = none, arg("name") = "model");
}
