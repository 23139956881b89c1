/// \file cmd_volume.cpp
/// `shadowvol volume MODEL.step --light SPEC [--light SPEC ...] -o OUT.step [--tol T]
/// [--report R.json] [--with-model] [--threads N] [--scene FILE]`: the shadow surfaces of
/// every light (sections 3 and 4 of the paper). Each contour of sv::modelContours, oriented out
/// of the shadow, is cast by sv::castContour into one face on a ruled B-spline surface of
/// degree 1 in V (V = 0 the contour, V growing away from the light); one compound per light in
/// the order given, XCAF names telling light, kind, occlusion count and source.
#include <optional>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.h"
#include "occ_bridge/step_writer.h"
#include "output_files.h"
#include "occ_bridge/shadow_volume_file.h"
#include "shadowvol/shadow_volumes.h"

namespace sv::cli {
namespace {

/// The clip box must contain the model's box up to this fraction of its diagonal.
constexpr double kClipContainsRel = 1e-9;

/// --clip-box X0,Y0,Z0,X1,Y1,Z1 (empty: none). False after reporting a malformed box.
bool parseClipBox(const std::string& text, std::optional<Box>& clip) {
  if (text.empty()) return true;
  const auto comma = text.find(',', text.find(',', text.find(',') + 1) + 1);
  glm::dvec3 lo, hi;
  std::string error;
  if (comma == std::string::npos || !parseVector3(text.substr(0, comma), lo, error) || !parseVector3(text.substr(comma + 1), hi, error)) {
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

/// The report's entry of one shadow surface (face_index: 1-based, in the order written).
nlohmann::json surfaceJson(const ShadowVolume& v, const Contour& c, const Model& model, int faceIndex) {
  nlohmann::json j = {{"face_index", faceIndex},
                      {"name", occ::shadowVolumeName(v, model)},
                      {"kind", toString(v.kind)},
                      {"occlusion_count", v.occlusion},
                      {"source_face", model.faces[v.sourceFace].sourceIndex + 1},
                      {"against_face_normal", c.againstFaceNormal},
                      {"contour_degree", c.xyz.degree},
                      {"contour_poles", c.xyz.poleCount()},
                      {"contour_length", c.length}};
  if (v.part >= 0) j["clip_part"] = v.part + 1;
  const glm::dvec3 p0 = v.surface.eval(v.surface.u0(), v.surface.v0());
  const glm::dvec3 p1 = v.surface.eval(v.surface.u1(), v.surface.v0());
  j["contour_start"] = {p0.x, p0.y, p0.z};
  j["contour_end"] = {p1.x, p1.y, p1.z};
  if (v.sourceEdge >= 0) {
    j["source_edge"] = v.sourceEdge + 1;
    j["edge_interval"] = {c.ta, c.tb};
  }
  if (v.otherFace >= 0) j["other_face"] = model.faces[v.otherFace].sourceIndex + 1;
  if (v.kind == ContourKind::Silhouette) {
    j["max_residual"] = c.maxResidual;
    j["max_distance"] = c.maxDistance;
  }
  return j;
}

/// The report's "lights": per light its contour statistics, surfaces and loops (the loops'
/// members are the surfaces' face indices).
nlohmann::json volumeLightsJson(const ContourJob& job, const ShadowVolumeSet& set) {
  const Model& model = job.read.model;
  nlohmann::json lightsJson = nlohmann::json::array();
  int faceIndex = 0;
  size_t next = 0;  // set.surfaces are light by light
  for (size_t li = 0; li < job.runs.size(); ++li) {
    const LightRun& run = job.runs[li];
    nlohmann::json surfaces = nlohmann::json::array();
    std::vector<std::vector<int>> facesOfContour(run.result.contours.size());
    for (; next < set.surfaces.size() && set.surfaces[next].light == static_cast<int>(li); ++next) {
      const ShadowVolume& v = set.surfaces[next];
      facesOfContour[v.contour].push_back(++faceIndex);
      surfaces.push_back(surfaceJson(v, run.result.contours[v.contour], model, faceIndex));
    }
    nlohmann::json loops = nlohmann::json::array();
    int open = 0;
    for (const ContourLoop& L : run.result.loops) {
      nlohmann::json members = nlohmann::json::array(), ends = nlohmann::json::array();
      for (int k : L.contours)
        for (int f : facesOfContour[k]) members.push_back(f);
      for (const auto& p : L.openEnds) ends.push_back({p.x, p.y, p.z});
      if (!L.closed) ++open;
      loops.push_back({{"surfaces", members}, {"closed", L.closed}, {"max_gap", L.maxGap}, {"open_ends", ends}, {"why", L.why}});
    }
    nlohmann::json lj = contourStatsJson(run, model);
    lj["spec"] = run.spec.text;
    lj["surfaces"] = surfaces;
    lj["loops"] = loops;
    lj["open_loops"] = open;
    lightsJson.push_back(lj);
  }
  return lightsJson;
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

int runVolume(const VolumeOptions& vo) {
  const SilhouettesOptions& options = vo.contour;
  if (const int code = checkOutputFiles({{"-o", options.output, {OutputFormat::Step}}, {"--report", options.report, {}}},
                                        {options.model, options.scene});
      code != kExitOk)
    return code;
  // --clip-box: six numbers, lo < hi, checked before reading; containing the model, after.
  std::optional<Box> clip;
  if (!parseClipBox(vo.clipBox, clip)) return kExitUsage;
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
  ContourJob job;
  if (const int code = runContourJob(options, {options.output, options.report}, job, checkClip); code != kExitOk) return code;
  const Model& model = job.read.model;
  const double length = castLength(model.box);

  // Cast every contour (sv::castShadowVolumes); the surfaces are numbered in the order they are
  // written, which is the order TopExp_Explorer meets them in OUT.step (compound by compound).
  auto t0 = std::chrono::steady_clock::now();
  ShadowVolumeSet set;
  std::vector<Light> lights;
  std::vector<std::string> specs;
  std::vector<const LightContours*> contours;
  for (const LightRun& run : job.runs) {
    lights.push_back(run.spec.light);
    specs.push_back(run.spec.text);
    contours.push_back(&run.result);
  }
  castShadowVolumes(model, lights, contours, length, clip, nullptr, set);
  const std::vector<occ::SurfaceGroup> groups = occ::shadowVolumeGroups(set, model, specs);
  const nlohmann::json lightsJson = volumeLightsJson(job, set);
  std::vector<std::string> castProblems;
  for (const CastProblem& p : set.problems) {
    const ShadowVolume v = shadowVolumeOf(job.runs[p.light].result.contours[p.contour], p.light, p.contour, p.part);  // to name it
    castProblems.push_back(options.model + ": light " + std::to_string(p.light + 1) + ": " + occ::shadowVolumeName(v, model) + ": " + p.message);
  }
  const size_t surfaceCount = set.surfaces.size();
  const double castMs = msSince(t0);

  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  t0 = std::chrono::steady_clock::now();
  const occ::WriteResult written =
      occ::writeSurfacesStep(options.output, groups, vo.withModel ? options.model : std::string());
  if (!written.ok()) {
    reportError(written.message);
    return kExitOutput;
  }
  const double writeMs = msSince(t0);
  const int code = castProblems.empty() ? partialCode(job) : kExitPartial;
  if (!options.report.empty()) {
    nlohmann::json report = reportHead(job, options);
    if (clip) report["clip_box"] = {clip->lo.x, clip->lo.y, clip->lo.z, clip->hi.x, clip->hi.y, clip->hi.z};
    else report["ruling_length"] = length;
    report["with_model"] = vo.withModel;
    report["cast_problems"] = castProblems;
    report["lights"] = lightsJson;
    report["timing_ms"] = {{"read", job.readMs}, {"contours", job.solveMs}, {"cast", castMs}, {"write", writeMs}};
    if (const int failed = writeReport(options, report, code); failed != kExitOk) return failed;
  }
  reportWritten(options, job, options.output,
                counted(surfaceCount, "shadow surface") + " of " + counted(groups.size(), "light") +
                    (vo.withModel ? " and the model" : ""));
  if (!options.report.empty()) reportWritten(options, job, options.report, std::string("report, status ") + statusOf(code));
  reportPartial(job, options);
  for (const std::string& p : castProblems) reportError(p);
  return code;
}

}  // namespace sv::cli
