/// \file cmd_access.cpp
/// `shadowvol access PART.step --dir X,Y,Z [--dir ...] -o OUT.step [--report R.json] [--mould]
/// [--search] [--tol T] [--threads N] [--face-timeout S] [--timeout S]`: accessibility of a part
/// from directions of access (sv::accessibility, in each face's own (u, v)): every piece
/// classified by the definition (front-facing and unoccluded), measured, coloured and named in
/// OUT.step (sv::occ::writePiecesStep); the contours of d reported as parting-line candidates.
///  - Several --dir: a piece is accessible when it is from one of them (a multi-axis tool).
///  - --mould: each d with −d (a two-plate mould): pieces are reachable from d, from −d, from
///    both, from neither while facing one of them (an undercut), or edge-on to both (zero draft).
///  - --search: pull directions over the whole sphere ranked by estimated undercut area
///    (sv::searchPullDirections), the best few (and any --dir) evaluated exactly as mould pairs;
///    the least undercut is written.
/// Parsing, the calls and the report only: every geometric decision is the core's.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.h"
#include "command_runs.h"
#include "report_json.h"
#include "commands.h"
#include "occ_bridge/piece_writer.h"
#include "output_files.h"
#include "shadowvol/accessibility.h"
#include "shadowvol/pull_search.h"
#include "shadowvol/ray_caster.h"

