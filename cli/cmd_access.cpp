/// \file cmd_access.cpp
/// `shadowvol access PART.step --dir X,Y,Z [--dir ...] -o OUT.step [--report R.json] [--mould]
/// [--search] [--tol T] [--threads N] [--face-timeout S] [--timeout S]`: accessibility of a part
/// from directions of access (the paper's conclusion): the faces split along the shadow
/// boundaries and silhouettes of the directional light along each d (sv::occ::AccessSplit),
/// every piece classified by the definition (front-facing and unoccluded), measured, coloured
/// and named in OUT.step; the silhouette loops of d reported as parting-line candidates.
///  - Several --dir: a piece is accessible when it is from one of them (a multi-axis tool).
///  - --mould: each d with −d (a two-plate mould): pieces are reachable from d, from −d, from
///    both, from neither while facing one of them (an undercut), or edge-on to both (zero draft).
///  - --search: also the principal axes and the normals of the three largest planes, each as a
///    mould pair, ranked by undercut area; the best is written.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "occ_bridge/accessibility.h"

namespace sv::cli {
namespace {

/// Directions closer than this (|d̂₁·d̂₂| above 1 − it) are the same candidate.
constexpr double kSameDirection = 1e-6;
/// Plane normals tried by --search.
constexpr int kSearchPlanes = 3;
/// The default cut-line tolerance of `access` (relative to the diagonal).
constexpr double kAccessTol = 1e-6;

const std::array<double, 3> kGreen{0.20, 0.72, 0.30}, kRed{0.85, 0.18, 0.16}, kBlue{0.20, 0.45, 0.90},
    kCyan{0.30, 0.80, 0.85}, kYellow{0.95, 0.80, 0.20}, kGrey{0.55, 0.55, 0.55};

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::string specOf(const glm::dvec3& d) {
  char b[128];
  std::snprintf(b, sizeof b, "dir:%.17g,%.17g,%.17g", d.x, d.y, d.z);
  return b;
}

/// The class of one piece. Access mode: "accessible" / "shadowed" / "back_facing" (the two
/// last are inaccessible). Mould mode (directions d, −d): "direction1", "direction2", "both",
/// "undercut", "zero_draft".
std::string pieceClass(const occ::AccessPiece& p, bool mould, size_t first) {
  if (!mould) {
    bool front = false;
    for (size_t k = 0; k < p.accessible.size(); ++k) {
      if (p.accessible[k]) return "accessible";
      front = front || p.frontFacing[k];
    }
    return front ? "shadowed" : "back_facing";
  }
  const bool a = p.accessible[first], b = p.accessible[first + 1];
  if (a && b) return "both";
  if (a) return "direction1";
  if (b) return "direction2";
  return (p.frontFacing[first] || p.frontFacing[first + 1]) ? "undercut" : "zero_draft";
}

std::array<double, 3> classColor(const std::string& c) {
  if (c == "accessible" || c == "direction1") return kGreen;
  if (c == "direction2") return kBlue;
  if (c == "both") return kCyan;
  if (c == "zero_draft") return kYellow;
  if (c == "back_facing") return kGrey;
  return kRed;  // shadowed, undercut
}

bool inaccessible(const std::string& c) { return c == "shadowed" || c == "back_facing" || c == "undercut" || c == "zero_draft"; }

/// One evaluated set of directions (the given ones, or one --search candidate pair).
struct Evaluation {
  std::vector<size_t> runs;  ///< indices into job.runs
  occ::AccessSplitResult result;
  std::unique_ptr<occ::AccessSplit> split;
  std::vector<std::string> classes;  ///< per piece
  double undercutArea = 0, accessibleArea = 0, totalArea = 0;
};

}  // namespace

CLI::App* addAccessCommand(CLI::App& app, AccessCommandOptions& options) {
  CLI::App* cmd = app.add_subcommand(
      "access", "Accessibility from directions of access: faces split into reachable and inaccessible regions");
  SilhouettesOptions& o = options.contour;
  o.tol = kAccessTol;
  cmd->add_option("model", o.model, "STEP file of the part (AP203/AP214/AP242)")->required();
  cmd->add_option("--dir", options.dirs, "X,Y,Z: direction the tool travels (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-o,--output", o.output, "Output STEP: the split part, pieces coloured and named by class, and the parting lines")
      ->required();
  cmd->add_option("--report", o.report, "JSON report: areas per face and class, parting lines, undercuts, stats");
  cmd->add_flag("--mould", options.mould, "Two-plate mould: each --dir with its opposite; classify and report undercuts");
  cmd->add_flag("--search", options.search,
                "Try the principal axes and the normals of the largest planes as mould pulls, rank by undercut area");
  cmd->add_option("--tol", o.tol, "Tolerance of contours and cut lines relative to the diagonal, in [1e-10, 1e-3] (default 1e-6)");
  cmd->add_option("--threads", o.threads, "Worker threads of the silhouette solver (default: all hardware threads)");
  cmd->add_option("--face-timeout", o.faceTimeout, "Seconds one face's silhouettes may take (default 60; 0 = no limit)");
  cmd->add_option("--timeout", o.timeout, "Seconds for the whole command (default 0 = no limit)");
  return cmd;
}

int runAccess(const AccessCommandOptions& ao) {
  SilhouettesOptions options = ao.contour;
  // Directions: checked before reading.
  std::vector<glm::dvec3> given;
  for (const std::string& text : ao.dirs) {
    glm::dvec3 d;
    std::string error;
    if (!parseVector3(text, d, error)) {
      reportError("--dir '" + text + "': " + error);
      return kExitUsage;
    }
    if (!(glm::length(d) > 0)) {
      reportError("--dir '" + text + "': zero-length direction");
      return kExitUsage;
    }
    given.push_back(glm::normalize(d));
  }
  if (given.empty() && !ao.search) {
    reportError("no direction: give --dir X,Y,Z (or --search)");
    return kExitUsage;
  }
  const bool mould = ao.mould || ao.search;
  if (mould && given.size() > 1 && !ao.search) {
    reportError("--mould takes one --dir (the pull direction; its opposite is added)");
    return kExitUsage;
  }
  // The lights: each direction (with its opposite for a mould); --search adds candidates
  // once the model is read.
  std::vector<std::vector<size_t>> sets;  // per evaluation: indices into options.lights
  auto addSet = [&](const std::vector<glm::dvec3>& ds) {
    std::vector<size_t> set;
    for (const glm::dvec3& d : ds) {
      set.push_back(options.lights.size());
      options.lights.push_back(specOf(d));
    }
    sets.push_back(set);
  };
  std::vector<glm::dvec3> candidates;
  auto addCandidate = [&](const glm::dvec3& d) {
    for (const glm::dvec3& c : candidates)
      if (std::abs(glm::dot(c, d)) > 1 - kSameDirection) return;
    candidates.push_back(d);
  };
  if (ao.search) {
    for (const glm::dvec3& d : given) addCandidate(d);
    addCandidate({0, 0, -1});
    addCandidate({0, -1, 0});
    addCandidate({-1, 0, 0});
    for (const glm::dvec3& d : candidates) addSet({d, -d});
  } else if (mould) {
    addSet({given[0], -given[0]});
  } else {
    addSet(given);
  }

  ContourJob job;
  auto afterRead = [&](const Model& model) {
    if (!ao.search) return static_cast<int>(kExitOk);
    // The normals of the largest planes (area of the untrimmed plane patch: a ranking only).
    std::vector<std::pair<double, glm::dvec3>> planes;
    for (const Face& f : model.faces) {
      if (f.originalType != SurfaceType::Plane) continue;
      const BSplineSurface& s = f.surface;
      const double u = 0.5 * (s.u0() + s.u1()), v = 0.5 * (s.v0() + s.v1());
      glm::dvec3 n = s.normal(u, v);
      const double a = glm::length(n) * (s.u1() - s.u0()) * (s.v1() - s.v0());
      if (!(glm::length(n) > 0)) continue;
      n = glm::normalize(f.reversed ? -n : n);
      planes.push_back({a, -n});  // the tool reaching the plane travels against its normal
    }
    std::stable_sort(planes.begin(), planes.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    const size_t before = candidates.size();
    for (size_t k = 0; k < planes.size() && candidates.size() < before + kSearchPlanes; ++k) addCandidate(planes[k].second);
    for (size_t c = before; c < candidates.size(); ++c) {
      const glm::dvec3 d = candidates[c];
      std::vector<size_t> set;
      for (const glm::dvec3& e : {d, -d}) {
        set.push_back(job.lights.size());
        const LightSpecResult l = parseLightSpec(specOf(e));
        job.lights.push_back(l.spec);
      }
      sets.push_back(set);
    }
    return static_cast<int>(kExitOk);
  };
  if (const int code = runContourJob(options, {options.output, options.report}, job, afterRead); code != kExitOk) return code;
  const Model& model = job.read.model;

  // Each evaluation: its directions' contours → the bridge.
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  std::vector<Evaluation> evals(sets.size());
  for (size_t e = 0; e < sets.size(); ++e) {
    Evaluation& ev = evals[e];
    ev.runs = sets[e];
    std::vector<occ::AccessDirectionInput> inputs;
    for (size_t r : ev.runs) {
      occ::AccessDirectionInput in;
      in.direction = job.runs[r].spec.light.v;
      for (const Contour& c : job.runs[r].result.contours) {
        occ::AccessContour ac;
        ac.curve = c.xyz;
        ac.faces.push_back(model.faces[c.sourceFace].sourceIndex);
        if (c.otherFace >= 0) ac.faces.push_back(model.faces[c.otherFace].sourceIndex);
        ac.cutsItsFace = c.kind == ContourKind::Silhouette;
        if (c.sourceEdge >= 0) ac.tolerance = model.edges[c.sourceEdge].tolerance;
        in.contours.push_back(std::move(ac));
      }
      inputs.push_back(std::move(in));
    }
    occ::AccessOptions opt;
    opt.tolRel = options.tol;
    if (terminal)
      opt.progress = [&, e](const std::string& s) {
        std::fprintf(stderr, "\r\033[K%s%s", sets.size() > 1 ? ("candidate " + std::to_string(e + 1) + ": ").c_str() : "",
                     s.c_str());
      };
    ev.split = std::make_unique<occ::AccessSplit>();
    ev.result = ev.split->run(options.model, inputs, opt);
    if (terminal) std::fprintf(stderr, "\r\033[K");
    if (!ev.result.ok) {
      reportError(ev.result.message);
      return kExitInput;
    }
    for (const occ::AccessPiece& p : ev.result.pieces) {
      const std::string c = pieceClass(p, mould, 0);
      ev.classes.push_back(c);
      ev.totalArea += p.area;
      if (c == "undercut") ev.undercutArea += p.area;
      if (!inaccessible(c)) ev.accessibleArea += p.area;
    }
  }
  // The evaluation written: the given one, or the candidate with the least undercut area
  // (ties: the earlier candidate).
  size_t best = 0;
  for (size_t e = 1; e < evals.size(); ++e)
    if (evals[e].undercutArea < evals[best].undercutArea) best = e;
  Evaluation& ev = evals[best];
  const occ::AccessSplitResult& R = ev.result;

  // Parting lines: the silhouette loops of each direction.
  std::vector<occ::CurveGroup> curveGroups;
  nlohmann::json directionsJson = nlohmann::json::array();
  for (size_t k = 0; k < ev.runs.size(); ++k) {
    const LightRun& run = job.runs[ev.runs[k]];
    occ::CurveGroup g;
    g.name = "parting lines direction " + std::to_string(k + 1);
    nlohmann::json loops = nlohmann::json::array();
    for (const ContourLoop& L : run.result.loops) {
      nlohmann::json curves = nlohmann::json::array();
      double length = 0;
      for (int ci : L.contours) {
        const Contour& c = run.result.contours[ci];
        length += c.length;
        curves.push_back({{"kind", toString(c.kind)},
                          {"source_face", model.faces[c.sourceFace].sourceIndex + 1},
                          {"length", c.length},
                          {"degree", c.xyz.degree},
                          {"poles", c.xyz.poleCount()}});
        g.items.push_back({"direction " + std::to_string(k + 1) + " " + toString(c.kind), c.xyz});
      }
      loops.push_back({{"closed", L.closed}, {"length", length}, {"curves", curves}});
    }
    double front = 0, acc = 0;
    for (const occ::AccessPiece& p : R.pieces) {
      if (p.frontFacing[k]) front += p.area;
      if (p.accessible[k]) acc += p.area;
    }
    directionsJson.push_back({{"direction", vec(run.spec.light.v)},
                              {"accessible_area", acc},
                              {"front_facing_area", front},
                              {"parting_lines", loops}});
    curveGroups.push_back(std::move(g));
  }

  // Per face: areas by class, the pieces' sum against the face's own area.
  nlohmann::json faces = nlohmann::json::array(), undercutFaces = nlohmann::json::array();
  double worstSum = 0;
  std::vector<std::string> names;
  std::vector<std::array<double, 3>> colors;
  std::vector<int> pieceNo(R.faceAreas.size(), 0);
  for (size_t i = 0; i < R.pieces.size(); ++i) {
    const occ::AccessPiece& p = R.pieces[i];
    names.push_back("face " + std::to_string(p.face + 1) + " piece " + std::to_string(++pieceNo[p.face]) + " " + ev.classes[i]);
    colors.push_back(classColor(ev.classes[i]));
  }
  for (size_t f = 0; f < R.faceAreas.size(); ++f) {
    std::map<std::string, double> byClass;
    double sum = 0, accessibleArea = 0;
    nlohmann::json pieces = nlohmann::json::array();
    for (size_t i = 0; i < R.pieces.size(); ++i) {
      const occ::AccessPiece& p = R.pieces[i];
      if (p.face != static_cast<int>(f)) continue;
      sum += p.area;
      byClass[ev.classes[i]] += p.area;
      if (!inaccessible(ev.classes[i])) accessibleArea += p.area;
      pieces.push_back({{"area", p.area}, {"class", ev.classes[i]}, {"points", p.points}, {"agreeing", p.agreeing},
                        {"point", vec(p.point)}});
    }
    if (pieces.empty()) continue;
    const double area = R.faceAreas[f];
    worstSum = std::max(worstSum, area > 0 ? std::abs(sum - area) / area : 0.0);
    std::string cls = byClass.size() == 1 ? byClass.begin()->first : (mould ? "straddle" : "partial");
    nlohmann::json areas = nlohmann::json::object();
    for (const auto& [c, a] : byClass) areas[c] = a;
    faces.push_back({{"index", f + 1},
                     {"area", area},
                     {"area_uncertainty", R.faceAreaUncertainty[f]},
                     {"accessible_area", accessibleArea},
                     {"class", cls},
                     {"areas_by_class", areas},
                     {"pieces", pieces}});
    if (byClass.count("undercut")) undercutFaces.push_back({{"index", f + 1}, {"undercut_area", byClass["undercut"]}});
  }

  nlohmann::json report = reportHead(job, options);
  report["mode"] = mould ? "mould" : "access";
  report["direction"] = vec(job.runs[ev.runs[0]].spec.light.v);
  report["directions"] = directionsJson;
  report["total_area"] = ev.totalArea;
  report["accessible_area"] = ev.accessibleArea;
  report["faces"] = faces;
  report["parting_lines"] = directionsJson[0]["parting_lines"];
  report["pieces_area_max_relative_difference"] = worstSum;
  if (mould) {
    report["undercut_area"] = ev.undercutArea;
    report["undercut_faces"] = undercutFaces;
  }
  if (ao.search) {
    nlohmann::json ranked = nlohmann::json::array();
    std::vector<size_t> order(evals.size());
    for (size_t e = 0; e < order.size(); ++e) order[e] = e;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return evals[a].undercutArea < evals[b].undercutArea; });
    for (size_t e : order)
      ranked.push_back({{"direction", vec(job.runs[evals[e].runs[0]].spec.light.v)},
                        {"undercut_area", evals[e].undercutArea},
                        {"accessible_area", evals[e].accessibleArea}});
    report["search"] = ranked;
  }
  const occ::AccessStats& s = R.stats;
  report["stats"] = {{"contours_traced", s.contours},      {"cut_curves", s.cutCurves},
                     {"rays_traced", s.raysTraced},        {"rays_classified", s.raysClassified},
                     {"faces_split", s.facesSplit},        {"faces_whole", s.facesWhole},
                     {"faces_without_ray", s.facesNoRay},  {"pieces", s.pieces}, {"pieces_healed", s.piecesHealed}, {"split_attempts", s.splitAttempts}, {"faces_split_unchecked", s.facesSplitUnchecked},
                     {"pieces_with_split_votes", s.disagreeingPieces},
                     {"corner_runs_dropped", s.cornerRunsDropped},
                     {"run_ends_snapped", s.runEndsSnapped}};
  double traceMs = 0, splitMs = 0, classifyMs = 0;
  for (const Evaluation& e : evals) {
    traceMs += e.result.stats.traceMs;
    splitMs += e.result.stats.splitMs;
    classifyMs += e.result.stats.classifyMs;
  }
  report["timing_ms"] = {{"read", job.readMs}, {"contours", job.solveMs}, {"trace", traceMs}, {"split", splitMs}, {"classify", classifyMs}};

  const occ::WriteResult written = ev.split->write(options.output, model.source.empty() ? options.model : model.source, names, colors, curveGroups);
  if (!written.ok()) {
    reportError(written.message);
    return kExitOutput;
  }
  report["warnings"] = R.warnings;
  if (!options.report.empty())
    if (const int code = writeReport(options, report); code != kExitOk) return code;
  for (const std::string& w : R.warnings) reportError(options.model + ": " + w);
  return reportPartial(job, options);
}

}  // namespace sv::cli
