#pragma once
/// \file commands.h
/// Entry points of the `shadowvol` subcommands (sv::cli::run dispatches to them). Each subcommand lives in cmd_<name>.cpp with
/// an add<Name>Command (registers it and its options on the app) and a run<Name> (does the
/// work, returns the exit code). The cli holds no algorithm: it calls the modules and prints.
#include <CLI/CLI.hpp>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "light_spec.h"
#include "occ_bridge/step_reader.h"
#include "shadowvol/cancel.h"
#include "shadowvol/silhouette.h"

namespace sv::cli {

/// Exit codes of every subcommand (documented in run.cpp).
enum ExitCode : int {
  kExitOk = 0,       ///< success
  kExitUsage = 2,    ///< bad command line
  kExitInput = 3,    ///< the input file is missing, unreadable, not STEP, truncated, has no shape/faces
  kExitPartial = 4,  ///< the model was read but some faces were not converted (or not finished)
  kExitOutput = 5,   ///< an output file could not be written (e.g. its folder is missing)
  kExitTimeout = 6,  ///< --timeout ran out while the model was still being read (no output; only the report)
  kExitInterrupted = 130,  ///< stopped by SIGINT before any output was written (only the report)
};

/// Print "shadowvol: <message>" as one line on stderr (line breaks in message become spaces),
/// or hand that line to the error sink of the run() in progress on this thread when it has one.
void reportError(const std::string& message);

/// Receives the lines reportError would print (the Python module turns them into its
/// exceptions' messages). Called from the thread that runs the command, one line at a time.
using ErrorSink = std::function<void(const std::string& line)>;

/// What a caller of run() gives it and gets back besides the exit code. Everything a command
/// needs beyond its arguments is here: run() is reentrant (two calls may run at once on two
/// threads), with no process-wide mutable state.
struct RunContext {
  /// Stops the command at its next check (Ctrl-C in main's SIGINT handler, Python's
  /// KeyboardInterrupt, a deadline): it then returns kExitInterrupted after reporting
  /// "interrupted", with no output written. May be null (nothing stops it but --timeout).
  const CancelToken* cancel = nullptr;
  /// Lines for stderr go here instead when set (this run's lines only).
  ErrorSink errors;
  /// Progress of the computing stages, in order (from worker threads, serialised): e.g.
  /// ("light 1/2 dir:0,0,-1", faces done, faces) while contours are solved, then the
  /// accessibility stages. May be empty. The terminal's progress line is independent of it.
  ProgressFn progress;
  /// Set when the command stopped while OpenCASCADE was still reading on a thread of its own
  /// (readStoppable): that thread goes on until OpenCASCADE is done; the process should end
  /// without static destructors (main: std::_Exit) or let it finish.
  bool readingAbandoned = false;
};

/// Sends this thread's reportError lines to `sink` (none: stderr) while it lives: run() holds
/// one for its call; a caller of a command's typed run (command_runs.h) holds its own.
class ErrorSinkScope {
 public:
  explicit ErrorSinkScope(const ErrorSink& sink);
  ~ErrorSinkScope();
  ErrorSinkScope(const ErrorSinkScope&) = delete;
  ErrorSinkScope& operator=(const ErrorSinkScope&) = delete;

