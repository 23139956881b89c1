/// \file report_json.cpp
#include "report_json.h"

#include <string>
#include <vector>

#include "occ_bridge/shadow_volume_file.h"

namespace sv::cli {
namespace {

/// One light of the `silhouettes` report: statistics and every curve.
nlohmann::json lightReport(const LightRun& run, const Model& model, double diagonal) {
  nlohmann::json curves = nlohmann::json::array();
  for (size_t i = 0; i < run.result.interior.faces.size(); ++i) {
    const FaceSilhouettes& f = run.result.interior.faces[i];
    const int sourceFace = model.faces[i].sourceIndex + 1;  // 1-based, as in the file
    for (size_t k = 0; k < f.curves.size(); ++k) {
      const SilhouetteCurve& c = f.curves[k];
      curves.push_back({{"kind", "silhouette"},
                        {"name", "face " + std::to_string(sourceFace) + " silhouette " + std::to_string(k + 1)},
                        {"source_face", sourceFace},
                        {"source_type", toString(model.faces[i].originalType)},
                        {"degree", c.xyz.degree},
                        {"poles", c.xyz.poleCount()},
                        {"closed", c.closed},
                        {"start", c.closed ? "closed" : toString(c.startEnd)},
                        {"end", c.closed ? "closed" : toString(c.endEnd)},
                        {"max_residual", c.maxResidual},
                        {"max_distance", c.maxDistance},
                        {"max_distance_rel", diagonal > 0 ? c.maxDistance / diagonal : 0.0},
                        {"length", c.length}});
    }
  }
  int k = 0;
  for (const Contour& c : run.result.contours) {
    if (c.kind == ContourKind::Silhouette) continue;
    nlohmann::json j = {{"kind", toString(c.kind)},
                        {"name", edgeContourName(c, ++k)},
                        {"source_edge", c.sourceEdge + 1},
                        {"source_face", model.faces[c.sourceFace].sourceIndex + 1},
                        {"edge_interval", {c.ta, c.tb}},
                        {"occlusion_count", c.occlusion},
                        {"degree", c.xyz.degree},
                        {"poles", c.xyz.poleCount()},
                        {"length", c.length}};
    if (c.otherFace >= 0) j["other_face"] = model.faces[c.otherFace].sourceIndex + 1;
    curves.push_back(j);
  }
  nlohmann::json r = contourStatsJson(run, model);
  r["spec"] = run.spec.text;
  r["curves"] = curves;
  return r;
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

/// The report's camera, counts and stage times.
void fillRenderReport(nlohmann::json& report, const render::Camera& cam, const render::RenderStats& stats,
                      const std::vector<std::string>& problems, const ContourJob& job, double castMs, double renderMs) {
  report["camera"] = {{"eye", {cam.eye.x, cam.eye.y, cam.eye.z}},
                      {"target", {cam.target.x, cam.target.y, cam.target.z}},
                      {"up", {cam.up.x, cam.up.y, cam.up.z}},
                      {"fov", cam.fovDeg},
                      {"size", {cam.width, cam.height}}};
  report["stats"] = {{"faces_drawn", stats.facesDrawn},
                     {"model_triangles", stats.modelTriangles},
                     {"shadow_surfaces", stats.shadowSurfaces},
                     {"shadow_surfaces_culled", stats.shadowSurfacesCulled},
                     {"shadow_triangles", stats.shadowTriangles},
                     {"lights_skipped", stats.lightsSkipped},
                     {"eye_counts", stats.eyeCounts},
                     {"fragments_refined", stats.fragmentsRefined},
                     {"samples_per_pixel", stats.samplesPerPixel},
                     {"pixels_resampled", stats.pixelsResampled}};
  report["problems"] = problems;
  report["timing_ms"] = {{"read", job.readMs},     {"contours", job.solveMs},       {"cast", castMs},
                         {"render", renderMs},     {"tessellate", stats.tessellateMs}, {"raster", stats.rasterMs},
                         {"shadows", stats.shadowMs}, {"shade", stats.shadeMs}};
}

}  // namespace

void stampReport(nlohmann::json& report, int exitCode) {
  report["status"] = statusOf(exitCode);
  report["exit_code"] = exitCode;
}

nlohmann::json silhouettesReport(const ContourJob& job, const SilhouettesOptions& options, double writeMs) {
  const Model& model = job.read.model;
  nlohmann::json lightsJson = nlohmann::json::array();
  for (const LightRun& run : job.runs) lightsJson.push_back(lightReport(run, model, model.box.diagonal()));
  nlohmann::json report = reportHead(job, options);
  report["lights"] = lightsJson;
  report["timing_ms"] = {{"read", job.readMs}, {"solve", job.solveMs}, {"write", writeMs}};
  return report;
}

nlohmann::json volumeReport(const VolumeRun& run, const VolumeOptions& options, double writeMs) {
  const ContourJob& job = run.job;
  nlohmann::json report = reportHead(job, options.contour);
  if (run.clip) report["clip_box"] = {run.clip->lo.x, run.clip->lo.y, run.clip->lo.z, run.clip->hi.x, run.clip->hi.y, run.clip->hi.z};
  else report["ruling_length"] = run.length;
  report["with_model"] = options.withModel;
  report["cast_problems"] = run.castProblems;
  report["lights"] = volumeLightsJson(job, run.set);
  report["timing_ms"] = {{"read", job.readMs}, {"contours", job.solveMs}, {"cast", run.castMs}, {"write", writeMs}};
  return report;
}

nlohmann::json renderReport(const RenderRun& run, const SilhouettesOptions& options) {
  nlohmann::json report = reportHead(run.job, options);
  fillRenderReport(report, run.camera, run.stats, run.problems, run.job, run.castMs, run.renderMs);
  report["ground"] = run.ground;
  return report;
}

}  // namespace sv::cli