namespace sv::cli {
namespace {

/// Directions closer than this (|d̂₁·d̂₂| above 1 − it) are the same candidate.
constexpr double kSameDirection = 1e-6;
/// --search: the best estimated directions evaluated exactly.
constexpr int kExactCandidates = 3;
/// --search: the estimated ranking entries written to the report.
constexpr int kReportedEstimates = 20;

const std::array<double, 3> kGreen{0.20, 0.72, 0.30}, kRed{0.85, 0.18, 0.16}, kBlue{0.20, 0.45, 0.90},
    kCyan{0.30, 0.80, 0.85}, kYellow{0.95, 0.80, 0.20}, kGrey{0.55, 0.55, 0.55};

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::string specOf(const glm::dvec3& d) {
  char b[128];
  std::snprintf(b, sizeof b, "dir:%.17g,%.17g,%.17g", d.x, d.y, d.z);
  return b;
}

/// The class of one piece over an evaluation's directions. Access mode: "accessible" (from one
/// of them), "shadowed" (facing one, reachable from none), "back_facing", "edge_on". Mould mode
/// (directions d, −d): sv::MouldClass.
std::string pieceClass(const AccessPiece& p, bool mould) {
  if (mould) return toString(mouldClass(p, 0));
  bool front = false, edgeOn = true;
  for (AccessClass c : p.classes) {
    if (c == AccessClass::Accessible) return "accessible";
    front = front || c == AccessClass::Shadowed;
    edgeOn = edgeOn && c == AccessClass::EdgeOn;
  }
  return front ? "shadowed" : edgeOn ? "edge_on" : "back_facing";
}

std::array<double, 3> classColor(const std::string& c) {
  if (c == "accessible" || c == "direction1") return kGreen;
  if (c == "direction2") return kBlue;
  if (c == "both") return kCyan;
  if (c == "zero_draft" || c == "edge_on") return kYellow;
  if (c == "back_facing") return kGrey;
  return kRed;  // shadowed, undercut
}

std::array<double, 3> draftColor(DraftClass c) {
  switch (c) {
    case DraftClass::Sufficient: return kGreen;
    case DraftClass::Insufficient: return kYellow;
    case DraftClass::Negative: return kRed;
  }
  return kGrey;
}

bool inaccessible(const std::string& c) {
  return c == "shadowed" || c == "back_facing" || c == "undercut" || c == "zero_draft" || c == "edge_on";
}

/// One evaluated set of directions (the given ones, or one --search candidate pair).
struct Evaluation {
  std::vector<size_t> runs;  ///< indices into job.runs
  AccessResult result;
  std::vector<std::string> classes;  ///< per piece
  double undercutArea = 0, accessibleArea = 0, totalArea = 0;
};

/// A --dir value: "X,Y,Z" or "dir:X,Y,Z", finite and non-zero; unit on success.
bool parseDirection(const std::string& text, glm::dvec3& d) {
  std::string error;
  if (!parseTaggedVector(text, "dir", d, error)) {
    reportError("--dir '" + text + "': " + error);
    return false;
  }
  if (!(glm::length(d) > 0)) {
    reportError("--dir '" + text + "': zero-length direction");
    return false;
  }
  d = glm::normalize(d);
  return true;
}

/// Progress of the accessibility stages on a terminal.
/// Also handed to the run's progress callback (RunContext::progress), when it has one.
ProgressFn terminalProgress(const std::string& prefix, const RunContext* context) {
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  const ProgressFn* callback = context != nullptr && context->progress ? &context->progress : nullptr;
  if (!terminal && callback == nullptr) return {};
  return [prefix, terminal, callback](const std::string& stage, int done, int total) {
    if (callback != nullptr) (*callback)(prefix + stage, done, total);
    if (!terminal) return;
    std::fprintf(stderr, "\r\033[Kshadowvol: %s%s %d/%d", prefix.c_str(), stage.c_str(), done, total);
    std::fflush(stderr);
  };
}

void clearProgress() {
  if (::isatty(STDERR_FILENO) == 1) std::fprintf(stderr, "\r\033[K");
}

/// Run the core on one evaluation and total its classes.
void evaluate(Evaluation& ev, const ContourJob& job, const SilhouettesOptions& options, bool mould, double draftAngle,
              const std::string& prefix, const CancelToken* cancel) {
  std::vector<glm::dvec3> dirs;
  std::vector<const LightContours*> contours;
  for (size_t r : ev.runs) {
    dirs.push_back(job.runs[r].spec.light.v);
    contours.push_back(&job.runs[r].result);
  }
  AccessOptions opt;
  opt.tolRel = options.tol;
  opt.threads = options.threads;
  opt.progress = terminalProgress(prefix, options.context);
  opt.draftAngleDeg = draftAngle;
  opt.cancel = cancel;
  ev.result = accessibility(job.read.model, dirs, contours, opt);
  clearProgress();
  for (const AccessPiece& p : ev.result.pieces) {
    const std::string c = pieceClass(p, mould);
    ev.classes.push_back(c);
    ev.totalArea += p.region.area;
    if (c == "undercut") ev.undercutArea += p.region.area;
    if (!inaccessible(c)) ev.accessibleArea += p.region.area;
  }
}

/// Per direction: accessible and front-facing areas, the parting-line candidates; the curve
/// groups written after the part.
nlohmann::json directionsReport(const Evaluation& ev, const ContourJob& job, std::vector<occ::CurveGroup>& groups) {
  const Model& model = job.read.model;
  nlohmann::json out = nlohmann::json::array();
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
    for (const AccessPiece& p : ev.result.pieces) {
      const AccessClass c = p.classes[k];
      if (c == AccessClass::Accessible || c == AccessClass::Shadowed) front += p.region.area;
      if (c == AccessClass::Accessible) acc += p.region.area;
    }
    out.push_back({{"direction", vec(run.spec.light.v)},
                   {"accessible_area", acc},
                   {"front_facing_area", front},
                   {"parting_lines", loops}});
    groups.push_back(std::move(g));
  }
  return out;
}

/// Per face: areas by class, the pieces, the pieces' sum against the face's own area; the
/// pieces to write (named and coloured by class).
nlohmann::json facesReport(const Evaluation& ev, const Model& model, bool mould, std::vector<occ::PieceFace>& write,
                           std::vector<std::string>& writeClasses, nlohmann::json& undercutFaces, double& worstSum) {
  const AccessResult& R = ev.result;
  std::vector<std::vector<size_t>> byFace(R.faceAreas.size());
  for (size_t i = 0; i < R.pieces.size(); ++i) byFace[R.pieces[i].face].push_back(i);
  nlohmann::json faces = nlohmann::json::array();
  worstSum = 0;
  for (size_t f = 0; f < byFace.size(); ++f) {
    std::map<std::string, double> byClass, byDraft;
    double sum = 0, accessibleArea = 0;
    nlohmann::json pieces = nlohmann::json::array();
    const int index = model.faces[f].sourceIndex + 1;
    for (size_t i : byFace[f]) {
      const AccessPiece& p = R.pieces[i];
      const std::string& c = ev.classes[i];
      sum += p.region.area;
      byClass[c] += p.region.area;
      if (!inaccessible(c)) accessibleArea += p.region.area;
      nlohmann::json pj = {{"area", p.region.area}, {"class", c}, {"point", vec(p.point)}, {"clearance_uv", p.region.clearance}};
      std::string label = c, named = c;
      std::array<double, 3> color = classColor(c);
      if (!p.draft.empty()) {
        // Draft analysis: the first direction's draft class names and colours the piece.
        const std::string dc = toString(p.draft[0]);
        pj["draft"] = dc;
        byDraft[dc] += p.region.area;
        label += " " + dc;
        named = dc;
        color = draftColor(p.draft[0]);
      }
      writeClasses.push_back(named);
      pieces.push_back(pj);
      write.push_back({p.face, p.region.loops, "face " + std::to_string(index) + " piece " + std::to_string(pieces.size()) + " " + label,
                       color});
    }
    if (pieces.empty()) continue;
    const double area = R.faceAreas[f];
    worstSum = std::max(worstSum, area > 0 ? std::abs(sum - area) / area : 0.0);
    const std::string cls = byClass.size() == 1 ? byClass.begin()->first : (mould ? "straddle" : "partial");
    nlohmann::json areas = nlohmann::json::object();
    for (const auto& [c, a] : byClass) areas[c] = a;
    nlohmann::json fj = {{"index", index},
                         {"area", area},
                         {"area_uncertainty", R.faceAreaUncertainty[f]},
                         {"accessible_area", accessibleArea},
                         {"class", cls},
                         {"areas_by_class", areas},
                         {"pieces", pieces}};
    if (!byDraft.empty()) {
      nlohmann::json d = nlohmann::json::object();
      for (const auto& [c, a] : byDraft) d[c] = a;
      fj["areas_by_draft"] = d;
    }
    faces.push_back(fj);
    if (byClass.count("undercut")) undercutFaces.push_back({{"index", index}, {"undercut_area", byClass["undercut"]}});
  }
  return faces;
}

nlohmann::json statsReport(const AccessCutStats& s) {
  return {{"contours_traced", s.contours},   {"rays_traced", s.raysTraced},     {"rays_classified", s.raysClassified},
          {"traces", s.traces},              {"silhouette_cuts", s.silhouettes}, {"faces_split", s.facesSplit},
          {"faces_whole", s.facesWhole},     {"pieces", s.pieces},              {"cuts_dangling", s.cutsDangling}};
}

/// Σ over the faces of their areas by draft class.
nlohmann::json draftTotals(const nlohmann::json& faces) {
  nlohmann::json totals = nlohmann::json::object();
  for (const auto& f : faces)
    if (f.contains("areas_by_draft"))
      for (const auto& [c, a] : f["areas_by_draft"].items()) totals[c] = totals.value(c, 0.0) + a.get<double>();
  return totals;
}

/// --search: the exact evaluations, least undercut first, and the estimated ranking.
void searchReport(const std::vector<Evaluation>& evals, const ContourJob& job, const PullSearchResult& search,
                  nlohmann::json& report) {
  nlohmann::json exact = nlohmann::json::array(), estimates = nlohmann::json::array();
  std::vector<size_t> order(evals.size());
  for (size_t e = 0; e < order.size(); ++e) order[e] = e;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return evals[a].undercutArea < evals[b].undercutArea; });
  for (size_t e : order)
    exact.push_back({{"direction", vec(job.runs[evals[e].runs[0]].spec.light.v)},
                     {"undercut_area", evals[e].undercutArea},
                     {"accessible_area", evals[e].accessibleArea}});
  for (size_t k = 0; k < search.ranked.size() && static_cast<int>(k) < kReportedEstimates; ++k)
    estimates.push_back({{"direction", vec(search.ranked[k].d)}, {"undercut_area_estimate", search.ranked[k].undercutArea}});
  report["search"] = exact;
  report["search_estimates"] = {
      {"directions_evaluated", search.ranked.size()}, {"samples", search.samples}, {"rays", search.rays}, {"best", estimates}};
}

