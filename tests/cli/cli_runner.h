#pragma once
/// Runs the built `shadowvol` command with stdout and stderr captured (stderr is then not a
/// terminal, so the command prints no progress), in a per-process temporary folder.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace sv::test {

inline const std::string& cliFolder() {
  static const std::string f = [] {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / ("sv_cli_tests_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return f;
}

inline std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Outcome {
  int code = -1;
  std::string out, err;
};

/// Outcome of `shadowvol <args>` (run in the folder `dir` when given).
inline Outcome runShadowvol(const std::string& args, const std::string& dir = "") {
  const std::string out = cliFolder() + "/stdout.txt", err = cliFolder() + "/stderr.txt";
  const std::string cmd = (dir.empty() ? std::string() : "cd '" + dir + "' && ") + "'" + SHADOWVOL_EXE + "' " + args + " >'" + out +
                          "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline void writeFile(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// True once the process `pid` catches SIGINT (its handler is installed: /proc/PID/status, SigCgt).
inline bool catchesSigint(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1;
  return false;
}

/// Outcome of `shadowvol <args...>` (no shell) sent SIGINT (as Ctrl-C does) `seconds` after it
/// has installed its handler (at most 20 s of waiting for that).
inline Outcome runShadowvolInterrupted(const std::vector<std::string>& args, double seconds) {
  const std::string out = cliFolder() + "/stdout_int.txt", err = cliFolder() + "/stderr_int.txt";
  Outcome r;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    std::signal(SIGINT, SIG_DFL);
    std::vector<char*> argv{const_cast<char*>(SHADOWVOL_EXE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(SHADOWVOL_EXE, argv.data());
    ::_exit(127);
  }
  for (int k = 0; k < 2000 && !catchesSigint(pid); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// The DATA section of a STEP file (its header carries a time stamp).
inline std::string stepDataSection(const std::string& p) {
  const std::string s = slurp(p);
  const auto d = s.find("\nDATA;");
  return d == std::string::npos ? std::string() : s.substr(d);
}

}  // namespace sv::test