 private:
  const ErrorSink* previous_;
};

/// "shadowvol 0.1.0 (OpenCASCADE 7.6.3)": the project's and OpenCASCADE's versions.
std::string versionText();

/// Print "shadowvol: <line>" on stderr: the summary of an output written. Nothing when an
/// error sink is set (a caller such as the Python module returns its results as values).
void reportInfo(const std::string& line);

/// The whole command line without the program name, e.g. {"volume", "m.step", "--light",
/// "dir:0,0,-1", "-o", "v.step"}: parsed and run as `shadowvol` does; returns the exit code.
/// Reentrant. --timeout that runs out while the model is being read returns exit 6 at once
/// (the reading is abandoned on its thread, see RunContext::readingAbandoned); the context's
/// token stopping returns 130 at the next check, also while reading. No signal is handled
/// here: main's SIGINT handler cancels the token it gives.
int run(const std::vector<std::string>& args, RunContext& context);
/// run() without a token or sink (errors on stderr).
int run(const std::vector<std::string>& args);

/// `shadowvol info MODEL.step [--json]`: summary of a STEP model as the project reads it.
struct InfoOptions {
  std::string model;  ///< path of the STEP file
  bool json = false;  ///< print JSON instead of text
  int threads = 0;    ///< threads converting the faces (0 = all hardware threads)
  std::string cache;  ///< --cache DIR: the model cache (empty: SHADOWVOL_CACHE, else none)
  RunContext* context = nullptr;  ///< the run's token (Ctrl-C while reading) and state (set by run)
};
CLI::App* addInfoCommand(CLI::App& app, InfoOptions& options);
int runInfo(const InfoOptions& options);

/// `shadowvol silhouettes MODEL.step --light SPEC [--light SPEC ...] -o CURVES.step [--tol T]
/// [--report R.json] [--threads N] [--scene FILE]`: interior silhouettes of every face for
/// every light, written as one STEP curve group per light plus an optional JSON report.
struct SilhouettesOptions {
  std::string model;                ///< path of the STEP file (with `source`: the name of the text)
  /// The model as text (the Python module's STEP or BREP text); null: the file `model`.
  const occ::ModelSource* source = nullptr;
  std::vector<std::string> lights;  ///< light specs from the command line (override the scene's)
  /// Lights parsed by the caller (the Python module: spec strings and directions given as
  /// numbers), used instead of `lights` when not empty; one not ok is reported as --light's.
  std::vector<LightSpecResult> lightValues;
  std::string output;               ///< CURVES.step
  double tol = 1e-7;                ///< relative to the model's bounding-box diagonal
  std::string report;               ///< R.json; empty = none
  bool reportReturned = false;      ///< the report is returned as a value (messages say "listed in the report")
  int threads = 0;                  ///< 0 = all hardware threads
  std::string cache;                ///< --cache DIR: the model cache (empty: SHADOWVOL_CACHE, else none)
  std::string scene;                ///< scene preset; its lights are used when no --light is given
  double faceTimeout = 60;          ///< seconds per face before it is reported unfinished (0 = none)
  double timeout = 0;               ///< seconds for the whole command; faces unfinished then are reported (0 = none)
  long maxPatches = SilhouetteOptions{}.maxPatches;  ///< --max-patches: the solver's work bound per face
  bool quiet = false;               ///< -q: no summary lines on success (errors and warnings still)
  std::vector<std::string> commandLine;  ///< the whole command line, for the report (set by run)
  std::string progressNoun = "light";    ///< what a light is called in progress lines ("direction" for access)
  RunContext* context = nullptr;         ///< the run's token, sink and reading state (set by run)
  const CancelToken* cancel = nullptr;   ///< context->cancel (set by run; may be null)
};
CLI::App* addSilhouettesCommand(CLI::App& app, SilhouettesOptions& options);
int runSilhouettes(const SilhouettesOptions& options);
/// The options both contour commands take (model, --light, -o, --tol, --report, --threads,
/// --face-timeout, --scene).
void addContourOptions(CLI::App& cmd, SilhouettesOptions& options, const std::string& outputHelp);
/// --max-patches and -q, which every computing command takes (addContourOptions adds them).
void addLimitAndQuietOptions(CLI::App& cmd, SilhouettesOptions& options);

/// `shadowvol volume MODEL.step --light SPEC [--light SPEC ...] -o OUT.step [--tol T]
/// [--report R.json] [--with-model] ...`: the shadow surfaces of every light (ruled B-spline
/// faces of degree 1 in V, oriented out of the shadow), one compound per light.
struct VolumeOptions {
  SilhouettesOptions contour;  ///< the options shared with `silhouettes`
  bool withModel = false;      ///< also write the model's own faces (last, after the lights)
  std::string clipBox;         ///< "X0,Y0,Z0,X1,Y1,Z1": rulings end exactly on this box (empty = none)
  /// The clip box given as numbers (the Python module), used instead of parsing clipBox (which
  /// then only names it in messages).
  std::optional<std::array<double, 6>> clipBoxValue;
};
CLI::App* addVolumeCommand(CLI::App& app, VolumeOptions& options);
int runVolume(const VolumeOptions& options);

/// `shadowvol render SCENE.step -o IMAGE.png --light SPEC [...] [--eye X,Y,Z --target X,Y,Z]
/// [--up X,Y,Z] [--fov DEG] [--size WxH] [--shadow-mask MASK.png] [--volumes VOL.step]
/// [--scene FILE] [--no-shadows] [--pixel-tol P] [--report R.json]`.
struct RenderCommandOptions {
  SilhouettesOptions contour;  ///< model, lights, -o (the PNG), tolerance, report, threads, scene
  std::string eye, target, up;  ///< "X,Y,Z"; empty = the scene's, else framed automatically
  std::optional<double> fov;    ///< degrees; empty = the scene's (default 40)
  std::string size;             ///< "WxH"; empty = the scene's (default 500x350)
  std::string shadowMask;       ///< MASK.png; empty = none
  std::string volumes;          ///< VOL.step from `shadowvol volume`; empty = compute
  bool noShadows = false;
  double pixelTol = 0.5;        ///< screen-space tessellation tolerance (pixels)
  int shadowMap = 0;            ///< > 0: shadow-map baseline of this size instead of the volumes
  int spp = 1;                  ///< anti-aliasing samples per pixel (render::RenderOptions::samplesPerPixel)
  std::string ground = "auto";  ///< on, off, or auto: on when the camera is framed automatically
  /// The camera given as values (the Python module), used instead of eye, target, up, size.
  std::optional<glm::dvec3> eyeValue, targetValue, upValue;
  std::optional<std::pair<int, int>> sizeValue;
};
CLI::App* addRenderCommand(CLI::App& app, RenderCommandOptions& options);
int runRender(const RenderCommandOptions& options);

/// `shadowvol access PART.step --dir X,Y,Z [--dir ...] -o OUT.step [--report R.json] [--mould]
/// [--search] [--tol T] ...`: faces split into accessible and inaccessible regions.
/// The default cut-line tolerance of `access` (relative to the diagonal).
constexpr double kAccessTol = 1e-6;

struct AccessCommandOptions {
  SilhouettesOptions contour;     ///< model, -o, --report, --tol, --threads, timeouts (lights: from --dir)
  std::vector<std::string> dirs;  ///< "X,Y,Z" directions the tool travels
  /// Directions given by the caller (the Python module: strings or numbers), used instead of
  /// `dirs` when not empty; `text` names a direction given as numbers in messages.
  std::vector<VectorArgument> dirValues;
  bool mould = false;             ///< each direction with its opposite
  bool search = false;            ///< rank candidate pull directions by undercut area
  double draftAngle = 0;          ///< --draft-angle A (degrees; 0 = no draft analysis)
  bool solids = false;            ///< --solids: sew the pieces into shells and solids
  std::string partingLines;       ///< --parting-lines FILE (default: OUT's name + "_parting_lines.step")
};
CLI::App* addAccessCommand(CLI::App& app, AccessCommandOptions& options);
int runAccess(const AccessCommandOptions& options);

}  // namespace sv::cli
