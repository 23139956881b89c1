/// \file main.cpp
/// The `shadowvol` command: sv::cli::run (run.cpp, where the exit codes are listed) on argv.
/// The process's own concerns live here and only here: SIGINT cancels the run's token (the
/// command stops at its next check, also while OpenCASCADE reads, and says "interrupted"); a
/// second SIGINT ends the process at once; a run that left OpenCASCADE reading on its thread
/// (Ctrl-C or --timeout while reading) ends the process without static destructors.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"

namespace {

/// The token of the one run this process makes (cancelled by the SIGINT handler).
sv::CancelToken gRunToken;

extern "C" void onSigint(int) {
  if (gRunToken.cancelRequested()) {
    static const char kMessage[] = "shadowvol: interrupted twice; stopped at once, no output written\n";
    (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    std::_Exit(sv::cli::kExitInterrupted);
  }
  gRunToken.cancel();
}

}  // namespace

int main(int argc, char** argv) {
  struct sigaction action {};
  action.sa_handler = onSigint;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sv::cli::RunContext context;
  context.cancel = &gRunToken;
  const int code = sv::cli::run(std::vector<std::string>(argv + 1, argv + argc), context);
  if (context.readingAbandoned) {
    // OpenCASCADE may still be reading on its thread: no static destructors under it.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}
