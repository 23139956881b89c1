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
#include "occ_bridge/piece_writer.h"
#include "occ_bridge/step_writer.h"
#include "render/renderer.h"
#include "shadowvol/accessibility.h"
#include <nlohmann/json.hpp>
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

/// What `render` computes: the camera, the lights with their shadow surfaces, the image.
struct RenderRun {
  ContourJob job;
  render::Camera camera;
  std::vector<render::SceneLight> lights;
  std::vector<std::string> problems;  ///< contours that could not be cast ("light N: ...")
  bool ground = false;                ///< the ground plane was drawn
  render::RenderStats stats;
  render::Image image;
  double castMs = 0, renderMs = 0;
  /// Partial with cast problems, also with --volumes when faces were not converted.
  int code() const { return problems.empty() ? partialCode(job) : static_cast<int>(kExitPartial); }
};

/// `render` up to its outputs: camera and numbers checked, the model read, the shadow surfaces
/// cast (or read from --volumes), the image rendered. kExitOk to go on, else the exit code.
int computeRender(const RenderCommandOptions& options, RenderRun& run);

/// The shadow mask as an RGB image (every channel the mask's value), as --shadow-mask writes it.
std::vector<std::uint8_t> maskRgb(const render::Image& img);

/// The partial model and the cast problems on stderr (reportError).
void reportRenderProblems(const SilhouettesOptions& options, const RenderRun& run);

/// What `access` computes: the contours of its directions, the evaluation written (the given
/// directions, or the least undercut --search candidate), its pieces and parting lines.
struct AccessRun {
  ContourJob job;
  AccessResult result;                        ///< the evaluation written
  std::vector<occ::PieceFace> pieces;         ///< its pieces, named and coloured by class
  std::vector<std::string> pieceClasses;      ///< per piece: the class naming it (the draft class with --draft-angle)
  std::vector<occ::CurveGroup> partingLines;  ///< one compound per direction
  std::string partingPath;                    ///< --parting-lines (resolved; empty without -o)
  nlohmann::json report;                      ///< without warnings, parting_lines_file, status (finishAccessReport)
};

/// `access` up to its outputs: directions and numbers checked (the outputs too when -o is
/// given), the model read, the contours, --search, every evaluation, the report. kExitOk to go
/// on, else the exit code after reporting.
int computeAccess(const AccessCommandOptions& options, AccessRun& run);

/// The split part's name in the output: the model's file stem.
std::string accessPartName(const SilhouettesOptions& options);

/// Complete run.report with the warnings (the core's problems and warnings, then the writer's),
/// parting_lines_file and the status; returns the exit code (partial with problems or warnings).
int finishAccessReport(AccessRun& run, const std::vector<std::string>& writeWarnings, const std::string& partingPath);

/// The core's problems, the writer's warnings and the partial model on stderr (reportError).
void reportAccessProblems(const SilhouettesOptions& options, const AccessRun& run, const std::vector<std::string>& writeWarnings);

}  // namespace sv::cli
