#pragma once
/// \file command_runs.h
/// The typed runs of the contour commands: what `shadowvol silhouettes` and `shadowvol volume`
/// compute, as values, before any file is written. The commands write these results to their
/// files; the Python module (python/) returns them as objects — both from the same calls, with
/// the same checks, messages (reportError, to the caller's ErrorSinkScope) and exit codes.
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "occ_bridge/step_writer.h"
#include "shadowvol/shadow_volumes.h"

namespace sv::cli {

/// `silhouettes` up to its outputs: check the arguments, read the model, solve every light.
/// kExitOk to go on (job filled), else the exit code after reporting (nothing to write).
int computeSilhouettes(const SilhouettesOptions& options, ContourJob& job);

/// The name of the k-th (1-based) edge contour of a light: "edge E KIND k" (E 1-based).
std::string edgeContourName(const Contour& c, int k);

/// The curve groups `silhouettes` writes: one per light "light N SPEC", its interior
/// silhouettes "face F silhouette K" then its edge contours "edge E KIND K".
std::vector<occ::CurveGroup> silhouetteCurveGroups(const ContourJob& job);

/// What `volume` computes: the contours, the clip box, the cast surfaces and their groups.
struct VolumeRun {
  ContourJob job;
  std::optional<Box> clip;                  ///< --clip-box (none: rulings of `length`)
  double length = 0;                        ///< the ruling length without a clip box (castLength)
  ShadowVolumeSet set;                      ///< every light's surfaces (light by light)
  std::vector<occ::SurfaceGroup> groups;    ///< one compound per light, as written
  std::vector<std::string> castProblems;    ///< one line per contour that could not be cast
  double castMs = 0;
  /// The exit code of the outputs: partial with cast problems or partialCode(job).
  int code() const { return castProblems.empty() ? partialCode(job) : static_cast<int>(kExitPartial); }
};

/// `volume` up to its outputs: the clip box checked, the contours (computeSilhouettes' steps)
/// and their casting. kExitOk to go on, else the exit code after reporting.
int computeVolume(const VolumeOptions& options, VolumeRun& run);

}  // namespace sv::cli
