/// \file cmd_info.cpp
/// `shadowvol info MODEL.step [--json] [--threads N]`: what the project makes of a STEP file.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "occ_bridge/step_reader.h"
#include "shadowvol/knots.h"
#include "shadowvol/model.h"

namespace sv::cli {
namespace {

/// Counts and extrema gathered from the model (no geometry computed here).
struct Summary {
  std::map<std::string, int> surfaceTypes;  ///< original surface type → faces
  std::map<std::string, int> degrees;       ///< "p×q" → faces
  int spansUMin = 0, spansUMax = 0, spansVMin = 0, spansVMax = 0;
  long long patches = 0;  ///< Bézier patches in total (spans u × spans v over the faces)
  int rational = 0;
  std::map<EdgeKind, int> edgeKinds;
};

Summary summarize(const Model& m) {
  Summary s;
  bool first = true;
  for (const Face& f : m.faces) {
    const BSplineSurface& S = f.surface;
    ++s.surfaceTypes[toString(f.originalType)];
    ++s.degrees[std::to_string(S.degreeU) + "x" + std::to_string(S.degreeV)];
    const int su = static_cast<int>(distinctKnots(S.knotsU).size()) - 1;
    const int sV = static_cast<int>(distinctKnots(S.knotsV).size()) - 1;
    s.spansUMin = first ? su : std::min(s.spansUMin, su);
    s.spansUMax = first ? su : std::max(s.spansUMax, su);
    s.spansVMin = first ? sV : std::min(s.spansVMin, sV);
    s.spansVMax = first ? sV : std::max(s.spansVMax, sV);
    first = false;
    s.patches += static_cast<long long>(su) * sV;
    s.rational += S.rational ? 1 : 0;
  }
  for (EdgeKind k : {EdgeKind::Shared, EdgeKind::Free, EdgeKind::Seam, EdgeKind::Degenerate, EdgeKind::NonManifold})
    s.edgeKinds[k] = 0;
  for (const Edge& e : m.edges) ++s.edgeKinds[e.kind];
  return s;
}

std::string joinCounts(const std::map<std::string, int>& counts) {
  std::ostringstream out;
  bool first = true;
  for (const auto& [name, n] : counts) {
    out << (first ? "" : ", ") << name << " " << n;
    first = false;
  }
  return first ? std::string("none") : out.str();
}

std::string fmt(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

void printText(const occ::ReadResult& r, const Summary& s) {
  const Model& m = r.model;
  const int total = static_cast<int>(m.faces.size() + m.problems.size());
  std::cout << "file:        " << m.source << "\n"
            << "faces:       " << total << " (" << m.faces.size() << " converted, " << m.problems.size()
            << " not converted)\n"
            << "  types:     " << joinCounts(s.surfaceTypes) << "\n"
            << "  degree:    " << joinCounts(s.degrees) << " (u x v)\n"
            << "  spans:     u " << s.spansUMin << ".." << s.spansUMax << ", v " << s.spansVMin << ".."
            << s.spansVMax << ", " << s.patches << " Bezier patches in all\n"
            << "  rational:  " << s.rational << " of " << m.faces.size() << "\n";
  std::cout << "edges:       " << m.edges.size() << " (";
  bool first = true;
  for (const auto& [kind, n] : s.edgeKinds) {
    std::cout << (first ? "" : ", ") << toString(kind) << " " << n;
    first = false;
  }
  std::cout << ")\n"
            << "bodies:      " << m.solidCount << " solid(s), " << m.shellCount << " shell(s)\n";
  if (m.box.empty()) {
    std::cout << "box:         empty\n";
  } else {
    std::cout << "box:         [" << fmt("%.6g", m.box.lo.x) << ", " << fmt("%.6g", m.box.lo.y) << ", "
              << fmt("%.6g", m.box.lo.z) << "] .. [" << fmt("%.6g", m.box.hi.x) << ", " << fmt("%.6g", m.box.hi.y)
              << ", " << fmt("%.6g", m.box.hi.z) << "], diagonal " << fmt("%.6g", m.box.diagonal()) << "\n";
  }
  std::cout << "time:        read " << fmt("%.1f", r.readMs) << " ms (parse " << fmt("%.1f", r.parseMs)
            << ", transfer " << fmt("%.1f", r.transferMs) << ", heal " << fmt("%.1f", r.healMs) << "), convert "
            << fmt("%.1f", r.convertMs) << " ms" << (r.cache == occ::CacheUse::Hit ? " (from the model cache)" : "")
            << "\n";
  for (const FaceProblem& p : m.problems)
    std::cout << "problem:     face " << p.face + 1 << " (0-based " << p.face << "): " << p.reason << "\n";
}

void printJson(const occ::ReadResult& r, const Summary& s) {
  const Model& m = r.model;
  nlohmann::json j;
  j["file"] = m.source;
  j["status"] = occ::toString(r.status);
  j["faces"] = {{"total", m.faces.size() + m.problems.size()},
                {"converted", m.faces.size()},
                {"types", s.surfaceTypes},
                {"degrees", s.degrees},
                {"spansU", {{"min", s.spansUMin}, {"max", s.spansUMax}}},
                {"spansV", {{"min", s.spansVMin}, {"max", s.spansVMax}}},
                {"bezierPatches", s.patches},
                {"rational", s.rational}};
  nlohmann::json edges = {{"total", m.edges.size()}};
  for (const auto& [kind, n] : s.edgeKinds) edges[toString(kind)] = n;
  j["edges"] = edges;
  j["solids"] = m.solidCount;
  j["shells"] = m.shellCount;
  if (!m.box.empty())
    j["box"] = {{"lo", {m.box.lo.x, m.box.lo.y, m.box.lo.z}},
                {"hi", {m.box.hi.x, m.box.hi.y, m.box.hi.z}},
                {"diagonal", m.box.diagonal()}};
  j["timeMs"] = {{"read", r.readMs},
                 {"parse", r.parseMs},
                 {"transfer", r.transferMs},
                 {"heal", r.healMs},
                 {"convert", r.convertMs}};
  j["cache"] = occ::toString(r.cache);
  nlohmann::json problems = nlohmann::json::array();
  for (const FaceProblem& p : m.problems) problems.push_back({{"face", p.face}, {"reason", p.reason}});
  j["problems"] = problems;
  std::cout << j.dump(2) << "\n";
}

}  // namespace

CLI::App* addInfoCommand(CLI::App& app, InfoOptions& options) {
  CLI::App* cmd = app.add_subcommand("info", "Summarise a STEP model: faces, B-spline degrees, edges, box");
  cmd->add_option("model", options.model, "STEP file (AP203/AP214/AP242)")->required();
  cmd->add_flag("--json", options.json, "Print the summary as JSON");
  cmd->add_option("--threads", options.threads, "Threads converting the faces (default: all hardware threads)");
  cmd->add_option("--cache", options.cache,
                  "Model cache directory: the converted model is kept there and reused while the file is unchanged "
                  "(default: $SHADOWVOL_CACHE, else none)");
  return cmd;
}

int runInfo(const InfoOptions& options) {
  if (options.threads < 0) {
    reportError("--threads " + std::to_string(options.threads) + ": must be 1 or more (0 = all hardware threads)");
    return kExitUsage;
  }
  occ::ReadOptions readOptions;
  readOptions.threads = options.threads;
  readOptions.cacheDir = cacheDirectory(options.cache);
  // Ctrl-C (the run's token) stops waiting for OpenCASCADE, which cannot be interrupted.
  const CancelToken kNever;  // without a run token nothing stops the wait
  const RunContext* context = options.context;
  occ::ReadResult r;
  if (readStoppable(occ::ModelSource{occ::ModelSource::Kind::StepFile, options.model, {}}, readOptions, context != nullptr && context->cancel != nullptr ? *context->cancel : kNever,
                    options.context, r) == ReadEnd::Stopped) {
    reportError(options.model + ": interrupted while reading the model");
    return kExitInterrupted;
  }
  if (const std::string note = cacheWarning(options.model, r); !note.empty()) reportInfo(note);
  if (!occ::hasModel(r.status)) {
    reportError(r.message);
    return kExitInput;
  }
  const Summary s = summarize(r.model);
  if (options.json)
    printJson(r, s);
  else
    printText(r, s);
  if (r.status == occ::ReadStatus::Partial) {
    reportError(r.message);
    return kExitPartial;
  }
  return kExitOk;
}

}  // namespace sv::cli