/// The stage times over every evaluation.
nlohmann::json timingReport(const std::vector<Evaluation>& evals, const ContourJob& job, double searchMs) {
  double traceMs = 0, splitMs = 0, classifyMs = 0;
  for (const Evaluation& e : evals) {
    traceMs += e.result.stats.traceMs;
    splitMs += e.result.stats.splitMs;
    classifyMs += e.result.stats.classifyMs;
  }
  return {{"read", job.readMs}, {"contours", job.solveMs}, {"search", searchMs},
          {"trace", traceMs},   {"split", splitMs},        {"classify", classifyMs}};
}

/// Every evaluation; Ctrl-C stops them and writes nothing (false after reporting it).
bool evaluateAll(std::vector<Evaluation>& evals, const std::vector<std::vector<size_t>>& sets, const ContourJob& job,
                 const SilhouettesOptions& options, bool mould, double draftAngle) {
  for (size_t e = 0; e < sets.size() && !stopRequested(options.cancel); ++e) {
    evals[e].runs = sets[e];
    evaluate(evals[e], job, options, mould, draftAngle, sets.size() > 1 ? "candidate " + std::to_string(e + 1) + ": " : "",
             options.cancel);
  }
  return stopIfInterrupted(options) == kExitOk;
}

/// OUT.step, the parting lines and the report (all or none), the problems on stderr; the exit code.
int writeOutputs(const AccessCommandOptions& ao, AccessRun& run) {
  const SilhouettesOptions& options = ao.contour;
  const ContourJob& job = run.job;
  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  std::error_code ec;
  std::vector<std::string> writeWarnings;
  const occ::WriteResult written = occ::writePiecesStep(options.output, job.read.model, accessPartName(options), run.pieces, {},
                                                        ao.solids, &writeWarnings);
  if (!written.ok()) {
    reportError(written.message);
    return kExitOutput;
  }
  const occ::WriteResult lines = occ::writeCurvesStep(run.partingPath, run.partingLines);
  if (!lines.ok()) {
    std::filesystem::remove(options.output, ec);  // both outputs or neither
    reportError(lines.message);
    return kExitOutput;
  }
  const int code = finishAccessReport(run, writeWarnings, run.partingPath);
  if (!options.report.empty())
    if (const int failed = writeReport(options, run.report, code); failed != kExitOk) {
      std::filesystem::remove(run.partingPath, ec);
      return failed;
    }
  size_t curves = 0;
  for (const occ::CurveGroup& g : run.partingLines) curves += g.items.size();
  char share[32];
  const double total = run.report.value("total_area", 0.0), accessible = run.report.value("accessible_area", 0.0);
  std::snprintf(share, sizeof share, "%.1f%%", total > 0 ? 100 * accessible / total : 0.0);
  reportWritten(options, job, options.output,
                counted(run.pieces.size(), "piece") + " of " + counted(job.read.model.faces.size(), "face") + ", " +
                    share + " of the area accessible");
  reportWritten(options, job, run.partingPath,
                counted(curves, "parting-line curve") + " of " + counted(run.partingLines.size(), "direction"));
  if (!options.report.empty()) reportWritten(options, job, options.report, std::string("report, status ") + statusOf(code));
  reportAccessProblems(options, run, writeWarnings);
  return code;
}

