/// \file cmd_volume.cpp
/// `shadowvol volume MODEL.step --light SPEC [--light SPEC ...] -o OUT.step [--tol T]
/// [--report R.json] [--with-model] [--threads N] [--scene FILE]`: the shadow surfaces of
/// every light (sections 3 and 4 of the paper). Each contour of sv::modelContours, oriented out
/// of the shadow, is cast by sv::castContour into one face on a ruled B-spline surface of
/// degree 1 in V (V = 0 the contour, V growing away from the light); one compound per light in
/// the order given, XCAF names telling light, kind, occlusion count and source.
#include <optional>
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.h"
#include "command_runs.h"
#include "report_json.h"
#include "occ_bridge/step_writer.h"
#include "output_files.h"
#include "occ_bridge/shadow_volume_file.h"
#include "shadowvol/shadow_volumes.h"

namespace sv::cli {
namespace {

/// The clip box must contain the model's box up to this fraction of its diagonal.
constexpr double kClipContainsRel = 1e-9;

/// --clip-box X0,Y0,Z0,X1,Y1,Z1 (empty: none), or its numbers as `value`. False after reporting
/// a malformed box.
bool parseClipBox(const std::string& text, const std::optional<std::array<double, 6>>& value, std::optional<Box>& clip) {
  if (text.empty() && !value) return true;
  glm::dvec3 lo, hi;
  std::string error;
  if (value) {
    lo = {(*value)[0], (*value)[1], (*value)[2]};
    hi = {(*value)[3], (*value)[4], (*value)[5]};
    if (!std::all_of(value->begin(), value->end(), [](double x) { return std::isfinite(x); })) {
      reportError("--clip-box '" + text + "': the numbers must be finite");
      return false;
    }
  } else if (const auto comma = text.find(',', text.find(',', text.find(',') + 1) + 1);
             comma == std::string::npos || !parseVector3(text.substr(0, comma), lo, error) ||
             !parseVector3(text.substr(comma + 1), hi, error)) {
    reportError("--clip-box '" + text + "': " + (error.empty() ? "expected six numbers X0,Y0,Z0,X1,Y1,Z1" : error));
    return false;
  }
  if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) {
    reportError("--clip-box '" + text + "': each minimum must be below its maximum");
    return false;
  }
  clip = Box{lo, hi};
  return true;
}

}  // namespace

CLI::App* addVolumeCommand(CLI::App& app, VolumeOptions& options) {
  CLI::App* cmd = app.add_subcommand("volume", "Shadow volumes: every contour of every light cast into an oriented ruled surface");
  addContourOptions(*cmd, options.contour, "Output STEP file: one compound of shadow surfaces per light");
  cmd->add_flag("--with-model", options.withModel, "Also write the model itself, after the lights' compounds");
  cmd->add_option("--clip-box", options.clipBox,
                  "X0,Y0,Z0,X1,Y1,Z1: end every ruling exactly where it leaves this box (which must contain the model)");
  return cmd;
}

int computeVolume(const VolumeOptions& vo, VolumeRun& run) {
  const SilhouettesOptions& options = vo.contour;
  // --clip-box: six numbers, lo < hi, checked before reading; containing the model, after.
  if (!parseClipBox(vo.clipBox, vo.clipBoxValue, run.clip)) return kExitUsage;
  const std::optional<Box>& clip = run.clip;
  auto checkClip = [&](const Model& m) {
    if (clip && !(clip->contains(m.box.lo, kClipContainsRel * m.box.diagonal()) &&
                  clip->contains(m.box.hi, kClipContainsRel * m.box.diagonal()))) {
      reportError("--clip-box '" + vo.clipBox + "': must contain the model's bounding box [" + formatNumber(m.box.lo.x) + ", " +
                  formatNumber(m.box.lo.y) + ", " + formatNumber(m.box.lo.z) + "] .. [" + formatNumber(m.box.hi.x) + ", " +
                  formatNumber(m.box.hi.y) + ", " + formatNumber(m.box.hi.z) + "]");
      return static_cast<int>(kExitUsage);
    }
    return static_cast<int>(kExitOk);
  };
  ContourJob& job = run.job;
  if (const int code = runContourJob(options, {options.output, options.report}, job, checkClip); code != kExitOk) return code;
  const Model& model = job.read.model;
  run.length = castLength(model.box);

  // Cast every contour (sv::castShadowVolumes); the surfaces are numbered in the order they are
  // written, which is the order TopExp_Explorer meets them in OUT.step (compound by compound).
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Light> lights;
  std::vector<std::string> specs;
  std::vector<const LightContours*> contours;
  for (const LightRun& r : job.runs) {
    lights.push_back(r.spec.light);
    specs.push_back(r.spec.text);
    contours.push_back(&r.result);
  }
  castShadowVolumes(model, lights, contours, run.length, clip, nullptr, run.set);
  run.groups = occ::shadowVolumeGroups(run.set, model, specs);
  for (const CastProblem& p : run.set.problems) {
    const ShadowVolume v = shadowVolumeOf(job.runs[p.light].result.contours[p.contour], p.light, p.contour, p.part);  // to name it
    run.castProblems.push_back(options.model + ": light " + std::to_string(p.light + 1) + ": " + occ::shadowVolumeName(v, model) + ": " + p.message);
  }
  run.castMs = msSince(t0);
  return kExitOk;
}

int runVolume(const VolumeOptions& vo) {
  const SilhouettesOptions& options = vo.contour;
  if (const int code = checkOutputFiles({{"-o", options.output, {OutputFormat::Step}}, {"--report", options.report, {}}},
                                        {options.model, options.scene});
      code != kExitOk)
    return code;
  VolumeRun run;
  if (const int code = computeVolume(vo, run); code != kExitOk) return code;
  const ContourJob& job = run.job;

  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  const auto t0 = std::chrono::steady_clock::now();
  const occ::WriteResult written =
      occ::writeSurfacesStep(options.output, run.groups, vo.withModel ? options.model : std::string());
  if (!written.ok()) {
    reportError(written.message);
    return kExitOutput;
  }
  const double writeMs = msSince(t0);
  const int code = run.code();
  if (!options.report.empty()) {
    nlohmann::json report = volumeReport(run, vo, writeMs);
    if (const int failed = writeReport(options, report, code); failed != kExitOk) return failed;
  }
  reportWritten(options, job, options.output,
                counted(run.set.surfaces.size(), "shadow surface") + " of " + counted(run.groups.size(), "light") +
                    (vo.withModel ? " and the model" : ""));
  if (!options.report.empty()) reportWritten(options, job, options.report, std::string("report, status ") + statusOf(code));
  reportPartial(job, options);
  for (const std::string& p : run.castProblems) reportError(p);
  return code;
}

}  // namespace sv::cli
