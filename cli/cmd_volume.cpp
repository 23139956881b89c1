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
#include "shadowvol/casting.h"

namespace sv::cli {
namespace {

/// The clip box must contain the model's box up to this fraction of its diagonal.
constexpr double kClipContainsRel = 1e-9;

std::string surfaceName(int light, const Contour& c, const Model& model) {
  std::string s = "light " + std::to_string(light) + " " + toString(c.kind) + " count " + std::to_string(c.occlusion);
  s += " face " + std::to_string(model.faces[c.sourceFace].sourceIndex + 1);
  if (c.sourceEdge >= 0) s += " edge " + std::to_string(c.sourceEdge + 1);
  return s;
}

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

  // Cast every contour; the surfaces are numbered in the order they are written, which is the
  // order TopExp_Explorer meets them in OUT.step (compound by compound).
  auto t0 = std::chrono::steady_clock::now();
  std::vector<occ::SurfaceGroup> groups;
  nlohmann::json lightsJson = nlohmann::json::array();
  std::vector<std::string> castProblems;
  int faceIndex = 0;
  for (size_t li = 0; li < job.runs.size(); ++li) {
    const LightRun& run = job.runs[li];
    occ::SurfaceGroup g;
    g.name = "light " + std::to_string(li + 1) + " " + run.spec.text;
    nlohmann::json surfaces = nlohmann::json::array();
    std::vector<std::vector<int>> facesOfContour(run.result.contours.size());
    for (size_t k = 0; k < run.result.contours.size(); ++k) {
      const Contour& c = run.result.contours[k];
      const std::vector<CastResult> casts =
          clip ? castContourClipped(c.xyz, run.spec.light, *clip) : std::vector<CastResult>{castContour(c.xyz, run.spec.light, length)};
      for (size_t part = 0; part < casts.size(); ++part) {
        const CastResult& cast = casts[part];
        std::string name = surfaceName(static_cast<int>(li) + 1, c, model);
        if (casts.size() > 1) name += " part " + std::to_string(part + 1);
        if (!cast.ok) {
          castProblems.push_back(options.model + ": light " + std::to_string(li + 1) + ": " + name + ": " + cast.message);
          continue;
        }
        // No per-face colour: OCCT 7.6 writes XCAF colours in an order that follows shape
        // addresses, which would make the file depend on the thread count; the kind is in the name.
        g.items.push_back({name, cast.surface, std::nullopt, false});
        facesOfContour[k].push_back(++faceIndex);
        nlohmann::json j = {{"face_index", faceIndex},
                            {"name", name},
                            {"kind", toString(c.kind)},
                            {"occlusion_count", c.occlusion},
                            {"source_face", model.faces[c.sourceFace].sourceIndex + 1},
                            {"against_face_normal", c.againstFaceNormal},
                            {"contour_degree", c.xyz.degree},
                            {"contour_poles", c.xyz.poleCount()},
                            {"contour_length", c.length}};
        if (casts.size() > 1) j["clip_part"] = static_cast<int>(part) + 1;
        const glm::dvec3 p0 = cast.surface.eval(cast.surface.u0(), cast.surface.v0());
        const glm::dvec3 p1 = cast.surface.eval(cast.surface.u1(), cast.surface.v0());
        j["contour_start"] = {p0.x, p0.y, p0.z};
        j["contour_end"] = {p1.x, p1.y, p1.z};
        if (c.sourceEdge >= 0) {
          j["source_edge"] = c.sourceEdge + 1;
          j["edge_interval"] = {c.ta, c.tb};
        }
        if (c.otherFace >= 0) j["other_face"] = model.faces[c.otherFace].sourceIndex + 1;
        if (c.kind == ContourKind::Silhouette) {
          j["max_residual"] = c.maxResidual;
          j["max_distance"] = c.maxDistance;
        }
        surfaces.push_back(j);
      }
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
    groups.push_back(std::move(g));
  }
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
                counted(static_cast<size_t>(faceIndex), "shadow surface") + " of " + counted(groups.size(), "light") +
                    (vo.withModel ? " and the model" : ""));
  if (!options.report.empty()) reportWritten(options, job, options.report, std::string("report, status ") + statusOf(code));
  reportPartial(job, options);
  for (const std::string& p : castProblems) reportError(p);
  return code;
}

}  // namespace sv::cli
