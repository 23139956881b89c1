#pragma once
/// \file commands.h
/// Entry points of the `shadowvol` subcommands. Each subcommand lives in cmd_<name>.cpp with
/// an add<Name>Command (registers it and its options on the app) and a run<Name> (does the
/// work, returns the exit code). The cli holds no algorithm: it calls the modules and prints.
#include <CLI/CLI.hpp>

#include <string>

namespace sv::cli {

/// Exit codes of every subcommand (documented in main.cpp).
enum ExitCode : int {
  kExitOk = 0,       ///< success
  kExitUsage = 2,    ///< bad command line
  kExitInput = 3,    ///< the input file is missing, unreadable, not STEP, truncated, has no shape/faces
  kExitPartial = 4,  ///< the model was read but some faces were not converted
};

/// Print "shadowvol: <message>" as one line on stderr (line breaks in message become spaces).
void reportError(const std::string& message);

/// `shadowvol info MODEL.step [--json]`: summary of a STEP model as the project reads it.
struct InfoOptions {
  std::string model;  ///< path of the STEP file
  bool json = false;  ///< print JSON instead of text
};
CLI::App* addInfoCommand(CLI::App& app, InfoOptions& options);
int runInfo(const InfoOptions& options);

}  // namespace sv::cli