/// The lights of every evaluation: the given directions (each with its opposite for a mould),
/// or with --search each candidate pair. Returns the evaluations' light index sets.
std::vector<std::vector<size_t>> addSets(const std::vector<glm::dvec3>& dirs, bool mould, SilhouettesOptions& options) {
  std::vector<std::vector<size_t>> sets;
  auto add = [&](const std::vector<glm::dvec3>& ds) {
    std::vector<size_t> set;
    for (const glm::dvec3& d : ds) {
      set.push_back(options.lights.size());
      options.lights.push_back(specOf(d));
    }
    sets.push_back(set);
  };
  if (mould)
    for (const glm::dvec3& d : dirs) add({d, -d});
  else if (!dirs.empty())
    add(dirs);
  return sets;
}

/// A direction given as numbers (the Python module): non-zero, unit on success; `text` names it.
bool checkDirection(const std::string& text, glm::dvec3& d) {
  if (!(glm::length(d) > 0) || !std::isfinite(glm::length(d))) {
    reportError("--dir '" + text + "': zero-length direction");
    return false;
  }
  d = glm::normalize(d);
  return true;
}

/// -o, --parting-lines (default: OUT's name + "_parting_lines.step") and --report: checked
/// before reading; the parting lines' path in `partingPath`.
int checkAccessOutputs(const AccessCommandOptions& ao, std::string& partingPath) {
  const SilhouettesOptions& options = ao.contour;
  partingPath = ao.partingLines;
  if (partingPath.empty()) {
    const std::filesystem::path o(options.output);
    partingPath = (o.parent_path() / (o.stem().string() + "_parting_lines.step")).string();
  }
  if (const std::string problem = outputProblem(partingPath); !problem.empty()) {
    reportError(partingPath + ": " + problem);
    return kExitOutput;
  }
  return checkOutputFiles({{"-o", options.output, {OutputFormat::Step}},
                           {"--parting-lines", partingPath, {OutputFormat::Step}},
                           {"--report", options.report, {}}},
                          {options.model});
}

