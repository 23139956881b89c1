#pragma once
/// \file The list of sample files (STEP + scene preset) and the one call that writes them all.

#include "sv_samples/step_export.h"

#include <string>
#include <vector>

namespace sv::samples {

/// One sample: `<stem>.step` holding `objects`, and `<stem>.scene` holding `sceneText`
/// (format: samples/scene_format.md).
struct SampleFile {
  std::string stem;
  std::vector<StepObject> objects;
  std::string sceneText;
};

/// Build every sample (pawn, torus_sphere, teapot_mug, part_undercut, part_draft). Throws
/// std::runtime_error or Standard_Failure when a modelling step fails.
std::vector<SampleFile> buildSampleSet();

/// Outcome of writeSampleSet().
struct WriteResult {
  bool ok = false;
  std::string message;             ///< what failed, naming the sample; empty on success
  std::vector<std::string> files;  ///< paths written, in order
};

/// Build every sample and write `<outDir>/<stem>.step` and `<outDir>/<stem>.scene`. The folder
/// must exist. Never throws: every failure (OCCT's included) comes back in the result.
WriteResult writeSampleSet(const std::string& outDir);

}  // namespace sv::samples
