/// \file shared_step_dir.h
/// The folder of real STEP parts the tests and benchmarks read: one setting, the environment
/// variable SV_SHARED_STEP_DIR read at run time, else the build's default
/// (SV_SHARED_STEP_DIR_DEFAULT, the CMake cache variable SV_SHARED_STEP_DIR:
/// ../shared/data/step beside the source tree). A clone without it skips those tests with a
/// message naming the folder (SV_SKIP_WITHOUT_SHARED_STEP).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#ifndef SV_SHARED_STEP_DIR_DEFAULT
#error "SV_SHARED_STEP_DIR_DEFAULT must be defined by the build (the CMake variable SV_SHARED_STEP_DIR)"
#endif

namespace sv::test {

/// $SV_SHARED_STEP_DIR when set and not empty, else the build's default folder.
inline std::string sharedStepDir() {
  const char* env = std::getenv("SV_SHARED_STEP_DIR");
  return env && *env ? std::string(env) : std::string(SV_SHARED_STEP_DIR_DEFAULT);
}

/// The file `name` of the real-part folder (whether it exists or not).
inline std::string sharedStepFile(const std::string& name) { return sharedStepDir() + "/" + name; }

/// The STEP files (.step, .stp, either case) of the real-part folder, sorted; none when it is
/// absent or unreadable.
inline std::vector<std::string> sharedStepFiles() {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  fs::directory_iterator it(sharedStepDir(), ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string ext = it->path().extension().string();
    if (ext == ".step" || ext == ".stp" || ext == ".STEP" || ext == ".STP") out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Why the real-part tests cannot run ("" when the folder holds STEP files): the folder is
/// absent or holds none, named with the setting that moves it.
inline std::string sharedStepMissing() {
  if (!sharedStepFiles().empty()) return {};
  const std::string dir = sharedStepDir();
  std::error_code ec;
  const char* what = std::filesystem::is_directory(dir, ec) ? " holds no STEP file" : " is absent";
  return "SKIPPED: real STEP folder " + dir + what + " (set SV_SHARED_STEP_DIR to the folder of real parts)";
}

/// Why the real part `name` cannot be read ("" when it is there).
inline std::string sharedStepFileMissing(const std::string& name) {
  const std::string folder = sharedStepMissing();
  if (!folder.empty()) return folder;
  std::error_code ec;
  if (std::filesystem::is_regular_file(sharedStepFile(name), ec)) return {};
  return "SKIPPED: " + sharedStepFile(name) + " is absent (set SV_SHARED_STEP_DIR to the folder of real parts)";
}

}  // namespace sv::test

/// In a GoogleTest body or SetUp: skip, naming the folder, when the real parts are not there.
#define SV_SKIP_WITHOUT_SHARED_STEP()                                                    \
  if (const std::string sv_missing_ = ::sv::test::sharedStepMissing(); !sv_missing_.empty()) \
  GTEST_SKIP() << sv_missing_
/// The same for one real part `name`.
#define SV_SKIP_WITHOUT_SHARED_STEP_FILE(name)                                                        \
  if (const std::string sv_missing_ = ::sv::test::sharedStepFileMissing(name); !sv_missing_.empty()) \
  GTEST_SKIP() << sv_missing_
