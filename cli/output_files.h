#pragma once
/// \file output_files.h
/// Checks on the files a command is told to write, made before anything is read or computed:
/// the format each output flag writes, chosen by the file's extension (anything else is a usage
/// error, never a file of another format under a misleading name), and no output that is one of
/// the inputs (the same file after resolving links: writing it would destroy the input).
#include <string>
#include <vector>

namespace sv::cli {

/// The formats an output can have. Each has its extensions in output_files.cpp
/// (formatExtensions): a new format (e.g. the meshes .glb/.gltf/.stl/.obj) is one entry there.
enum class OutputFormat { Step, Png };

/// One output of a command: the flag that names it ("-o", "--shadow-mask", ...), its path
/// (empty = not asked for), and the formats it can be written in (empty = any name, e.g. the
/// JSON report).
struct OutputFile {
  std::string flag;
  std::string path;
  std::vector<OutputFormat> formats;
};

/// Empty when `path` names one of `formats` by its extension (case-insensitive), else the
/// one-line reason: "<path>: -o writes STEP: the name must end in .step or .stp (got '.stl')".
std::string formatProblem(const OutputFile& out);

/// Empty when no output is one of `inputs` (std::filesystem::equivalent: the same file through
/// symbolic or hard links, "..", another spelling) and no two outputs are the same file; else
/// the one-line reason naming the output.
std::string sameFileProblem(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs);

/// Both checks above; reports the first problem (reportError) and returns kExitUsage, or
/// kExitOk when every output is fine.
int checkOutputFiles(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs);

}  // namespace sv::cli
