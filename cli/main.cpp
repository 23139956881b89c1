/// \file main.cpp
/// The `shadowvol` command: sv::cli::run (run.cpp, where the exit codes are listed) on argv;
/// `shadowvol batch ...` is the Python entry point shadowvol-batch (python/shadowvol/batch.py,
/// docs/batch.md), run in place of this process with the same arguments.
/// The process's own concerns live here and only here: SIGINT cancels the run's token (the
/// command stops at its next check, also while OpenCASCADE reads, and says "interrupted"); a
/// second SIGINT ends the process at once; a run that left OpenCASCADE reading on its thread
/// (Ctrl-C or --timeout while reading) ends the process without static destructors.
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"

namespace {

/// exec shadowvol-batch: beside this executable (an install), else the build tree's (when the
/// build has the Python module), else on PATH. Returns only when none can be run (exit 2).
int forwardBatch(int argc, char** argv) {
  std::vector<std::string> candidates;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back((self.parent_path() / "shadowvol-batch").string());
#ifdef SV_BATCH_BUILD_SCRIPT
  candidates.emplace_back(SV_BATCH_BUILD_SCRIPT);
#endif
  std::string name = "shadowvol-batch";
  std::vector<char*> args{name.data()};
  args.insert(args.end(), argv + 2, argv + argc);
  args.push_back(nullptr);
  for (const std::string& c : candidates)
    if (::access(c.c_str(), X_OK) == 0) ::execv(c.c_str(), args.data());
  ::execvp(name.c_str(), args.data());
  std::cerr << "shadowvol: batch: cannot run shadowvol-batch (beside " << self.parent_path().string()
            << ", or on PATH): " << std::strerror(errno) << " (it comes with the Python module: python3-dev, pybind11-dev)\n";
  return sv::cli::kExitUsage;
}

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
  if (argc >= 2 && std::string(argv[1]) == "batch") return forwardBatch(argc, argv);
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