/// The report of the evaluation written (evals[best]) and, with --search, of every evaluation;
/// without the write's warnings, parting_lines_file and status (finishAccessReport). Fills the
/// pieces, their classes and the parting lines of `run` too.
void accessReport(AccessRun& run, const AccessCommandOptions& ao, const SilhouettesOptions& options,
                  const std::vector<Evaluation>& evals, size_t best, const PullSearchResult& search, double searchMs) {
  const ContourJob& job = run.job;
  const Model& model = job.read.model;
  const Evaluation& ev = evals[best];
  const AccessResult& R = ev.result;
  const bool mould = ao.mould || ao.search;
  nlohmann::json undercutFaces = nlohmann::json::array();
  double worstSum = 0;
  const nlohmann::json directionsJson = directionsReport(ev, job, run.partingLines);
  const nlohmann::json faces = facesReport(ev, model, mould, run.pieces, run.pieceClasses, undercutFaces, worstSum);

  nlohmann::json& report = run.report;
  report = reportHead(job, options);
  report["mode"] = mould ? "mould" : "access";
  report["direction"] = vec(job.runs[ev.runs[0]].spec.light.v);
  report["directions"] = directionsJson;
  report["total_area"] = ev.totalArea;
  report["accessible_area"] = ev.accessibleArea;
  report["faces"] = faces;
  report["parting_lines"] = directionsJson[0]["parting_lines"];
  report["pieces_area_max_relative_difference"] = worstSum;
  if (ao.draftAngle > 0) {
    report["draft_angle"] = ao.draftAngle;
    report["areas_by_draft"] = draftTotals(faces);
  }
  if (mould) {
    report["undercut_area"] = ev.undercutArea;
    report["undercut_faces"] = undercutFaces;
  }
  if (ao.search) searchReport(evals, job, search, report);
  report["stats"] = statsReport(R.stats);
  report["timing_ms"] = timingReport(evals, job, searchMs);
}

}  // namespace

