/// \file output_files.cpp
/// Output formats by extension and outputs that are inputs (see output_files.h).
#include "output_files.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "commands.h"

namespace sv::cli {
namespace {

namespace fs = std::filesystem;

struct FormatInfo {
  const char* name;                     ///< as in messages
  std::vector<std::string> extensions;  ///< lower case, with the dot
};

/// The one place that maps formats to extensions.
FormatInfo formatInfo(OutputFormat f) {
  switch (f) {
    case OutputFormat::Step: return {"STEP", {".step", ".stp"}};
    case OutputFormat::Png: return {"PNG", {".png"}};
  }
  return {"?", {}};
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

std::string formatProblem(const OutputFile& out) {
  if (out.path.empty() || out.formats.empty()) return {};
  const std::string ext = lower(fs::path(out.path).extension().string());
  std::string names, extensions;
  for (OutputFormat f : out.formats) {
    const FormatInfo info = formatInfo(f);
    if (std::find(info.extensions.begin(), info.extensions.end(), ext) != info.extensions.end()) return {};
    names += (names.empty() ? "" : " or ") + std::string(info.name);
    for (const std::string& e : info.extensions) extensions += (extensions.empty() ? "" : " or ") + e;
  }
  return out.path + ": " + out.flag + " writes " + names + ": the name must end in " + extensions +
         (ext.empty() ? " (it has no extension)" : " (got '" + fs::path(out.path).extension().string() + "')");
}

std::string sameFileProblem(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (size_t i = 0; i < outputs.size(); ++i) {
    const std::string& out = outputs[i].path;
    if (out.empty()) continue;
    // equivalent() is false (with ec set) when either file is missing: a new file is no input.
    for (const std::string& in : inputs)
      if (!in.empty() && fs::equivalent(out, in, ec))
        return out + ": " + outputs[i].flag + " is the input " + in + "; give another output file";
    for (size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() &&
          (fs::equivalent(out, outputs[j].path, ec) || fs::absolute(out).lexically_normal() == fs::absolute(outputs[j].path).lexically_normal()))
        return out + ": two outputs name the same file (" + outputs[j].flag + " and " + outputs[i].flag + ")";
  }
  return {};
}

int checkOutputFiles(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs) {
  for (const OutputFile& out : outputs)
    if (const std::string problem = formatProblem(out); !problem.empty()) {
      reportError(problem);
      return kExitUsage;
    }
  if (const std::string problem = sameFileProblem(outputs, inputs); !problem.empty()) {
    reportError(problem);
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace sv::cli
