/// \file run.cpp
/// The `shadowvol` command line as a library function (sv::cli::run): main.cpp calls it with
/// argv, the Python module (python/) with the arguments it builds from its keyword arguments,
/// so both go through the same parsing, checks, messages and exit codes.
///
/// Exit codes (every subcommand):
///   0  success
///   2  usage error (unknown subcommand or option, missing argument)
///   3  input file error: missing, unreadable, not a STEP file, truncated STEP, the transfer
///      yields no shape, or the shape has no faces
///   4  partial: the model was read but some faces could not be converted (the summary is
///      still printed; the first problem goes to stderr); `silhouettes` and `volume` also when
///      the solver could not finish a face or a contour could not be cast (outputs are written, the faces are listed in the report)
///   5  an output file could not be written (missing folder, write or rename failure); nothing
///      is left at the output path
///   6  --timeout ran out while the model was still being read (no output written; a timeout
///      during the solving gives 4, with the faces not finished reported)
/// 130  interrupted (SIGINT) before the outputs were written (no output written)
/// With --report, the report is written with 0 and 4 (beside the outputs) and with 6 and 130
/// (alone); its "status" is ok, partial, timed_out, cancelled respectively (statusOf).
/// Errors go to stderr as one line "shadowvol: <file>: <reason>" (or to the error sink).
#include <iostream>

#include "cli_common.h"
#include "cli_help.h"
#include "commands.h"

namespace sv::cli {
namespace {

/// The sink of the run() in progress on this thread (null: stderr). Per thread, set for the
/// duration of one run() by ErrorSinkScope: two runs on two threads each report to their own.
thread_local const ErrorSink* tSink = nullptr;

}  // namespace

ErrorSinkScope::ErrorSinkScope(const ErrorSink& sink) : previous_(tSink) { tSink = sink ? &sink : nullptr; }
ErrorSinkScope::~ErrorSinkScope() { tSink = previous_; }

void reportError(const std::string& message) {
  std::string line = "shadowvol: " + message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  if (tSink != nullptr)
    (*tSink)(line);
  else
    std::cerr << line + '\n' << std::flush;  // one write per line: lines of concurrent runs do not mix
}

std::string versionText() { return std::string("shadowvol ") + SV_VERSION + " (OpenCASCADE " + SV_OCCT_VERSION + ")"; }

void reportInfo(const std::string& line) {
  if (tSink == nullptr) std::cerr << "shadowvol: " + line + '\n' << std::flush;
}

int run(const std::vector<std::string>& args) {
  RunContext context;
  return run(args, context);
}

int run(const std::vector<std::string>& args, RunContext& context) {
  const ErrorSinkScope sink(context.errors);
  CLI::App app{"shadowvol: silhouettes and shadow volumes of trimmed B-spline models", "shadowvol"};
  app.require_subcommand(1);
  app.set_version_flag("--version", versionText());

  // Subcommands.
  InfoOptions info;
  CLI::App* infoCommand = addInfoCommand(app, info);
  SilhouettesOptions silhouettes;
  CLI::App* silhouettesCommand = addSilhouettesCommand(app, silhouettes);
  VolumeOptions volume;
  CLI::App* volumeCommand = addVolumeCommand(app, volume);
  RenderCommandOptions render;
  CLI::App* renderCommand = addRenderCommand(app, render);
  AccessCommandOptions access;
  CLI::App* accessCommand = addAccessCommand(app, access);

  addHelpFooters(app);
  // The command line in the reports.
  std::vector<std::string> commandLine{"shadowvol"};
  commandLine.insert(commandLine.end(), args.begin(), args.end());
  for (SilhouettesOptions* o : {&silhouettes, &volume.contour, &render.contour, &access.contour}) {
    o->commandLine = commandLine;
    o->context = &context;
    o->cancel = context.cancel;
  }

  if (const int code = preParse(app, args); code >= 0) return code;
  try {
    // CLI11 takes the arguments last first.
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    reportError(parseErrorMessage(app, args, e));
    return kExitUsage;
  }
  info.context = &context;
  if (*infoCommand) return runInfo(info);
  if (*silhouettesCommand) return runSilhouettes(silhouettes);
  if (*volumeCommand) return runVolume(volume);
  if (*renderCommand) return runRender(render);
  if (*accessCommand) return runAccess(access);
  reportError("no subcommand (see shadowvol --help)");
  return kExitUsage;
}

}  // namespace sv::cli