CLI::App* addAccessCommand(CLI::App& app, AccessCommandOptions& options) {
  CLI::App* cmd = app.add_subcommand(
      "access", "Accessibility from directions of access: faces split into reachable and inaccessible regions");
  SilhouettesOptions& o = options.contour;
  o.tol = kAccessTol;
  o.progressNoun = "direction";
  cmd->add_option("model", o.model, "STEP file of the part (AP203/AP214/AP242)")->required();
  cmd->add_option("--dir", options.dirs, "X,Y,Z or dir:X,Y,Z: direction the tool travels (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-o,--output", o.output, "Output STEP: the split part, pieces coloured and named by class, and the parting lines")
      ->required();
  cmd->add_option("--report", o.report, "JSON report: areas per face and class, parting lines, undercuts, stats");
  cmd->add_flag("--mould", options.mould, "Two-plate mould: each --dir with its opposite; classify and report undercuts");
  cmd->add_flag("--search", options.search,
                "Search pull directions over the whole sphere for the least undercut (mould pairs); the best is written");
  cmd->add_option("--draft-angle", options.draftAngle,
                  "Draft analysis at A degrees in (0, 90): faces also split where they make the angle A with the "
                  "direction; pieces coloured draft_ok / draft_insufficient / draft_negative");
  cmd->add_option("--parting-lines", options.partingLines,
                  "STEP file of the parting-line candidates, one compound per direction (default: OUT_parting_lines.step "
                  "beside OUT; kept out of OUT, whose edge compounds crash FreeCAD 0.20's Import.insert)");
  cmd->add_flag("--solids", options.solids,
                "Sew the pieces of each solid back into a shell (a solid when it closes); slower, the faces are loose otherwise");
  cmd->add_option("--tol", o.tol, "Tolerance of contours and cut lines relative to the diagonal, in [1e-10, 1e-3] (default 1e-6)");
  cmd->add_option("--threads", o.threads, "Worker threads of every stage (default: all hardware threads)");
  cmd->add_option("--cache", o.cache,
                  "Model cache directory: the converted model is kept there and reused while the file is unchanged "
                  "(default: $SHADOWVOL_CACHE, else none)");
  cmd->add_option("--face-timeout", o.faceTimeout, "Seconds one face's silhouettes may take (default 60; 0 = no limit)");
  cmd->add_option("--timeout", o.timeout, "Seconds for reading and the contours (default 0 = no limit)");
  addLimitAndQuietOptions(*cmd, o);
  return cmd;
}

