/// \file main.cpp
/// The `shadowvol` command: dispatches to the subcommands declared in commands.h.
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
///   6  --timeout ran out while the model was still being read (nothing written; a timeout
///      during the solving gives 4, with the faces not finished reported)
/// 130  interrupted (SIGINT) before the outputs were written
/// Errors go to stderr as one line "shadowvol: <file>: <reason>".
#include <iostream>

#include "commands.h"

namespace sv::cli {

void reportError(const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "shadowvol: " << line << '\n';
}

}  // namespace sv::cli

int main(int argc, char** argv) {
  using namespace sv::cli;
  CLI::App app{"shadowvol: silhouettes and shadow volumes of trimmed B-spline models", "shadowvol"};
  app.require_subcommand(1);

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    reportError(std::string(e.what()) + " (see shadowvol --help)");
    return kExitUsage;
  }
  if (*infoCommand) return runInfo(info);
  if (*silhouettesCommand) return runSilhouettes(silhouettes);
  if (*volumeCommand) return runVolume(volume);
  if (*renderCommand) return runRender(render);
  if (*accessCommand) return runAccess(access);
  reportError("no subcommand (see shadowvol --help)");
  return kExitUsage;
}
