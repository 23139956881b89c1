#pragma once
/// Runs the built `shadowvol` command with stdout and stderr captured (stderr is then not a
/// terminal, so the command prints no progress), in a per-process temporary folder.
#include <sys/wait.h>
#include <unistd.h>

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

/// Outcome of `shadowvol <args>`.
inline Outcome runShadowvol(const std::string& args) {
  const std::string out = cliFolder() + "/stdout.txt", err = cliFolder() + "/stderr.txt";
  const std::string cmd = std::string("'") + SHADOWVOL_EXE + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// The DATA section of a STEP file (its header carries a time stamp).
inline std::string stepDataSection(const std::string& p) {
  const std::string s = slurp(p);
  const auto d = s.find("\nDATA;");
  return d == std::string::npos ? std::string() : s.substr(d);
}

}  // namespace sv::test