int computeAccess(const AccessCommandOptions& ao, AccessRun& run) {
  SilhouettesOptions options = ao.contour;
  // Directions and outputs: checked before reading.
  std::vector<glm::dvec3> given;
  for (const VectorArgument& a : ao.dirValues) {
    glm::dvec3 d = a.value.value_or(glm::dvec3(0));
    if (!(a.value ? checkDirection(a.text, d) : parseDirection(a.text, d))) return kExitUsage;
    given.push_back(d);
  }
  for (const std::string& text : ao.dirValues.empty() ? ao.dirs : std::vector<std::string>{}) {
    glm::dvec3 d;
    if (!parseDirection(text, d)) return kExitUsage;
    given.push_back(d);
  }
  if (!(ao.draftAngle >= 0 && ao.draftAngle < 90)) {
    reportError("--draft-angle " + formatNumber(ao.draftAngle) + ": must be in (0, 90) degrees (0 = none)");
    return kExitUsage;
  }
  if (given.empty() && !ao.search) {
    reportError("no direction: give --dir X,Y,Z (or --search)");
    return kExitUsage;
  }
  const bool mould = ao.mould || ao.search;
  if (ao.mould && given.size() > 1 && !ao.search) {
    reportError("--mould takes one --dir (the pull direction; its opposite is added)");
    return kExitUsage;
  }
  // The outputs (none when the caller takes them as values: the Python module).
  if (!options.output.empty())
    if (const int code = checkAccessOutputs(ao, run.partingPath); code != kExitOk) return code;
  std::vector<std::vector<size_t>> sets = addSets(given, mould, options);

  // --search: the sphere ranked on the model once read; the best few become mould pairs.
  ContourJob& job = run.job;
  PullSearchResult search;
  double searchMs = 0;
  auto afterRead = [&](const Model& model) {
    if (!ao.search) return static_cast<int>(kExitOk);
    const auto t0 = std::chrono::steady_clock::now();
    const RayCaster rc(model);
    PullSearchOptions so;
    so.threads = options.threads;
    so.cancel = options.cancel;
    so.progress = terminalProgress("", options.context);
    search = searchPullDirections(model, rc, so);
    clearProgress();
    searchMs = msSince(t0);
    if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
    std::vector<glm::dvec3> picked = given;
    for (const PullCandidate& c : search.ranked) {
      if (static_cast<int>(picked.size()) >= static_cast<int>(given.size()) + kExactCandidates) break;
      bool dup = false;
      for (const glm::dvec3& p : picked) dup = dup || std::abs(glm::dot(p, c.d)) > 1 - kSameDirection;
      if (!dup) picked.push_back(c.d);
    }
    for (size_t k = given.size(); k < picked.size(); ++k) {
      std::vector<size_t> set;
      for (const glm::dvec3& e : {picked[k], -picked[k]}) {
        set.push_back(job.lights.size());
        job.lights.push_back(parseLightSpec(specOf(e)).spec);
      }
      sets.push_back(set);
    }
    return static_cast<int>(kExitOk);
  };
  // runContourJob wants a light before reading: with --search alone, −z stands in (its contours
  // are computed and not used).
  if (ao.search && options.lights.empty()) options.lights.push_back(specOf({0, 0, -1}));
  if (const int code = runContourJob(options, {options.output, options.report}, job, afterRead); code != kExitOk) return code;
  const Model& model = job.read.model;

  if (sets.empty()) {
    reportError(options.model + ": --search found no direction to evaluate (no face could be sampled)");
    return kExitInput;
  }
  // Each evaluation exactly; the given one is written, or the least undercut (ties: earlier).
  std::vector<Evaluation> evals(sets.size());
  if (!evaluateAll(evals, sets, job, options, mould, ao.draftAngle)) return kExitInterrupted;
  size_t best = 0;
  for (size_t e = 1; e < evals.size(); ++e)
    if (evals[e].undercutArea < evals[best].undercutArea) best = e;
  const Evaluation& ev = evals[best];
  const AccessResult& R = ev.result;

  run.result = R;
  accessReport(run, ao, options, evals, best, search, searchMs);
  return kExitOk;
}

std::string accessPartName(const SilhouettesOptions& options) { return std::filesystem::path(options.model).stem().string(); }

int finishAccessReport(AccessRun& run, const std::vector<std::string>& writeWarnings, const std::string& partingPath) {
  std::vector<std::string> warnings = run.result.problems;
  warnings.insert(warnings.end(), run.result.warnings.begin(), run.result.warnings.end());
  warnings.insert(warnings.end(), writeWarnings.begin(), writeWarnings.end());
  run.report["warnings"] = warnings;
  run.report["parting_lines_file"] = partingPath;
  const int code = run.result.problems.empty() && writeWarnings.empty() ? partialCode(run.job) : kExitPartial;
  stampReport(run.report, code);
  return code;
}

void reportAccessProblems(const SilhouettesOptions& options, const AccessRun& run, const std::vector<std::string>& writeWarnings) {
  for (const std::string& w : run.result.problems) reportError(options.model + ": " + w);
  for (const std::string& w : writeWarnings) reportError(w);
  reportPartial(run.job, options);
}

int runAccess(const AccessCommandOptions& ao) {
  AccessRun run;
  if (const int code = computeAccess(ao, run); code != kExitOk) return code;
  return writeOutputs(ao, run);
}

}  // namespace sv::cli
