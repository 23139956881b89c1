/// \file fuzz_step_read.cpp
/// libFuzzer target on the bridge's STEP reading: the bytes are written to a temporary file
/// and read by sv::occ::readStep. It must never crash, hang or trip a sanitizer; it must say
/// what went wrong in one line naming the file; and a model it returns must pass the solver's
/// validation (sv::modelProblems), i.e. the bridge hands over nothing the solver would reject.
/// Build with -DSV_FUZZ=ON (clang); see tests/fuzz/README.md.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "occ_bridge/step_reader.h"
#include "shadowvol/validation.h"

namespace {

void check(bool ok, const char* what, const std::string& detail) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_step_read: invariant broken: %s: %s\n", what, detail.c_str());
  std::abort();
}

const std::string& tempPath() {
  static const std::string p =
      (std::filesystem::temp_directory_path() / ("sv_fuzz_step_" + std::to_string(::getpid()) + ".step")).string();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = tempPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const sv::occ::ReadResult r = sv::occ::readStep(path);
  check(r.message.rfind(path + ": ", 0) == 0, "the message names the file", r.message);
  check(r.message.find('\n') == std::string::npos, "the message is one line", r.message);
  if (sv::occ::hasModel(r.status)) {
    check(!r.model.faces.empty(), "a model has faces", r.message);
    const auto problems = sv::modelProblems(r.model);
    check(problems.empty(), "the model passes validation", problems.empty() ? "" : problems.front());
  } else {
    check(r.model.faces.empty(), "no model, no faces", r.message);
  }
  return 0;
}
