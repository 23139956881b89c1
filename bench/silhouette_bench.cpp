/// \file silhouette_bench.cpp
/// shadowvol's interior silhouettes (sv::faceSilhouettes) against OpenCASCADE's Contap_Contour,
/// in the same run, on the same faces: every sample (samples/*.step) and every real part of
/// the real-part folder ($SV_SHARED_STEP_DIR, tests/shared_step_dir.h), for the light travelling along (−0.3, −0.5, −0.8) and, for torus_sphere,
/// its preset light. Then a tolerance sweep 1e-2..1e-10 on the torus face of torus_sphere.
///
///   silhouette_bench [OUT_DIR] [--quick] [--reps N] [--face-timeout SECONDS] [--no-tradeoff]
///
/// OUT_DIR (default ./bench-out) receives models.csv (one row per model × light × method),
/// faces.csv (one row per model × light × face, both methods), sweep.csv (tolerance sweep),
/// and for the fixed light: tradeoff.csv (time against error per model and method: shadowvol
/// at every tolerance of the sweep, Contap, HLRBRep_Algo, HLRBRep_PolyAlgo at two deflections,
/// all scored against one projected oracle, outline_oracle.h), pruning.csv (patch pruning on
/// and off) and edge_skip.csv (the edge contours' sign skips on and off).
/// --quick: one repetition on torus_sphere only (the ctest smoke test).
///
/// What is measured
/// - shadowvol: wall time of faceSilhouettes per face (median of the repetitions; the model's
///   time is the median of the per-repetition totals), single-threaded; patches visited/pruned,
///   curves, poles of the 3D curves, max |V̂·n̂| and max distance to the zero set as reported by
///   the solver (max distance relative to the bounding-box diagonal).
/// - Contap: wall time of Contap_Contour::Perform only (BRepTopAdaptor_Tool built outside the
///   timing) on the OCCT face (orientation FORWARD), read from the same file with OCCT here and
///   paired with the bridge's faces by TopExp_Explorer index (Face::sourceIndex). Residual
///   |V̂·n̂| with unit vectors measured by us: at the walking points and at the (u, v) midpoint
///   of consecutive walking points ("mid-segment"); Lin/Circle lines are sampled between their
///   vertices and projected on the face's surface; Restriction lines (boundary arcs returned
///   as contours) are sampled on their arc and reported apart. Gap = the largest 3D distance
///   between consecutive walking points (relative to the diagonal).
/// - Each face is first run once in a forked child with a time limit, for each method: a face
///   that exceeds it or crashes is reported (status column) and left out of the medians.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Adaptor2d_Curve2d.hxx>
#include <Adaptor3d_Surface.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepTopAdaptor_TopolTool.hxx>
#include <BRepTopAdaptor_Tool.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Contap_Contour.hxx>
#include <Contap_Line.hxx>
#include <Contap_Point.hxx>
#include <ElCLib.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Surface.hxx>
#include <IntSurf_PntOn2S.hxx>
#include <Precision.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <ShapeFix_Shape.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Circ.hxx>
#include <gp_Lin.hxx>

#include "occ_bridge/step_reader.h"
#include "step_loading.h"  // the bridge's private loader (bench, like the bridge tests, may use it)
#include "occt_outlines.h"
#include "outline_oracle.h"
#include "shadowvol/contours.h"
#include "shadowvol/edge_contours.h"
#include "shadowvol/model.h"
#include "shadowvol/silhouette.h"
#include "shared_step_dir.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// Samples per Lin/Circle/Restriction line when measuring Contap's residual.
constexpr int kLineSamples = 65;
/// The sweep's tolerances (relative to the diagonal).
const std::vector<double> kSweepTols = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> x) {
  if (x.empty()) return std::nan("");
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

std::string g(double x, int digits = 4) {
  if (std::isnan(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

struct Args {
  std::string outDir = "bench-out";
  bool quick = false;
  bool noTradeoff = false;  ///< skip the time-against-error runs (tradeoff.csv stays a header)
  int reps = 5;
  double faceTimeoutS = 20;
};

struct NamedLight {
  std::string name;  ///< as the CLI writes it
  sv::Light light;
};

// ---------------------------------------------------------------------------------------------
// Running one face once in a child process with a time limit (hangs and crashes are results).

enum class Probe { Ok, Timeout, Crash };
const char* toString(Probe p) { return p == Probe::Ok ? "ok" : p == Probe::Timeout ? "timeout" : "crash"; }

Probe probe(const std::function<void()>& work, double seconds, double& ms) {
  std::fflush(nullptr);
  const auto t0 = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    work();
    ::_exit(0);
  }
  if (pid < 0) {
    work();  // no fork: run in place, no time limit
    ms = msSince(t0);
    return Probe::Ok;
  }
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (msSince(t0) > seconds * 1000) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ms = msSince(t0);
      return Probe::Timeout;
    }
    ::usleep(2000);
  }
  ms = msSince(t0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? Probe::Ok : Probe::Crash;
}

// ---------------------------------------------------------------------------------------------
// The OCCT faces of a file, in the order the bridge numbers them.

/// The bridge's own loader (the same XCAF read, compound of free shapes and healing), so that
/// TopExp_Explorer order matches Face::sourceIndex by construction.
std::vector<TopoDS_Face> occtFaces(const std::string& path, TopoDS_Shape* shape = nullptr) {
  std::vector<TopoDS_Face> faces;
  const sv::occ::detail::LoadedStep loaded = sv::occ::detail::loadStep(path, sv::occ::ReadOptions{});
  if (loaded.status != sv::occ::ReadStatus::Ok || loaded.shape.IsNull()) return faces;
  if (shape) *shape = loaded.shape;
  for (TopExp_Explorer ex(loaded.shape, TopAbs_FACE); ex.More(); ex.Next()) faces.push_back(TopoDS::Face(ex.Current()));
  return faces;
}

/// The bridge's surface type name of an OCCT face (to check the pairing).
sv::SurfaceType typeOf(const TopoDS_Face& f) {
  try {
    OCC_CATCH_SIGNALS
    switch (BRepAdaptor_Surface(f, false).GetType()) {
      case GeomAbs_Plane: return sv::SurfaceType::Plane;
      case GeomAbs_Cylinder: return sv::SurfaceType::Cylinder;
      case GeomAbs_Cone: return sv::SurfaceType::Cone;
      case GeomAbs_Sphere: return sv::SurfaceType::Sphere;
      case GeomAbs_Torus: return sv::SurfaceType::Torus;
      case GeomAbs_BezierSurface: return sv::SurfaceType::Bezier;
      case GeomAbs_BSplineSurface: return sv::SurfaceType::BSpline;
      case GeomAbs_SurfaceOfRevolution: return sv::SurfaceType::Revolution;
      case GeomAbs_SurfaceOfExtrusion: return sv::SurfaceType::Extrusion;
      case GeomAbs_OffsetSurface: return sv::SurfaceType::Offset;
      default: return sv::SurfaceType::Other;
    }
  } catch (const Standard_Failure&) {
    return sv::SurfaceType::Other;
  }
}

// ---------------------------------------------------------------------------------------------
// Contap on one face, and the measurement of what it returns.

struct ContapMeasure {
  bool done = false;
  std::string error;
  int lines = 0, walking = 0, analytic = 0, restriction = 0, points = 0;
  double pointResidual = 0;     ///< max |V̂·n̂| at walking points
  double midResidual = 0;       ///< max |V̂·n̂| at mid-segment (u, v) of walking lines
  std::vector<double> mids;     ///< every mid-segment residual (for the median)
  double analyticResidual = 0;  ///< max over Lin/Circle samples
  double restrictionResidual = 0;
  double maxGap = 0;  ///< model units
  std::vector<gp_Pnt> output;  ///< what a caller gets: walking points, chord midpoints, line and arc samples
};

/// |V̂·n̂| of the adaptor at (u, v); 0 where the normal vanishes.
double residualAt(const Adaptor3d_Surface& s, const gp_Vec& Vhat, double u, double v) {
  gp_Pnt P;
  gp_Vec Su, Sv;
  s.D1(u, v, P, Su, Sv);
  const gp_Vec n = Su.Crossed(Sv);
  const double len = n.Magnitude();
  return len > 0 ? std::abs(Vhat.Dot(n) / len) : 0.0;
}

/// Contap's lines for a directional light travelling along V (run Perform only).
struct ContapRun {
  TopoDS_Face face;
  std::unique_ptr<BRepTopAdaptor_Tool> tool;
  Contap_Contour contour;
  bool ok = false;
  std::string error;

  ContapRun(const TopoDS_Face& f) : face(f) { face.Orientation(TopAbs_FORWARD); }
  /// Build the adaptor and topology tool (not timed).
  void prepare() { tool = std::make_unique<BRepTopAdaptor_Tool>(face, Precision::PConfusion()); }
  void perform(const gp_Vec& V) {
    try {
      OCC_CATCH_SIGNALS
      contour.Perform(tool->GetSurface(), tool->GetTopolTool(), V);
      ok = contour.IsDone();
      if (!ok) error = "not done";
    } catch (const Standard_Failure& e) {
      ok = false;
      error = e.GetMessageString();
    }
  }
};

ContapMeasure measureContap(ContapRun& run, const gp_Vec& V) {
  ContapMeasure m;
  m.done = run.ok;
  m.error = run.error;
  if (!run.ok) return m;
  const gp_Vec Vhat = V.Normalized();
  const Handle(Adaptor3d_Surface) S = run.tool->GetSurface();
  const Handle(Geom_Surface) geom = BRep_Tool::Surface(run.face);
  try {
    OCC_CATCH_SIGNALS
    const bool uPer = S->IsUPeriodic(), vPer = S->IsVPeriodic();
    const double uP = uPer ? S->UPeriod() : 0, vP = vPer ? S->VPeriod() : 0;
    m.lines = run.contour.NbLines();
    for (int i = 1; i <= m.lines; ++i) {
      const Contap_Line& line = run.contour.Line(i);
      switch (line.TypeContour()) {
        case Contap_Walking: {
          // Walking points, then the midpoints in (u, v) of consecutive points.
          ++m.walking;
          const int n = line.NbPnts();
          m.points += n;
          double pu = 0, pv = 0;
          gp_Pnt prev;
          for (int j = 1; j <= n; ++j) {
            double u, v;
            line.Point(j).ParametersOnS2(u, v);
            const gp_Pnt P = S->Value(u, v);
            m.pointResidual = std::max(m.pointResidual, residualAt(*S, Vhat, u, v));
            m.output.push_back(P);
            if (j > 1) {
              m.maxGap = std::max(m.maxGap, P.Distance(prev));
              m.output.push_back(gp_Pnt(0.5 * (P.XYZ() + prev.XYZ())));
              // A step across a periodic seam has no meaningful (u, v) midpoint.
              const bool wraps = (uPer && std::abs(u - pu) > 0.5 * uP) || (vPer && std::abs(v - pv) > 0.5 * vP);
              if (!wraps) {
                const double r = residualAt(*S, Vhat, 0.5 * (u + pu), 0.5 * (v + pv));
                m.mids.push_back(r);
                m.midResidual = std::max(m.midResidual, r);
              }
            }
            pu = u;
            pv = v;
            prev = P;
          }
          break;
        }
        case Contap_Lin:
        case Contap_Circle: {
          // Sample between the extreme vertices (a whole circle when there are fewer than two).
          ++m.analytic;
          double t0 = 0, t1 = 2 * M_PI;
          if (line.NbVertex() >= 2) {
            t0 = 1e300;
            t1 = -1e300;
            for (int k = 1; k <= line.NbVertex(); ++k) {
              t0 = std::min(t0, line.Vertex(k).ParameterOnLine());
              t1 = std::max(t1, line.Vertex(k).ParameterOnLine());
            }
          } else if (line.TypeContour() == Contap_Lin) {
            break;  // an unbounded line: nothing to sample
          }
          for (int k = 0; k < kLineSamples; ++k) {
            const double t = t0 + (t1 - t0) * k / (kLineSamples - 1);
            const gp_Pnt P = line.TypeContour() == Contap_Lin ? ElCLib::Value(t, line.Line()) : ElCLib::Value(t, line.Circle());
            m.output.push_back(P);
            GeomAPI_ProjectPointOnSurf proj(P, geom);
            if (proj.NbPoints() == 0) continue;
            double u, v;
            proj.LowerDistanceParameters(u, v);
            m.analyticResidual = std::max(m.analyticResidual, residualAt(*S, Vhat, u, v));
          }
          break;
        }
        case Contap_Restriction: {
          // A boundary arc returned as a contour: sample it between its vertices.
          ++m.restriction;
          const Handle(Adaptor2d_Curve2d)& arc = line.Arc();
          if (arc.IsNull()) break;
          double t0 = arc->FirstParameter(), t1 = arc->LastParameter();
          if (line.NbVertex() >= 2) {
            t0 = 1e300;
            t1 = -1e300;
            for (int k = 1; k <= line.NbVertex(); ++k) {
              t0 = std::min(t0, line.Vertex(k).ParameterOnArc());
              t1 = std::max(t1, line.Vertex(k).ParameterOnArc());
            }
          }
          if (!std::isfinite(t0) || !std::isfinite(t1)) break;
          for (int k = 0; k < kLineSamples; ++k) {
            const gp_Pnt2d p = arc->Value(t0 + (t1 - t0) * k / (kLineSamples - 1));
            m.output.push_back(S->Value(p.X(), p.Y()));
            m.restrictionResidual = std::max(m.restrictionResidual, residualAt(*S, Vhat, p.X(), p.Y()));
          }
          break;
        }
      }
    }
  } catch (const Standard_Failure& e) {
    m.error = std::string("measuring: ") + e.GetMessageString();
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Rows.

struct FaceRow {
  int face = 0;  ///< 1-based source index
  std::string type;
  // shadowvol
  std::string svStatus = "ok";
  double svMs = std::nan("");
  long visited = 0, pruned = 0;
  int curves = 0, poles = 0;
  double svResidual = 0, svDistRel = 0;
  bool unfinished = false, edgeOn = false;
  std::string svMessage;
  // Contap
  std::string ctStatus = "ok";
  double ctMs = std::nan("");
  ContapMeasure ct;
};

struct ModelRow {
  std::string model, light;
  int faces = 0, svFailed = 0, ctFailed = 0, unfinished = 0, pairingMismatches = 0;
  double svMs = 0, ctMs = 0;
  long visited = 0, pruned = 0;
  int curves = 0, poles = 0;
  double svResidual = 0, svDistRel = 0;
  int ctLines = 0, ctPoints = 0, ctRestriction = 0;
  double ctPointResidual = 0, ctMid = 0, ctMidMedian = std::nan(""), ctAnalytic = 0, ctRestrictionResidual = 0,
         ctGapRel = 0;
};

struct Output {
  std::ofstream models, faces, sweep, tradeoff, pruning, edgeSkip;
  std::vector<ModelRow> table;
};

std::string shortName(const std::string& path) { return fs::path(path).filename().string(); }

/// What the tolerance/method trade-off reuses from the per-face comparison.
struct LightRun {
  std::vector<bool> svOk;           ///< per model face: shadowvol passed the probe
  std::vector<double> ctTotals;     ///< Contap's per-repetition totals over the faces (ms)
  std::vector<gp_Pnt> contapOutput; ///< every point Contap's lines give (see ContapMeasure::output)
  ModelRow row;
};

/// Both methods on every face of one model for one light.
LightRun benchModelLight(const std::string& path, const sv::Model& model, const std::vector<TopoDS_Face>& occt,
                     const NamedLight& light, const Args& args, Output& out) {
  const double diag = model.box.diagonal();
  sv::SilhouetteOptions opt;
  opt.diagonal = diag;
  const gp_Vec V(light.light.v.x, light.light.v.y, light.light.v.z);
  const int n = static_cast<int>(model.faces.size());
  std::vector<FaceRow> rows(n);
  ModelRow mr;
  mr.model = shortName(path);
  mr.light = light.name;
  mr.faces = n;

  // Probe every face in a child with a time limit, for both methods.
  for (int i = 0; i < n; ++i) {
    const sv::Face& f = model.faces[i];
    FaceRow& r = rows[i];
    r.face = f.sourceIndex + 1;
    r.type = sv::toString(f.originalType);
    double ms = 0;
    const Probe ps = probe([&] { sv::faceSilhouettes(f, &model, light.light, opt); }, args.faceTimeoutS, ms);
    if (ps != Probe::Ok) {
      r.svStatus = std::string(toString(ps)) + (ps == Probe::Timeout ? " >" + g(args.faceTimeoutS) + "s" : "");
      ++mr.svFailed;
      std::cerr << "  shadowvol " << toString(ps) << ": " << mr.model << " face " << r.face << " (" << r.type << ") light "
                << light.name << "\n";
    }
    if (f.sourceIndex < 0 || f.sourceIndex >= static_cast<int>(occt.size())) {
      r.ctStatus = "no OCCT face";
      ++mr.ctFailed;
      continue;
    }
    if (typeOf(occt[f.sourceIndex]) != f.originalType) ++mr.pairingMismatches;
    const Probe pc = probe(
        [&] {
          ContapRun run(occt[f.sourceIndex]);
          run.prepare();
          run.perform(V);
        },
        args.faceTimeoutS, ms);
    if (pc != Probe::Ok) {
      r.ctStatus = std::string(toString(pc)) + (pc == Probe::Timeout ? " >" + g(args.faceTimeoutS) + "s" : "");
      ++mr.ctFailed;
      std::cerr << "  Contap " << toString(pc) << ": " << mr.model << " face " << r.face << " light " << light.name << "\n";
    }
  }

  // shadowvol: repetitions over all faces that passed the probe.
  std::vector<std::vector<double>> svTimes(n), ctTimes(n);
  std::vector<double> svTotals, ctTotals;
  std::vector<sv::FaceSilhouettes> last(n);
  for (int rep = 0; rep < args.reps; ++rep) {
    double total = 0;
    for (int i = 0; i < n; ++i) {
      if (rows[i].svStatus != "ok") continue;
      const auto t0 = Clock::now();
      last[i] = sv::faceSilhouettes(model.faces[i], &model, light.light, opt);
      const double ms = msSince(t0);
      svTimes[i].push_back(ms);
      total += ms;
    }
    svTotals.push_back(total);
  }
  // Contap: the same, Perform only.
  std::vector<ContapMeasure> measured(n);
  for (int rep = 0; rep < args.reps; ++rep) {
    double total = 0;
    for (int i = 0; i < n; ++i) {
      if (rows[i].ctStatus != "ok") continue;
      ContapRun run(occt[model.faces[i].sourceIndex]);
      run.prepare();
      const auto t0 = Clock::now();
      run.perform(V);
      const double ms = msSince(t0);
      ctTimes[i].push_back(ms);
      total += ms;
      if (rep + 1 == args.reps) measured[i] = measureContap(run, V);
    }
    ctTotals.push_back(total);
  }

  // Per-face rows and model sums.
  std::vector<double> allMids;
  for (int i = 0; i < n; ++i) {
    FaceRow& r = rows[i];
    if (r.svStatus == "ok") {
      const sv::FaceSilhouettes& s = last[i];
      r.svMs = median(svTimes[i]);
      r.visited = s.stats.patchesVisited;
      r.pruned = s.stats.patchesPruned;
      r.curves = static_cast<int>(s.curves.size());
      for (const auto& c : s.curves) {
        r.poles += c.xyz.poleCount();
        r.svResidual = std::max(r.svResidual, c.maxResidual);
        r.svDistRel = std::max(r.svDistRel, diag > 0 ? c.maxDistance / diag : 0.0);
      }
      r.unfinished = !s.finished;
      r.edgeOn = s.edgeOn;
      r.svMessage = s.message;
      mr.visited += r.visited;
      mr.pruned += r.pruned;
      mr.curves += r.curves;
      mr.poles += r.poles;
      mr.svResidual = std::max(mr.svResidual, r.svResidual);
      mr.svDistRel = std::max(mr.svDistRel, r.svDistRel);
      mr.unfinished += r.unfinished ? 1 : 0;
    }
    if (r.ctStatus == "ok") {
      r.ctMs = median(ctTimes[i]);
      r.ct = measured[i];
      if (!r.ct.done) {
        r.ctStatus = "failed: " + r.ct.error;
        ++mr.ctFailed;
      }
      mr.ctLines += r.ct.lines;
      mr.ctPoints += r.ct.points;
      mr.ctRestriction += r.ct.restriction;
      mr.ctPointResidual = std::max(mr.ctPointResidual, r.ct.pointResidual);
      mr.ctMid = std::max(mr.ctMid, r.ct.midResidual);
      mr.ctAnalytic = std::max(mr.ctAnalytic, r.ct.analyticResidual);
      mr.ctRestrictionResidual = std::max(mr.ctRestrictionResidual, r.ct.restrictionResidual);
      mr.ctGapRel = std::max(mr.ctGapRel, diag > 0 ? r.ct.maxGap / diag : 0.0);
      allMids.insert(allMids.end(), r.ct.mids.begin(), r.ct.mids.end());
    }
    out.faces << mr.model << ",\"" << light.name << "\"," << r.face << ',' << r.type << ',' << r.svStatus << ','
              << g(r.svMs) << ',' << r.visited << ',' << r.pruned << ',' << r.curves << ',' << r.poles << ','
              << g(r.svResidual) << ',' << g(r.svDistRel) << ',' << (r.unfinished ? 1 : 0) << ',' << (r.edgeOn ? 1 : 0)
              << ',' << '"' << r.svMessage << '"' << ',' << '"' << r.ctStatus << '"' << ',' << g(r.ctMs) << ','
              << r.ct.lines << ',' << r.ct.walking << ',' << r.ct.analytic << ',' << r.ct.restriction << ','
              << r.ct.points << ',' << g(r.ct.pointResidual) << ',' << g(r.ct.midResidual) << ','
              << g(median(r.ct.mids)) << ',' << g(r.ct.analyticResidual) << ',' << g(r.ct.restrictionResidual) << ','
              << g(diag > 0 ? r.ct.maxGap / diag : 0.0) << '\n';
  }
  mr.svMs = median(svTotals);
  mr.ctMs = median(ctTotals);
  mr.ctMidMedian = median(allMids);

  // One row per method.
  out.models << mr.model << ",\"" << mr.light << "\",shadowvol," << mr.faces << ',' << mr.svFailed << ',' << mr.unfinished
             << ',' << g(mr.svMs) << ',' << mr.visited << ',' << mr.pruned << ',' << mr.curves << ',' << mr.poles << ','
             << g(mr.svResidual) << ",," << g(mr.svDistRel) << ",,,," << mr.pairingMismatches << '\n';
  out.models << mr.model << ",\"" << mr.light << "\",contap," << mr.faces << ',' << mr.ctFailed << ",0," << g(mr.ctMs)
             << ",,," << mr.ctLines << ',' << mr.ctPoints << ',' << g(mr.ctMid) << ',' << g(mr.ctMidMedian) << ",,"
             << g(mr.ctGapRel) << ',' << g(mr.ctPointResidual) << ',' << mr.ctRestriction << ','
             << g(mr.ctRestrictionResidual) << ',' << mr.pairingMismatches << '\n';
  out.models.flush();
  out.faces.flush();
  out.table.push_back(mr);
  LightRun run;
  for (int i = 0; i < n; ++i) {
    run.svOk.push_back(rows[i].svStatus == "ok");
    if (rows[i].ctStatus == "ok") run.contapOutput.insert(run.contapOutput.end(), rows[i].ct.output.begin(), rows[i].ct.output.end());
  }
  run.ctTotals = ctTotals;
  run.row = mr;
  return run;
}

/// Tolerance sweep on the torus face of torus_sphere for its preset light.
void sweep(const sv::Model& model, const NamedLight& light, const Args& args, Output& out) {
  const sv::Face* torus = nullptr;
  for (const sv::Face& f : model.faces)
    if (f.originalType == sv::SurfaceType::Torus) torus = &f;
  if (!torus) {
    std::cerr << "sweep: no torus face in torus_sphere\n";
    return;
  }
  const double diag = model.box.diagonal();
  std::printf("\nTolerance sweep: torus_sphere face %d (torus), light %s\n", torus->sourceIndex + 1, light.name.c_str());
  std::printf("%10s %10s %6s %7s %12s %12s %12s %s\n", "tol", "ms", "curves", "poles", "max_dist_rel", "max_residual",
              "visited", "finished");
  for (double tol : kSweepTols) {
    sv::SilhouetteOptions opt;
    opt.diagonal = diag;
    opt.tol = tol;
    std::vector<double> times;
    sv::FaceSilhouettes s;
    for (int rep = 0; rep < args.reps; ++rep) {
      const auto t0 = Clock::now();
      s = sv::faceSilhouettes(*torus, &model, light.light, opt);
      times.push_back(msSince(t0));
    }
    int poles = 0;
    double dist = 0, res = 0;
    for (const auto& c : s.curves) {
      poles += c.xyz.poleCount();
      dist = std::max(dist, c.maxDistance);
      res = std::max(res, c.maxResidual);
    }
    out.sweep << g(tol, 2) << ',' << g(median(times)) << ',' << s.curves.size() << ',' << poles << ',' << g(dist) << ','
              << g(dist / diag) << ',' << g(res) << ',' << s.stats.patchesVisited << ',' << (s.finished ? 1 : 0) << '\n';
    std::printf("%10s %10s %6zu %7d %12s %12s %12ld %s%s\n", g(tol, 2).c_str(), g(median(times)).c_str(), s.curves.size(),
                poles, g(dist / diag).c_str(), g(res).c_str(), s.stats.patchesVisited, s.finished ? "yes" : "NO",
                dist / diag > tol ? "  (max distance above tol)" : "");
  }
}

// ---------------------------------------------------------------------------------------------
// Time against error on a whole model: shadowvol's tolerance sweep, Contap, HLRBRep_Algo and
// HLRBRep_PolyAlgo at two deflections, all scored against the same projected oracle.

/// Running work in a child with a time limit and getting its one-line answer back.
std::string probeAnswer(const std::function<std::string()>& work, double seconds, Probe& status) {
  int fds[2];
  if (::pipe(fds) != 0) {
    status = Probe::Ok;
    return work();
  }
  std::string answer;
  double ms = 0;
  status = probe(
      [&] {
        ::close(fds[0]);
        const std::string a = work();
        const ssize_t w = ::write(fds[1], a.data(), a.size());
        (void)w;
        ::close(fds[1]);
      },
      seconds, ms);
  ::close(fds[1]);
  char buf[4096];
  for (ssize_t r; (r = ::read(fds[0], buf, sizeof buf)) > 0;) answer.append(buf, static_cast<size_t>(r));
  ::close(fds[0]);
  return answer;
}

/// Polyline deflections of HLRBRep_PolyAlgo's meshes (relative to the diagonal).
const std::vector<double> kPolyDeflections = {1e-3, 1e-4};
/// Points sampled per output edge of the HLR drawings and per shadowvol curve.
constexpr int kEdgeSamples = 33;
/// A repeated whole-model run (a sweep point, an OCCT outline run, pruning on or off) stops
/// repeating once its repetitions took this long (ms); the rep count is in the CSV.
constexpr double kRepBudgetMs = 2500;

struct TradeoffRow {
  std::string method, param, status = "ok";
  std::vector<double> times;
  svbench::ErrorSummary err;  ///< the plotted error (relative to the diagonal)
  double projErr = std::nan("");   ///< shadowvol: projected distance of its own samples to the oracle
  double residual = std::nan("");  ///< max |V̂·n̂| where the method has it
  long size = 0;                   ///< poles / points / triangles
  int items = 0;                   ///< curves / lines / outline edges
  int unfinished = 0;
};

void writeTradeoff(std::ofstream& os, const std::string& model, const std::string& light, const TradeoffRow& r) {
  const auto mm = std::minmax_element(r.times.begin(), r.times.end());
  const bool any = !r.times.empty();
  os << model << ",\"" << light << "\"," << r.method << ',' << r.param << ',' << g(median(r.times)) << ','
     << (any ? g(*mm.first) : "") << ',' << (any ? g(*mm.second) : "") << ',' << r.times.size() << ','
     << g(r.err.max) << ',' << g(r.err.median) << ',' << r.err.count << ',' << g(r.projErr) << ',' << g(r.residual)
     << ',' << r.size << ',' << r.items << ',' << r.unfinished << ',' << '"' << r.status << '"' << '\n';
  os.flush();
}

/// Scores of 2D points against the oracle, relative to the diagonal.
svbench::ErrorSummary score(const svbench::ProjectedOracle& oracle, const std::vector<glm::dvec2>& pts, double diag) {
  std::vector<double> d;
  d.reserve(pts.size());
  for (const glm::dvec2& q : pts) d.push_back(oracle.distance(q) / diag);
  return svbench::summarize(std::move(d));
}

/// An HLR run (exact or on a mesh) repeated in a child: "ms;ms;...|max|median|count|edges|triangles|meshms".
TradeoffRow outlineRow(const std::string& method, const std::string& param, const std::function<svbench::OutlineRun()>& run,
                       const svbench::ProjectedOracle& oracle, double diag, const Args& args) {
  TradeoffRow row;
  row.method = method;
  row.param = param;
  Probe st = Probe::Ok;
  const double limitS = std::max(60.0, 4 * args.faceTimeoutS);
  const std::string answer = probeAnswer(
      [&] {
        std::ostringstream os;
        svbench::OutlineRun last;
        double spent = 0;
        std::vector<double> times;
        for (int rep = 0; rep < args.reps && (rep == 0 || spent < kRepBudgetMs); ++rep) {
          last = run();
          if (!last.ok) return std::string("error|") + last.error;
          times.push_back(last.ms);
          spent += last.ms;
        }
        const svbench::ErrorSummary e = score(oracle, last.points, diag);
        for (double t : times) os << t << ';';
        os << '|' << e.max << '|' << e.median << '|' << e.count << '|' << last.edges << '|' << last.triangles << '|'
           << last.meshMs;
        return os.str();
      },
      limitS, st);
  if (st != Probe::Ok) {
    row.status = std::string(toString(st)) + (st == Probe::Timeout ? " >" + g(limitS) + "s" : "");
    return row;
  }
  std::vector<std::string> parts;
  std::stringstream ss(answer);
  for (std::string p; std::getline(ss, p, '|');) parts.push_back(p);
  if (parts.size() < 7) {
    row.status = parts.size() == 2 ? "failed: " + parts[1] : "no answer";
    return row;
  }
  std::stringstream ts(parts[0]);
  for (std::string t; std::getline(ts, t, ';');)
    if (!t.empty()) row.times.push_back(std::stod(t));
  row.err.max = std::stod(parts[1]);
  row.err.median = std::stod(parts[2]);
  row.err.count = std::stoul(parts[3]);
  row.items = std::stoi(parts[4]);
  row.size = std::stol(parts[5]);
  if (method == "polyalgo") row.status = "ok; meshing " + g(std::stod(parts[6]), 3) + " ms of the last run";
  return row;
}

/// Time against error for one model and light (the light must be directional).
void tradeoff(const std::string& path, const sv::Model& model, const TopoDS_Shape& shape, const NamedLight& light,
              const LightRun& run, const Args& args, Output& out) {
  const std::string name = shortName(path);
  const double diag = model.box.diagonal();
  const glm::dvec3 V = glm::normalize(light.light.v);
  const gp_Ax2 frame = svbench::projectionFrame(V);
  const glm::dvec3 e1(frame.XDirection().X(), frame.XDirection().Y(), frame.XDirection().Z());
  const glm::dvec3 e2(frame.YDirection().X(), frame.YDirection().Y(), frame.YDirection().Z());
  const double budgetMs = args.faceTimeoutS * 1000;

  // The oracle: every silhouette (interior and shared-edge) at 1e-10 of the diagonal
  sv::ContourOptions copt;
  copt.interior.face.tol = 1e-10;
  copt.interior.face.diagonal = diag;
  copt.interior.face.timeBudgetMs = budgetMs;
  const auto t0 = Clock::now();
  const sv::LightContours oracleContours = sv::modelContours(model, light.light, copt);
  std::vector<sv::Curve3> curves;
  for (const sv::Contour& c : oracleContours.contours)
    if (c.kind != sv::ContourKind::Boundary) curves.push_back(c.xyz);
  const svbench::ProjectedOracle oracle(std::move(curves), e1, e2);
  std::cerr << "  oracle: " << oracle.curveCount() << " curves (" << oracleContours.interior.unfinishedFaces
            << " faces unfinished) in " << g(msSince(t0), 3) << " ms\n";

  // shadowvol: the tolerance sweep over the faces that passed the probe
  for (double tol : kSweepTols) {
    TradeoffRow row;
    row.method = "shadowvol";
    row.param = g(tol, 2);
    sv::SilhouetteOptions opt;
    opt.diagonal = diag;
    opt.tol = tol;
    opt.timeBudgetMs = budgetMs;
    std::vector<sv::FaceSilhouettes> last(model.faces.size());
    double spent = 0;
    for (int rep = 0; rep < args.reps && (rep == 0 || spent < kRepBudgetMs); ++rep) {
      double total = 0;
      for (size_t i = 0; i < model.faces.size(); ++i) {
        if (!run.svOk[i]) continue;
        const auto ts = Clock::now();
        last[i] = sv::faceSilhouettes(model.faces[i], &model, light.light, opt);
        total += msSince(ts);
      }
      row.times.push_back(total);
      spent += total;
    }
    double dist = 0, res = 0;
    std::vector<glm::dvec2> samples;
    for (const sv::FaceSilhouettes& f : last) {
      row.unfinished += f.finished ? 0 : 1;
      for (const sv::SilhouetteCurve& c : f.curves) {
        dist = std::max(dist, c.maxDistance / diag);
        res = std::max(res, c.maxResidual);
        row.size += c.xyz.poleCount();
        ++row.items;
        for (int k = 0; k < kEdgeSamples; ++k)
          samples.push_back(oracle.project(
              c.xyz.eval(c.xyz.firstParam() + (c.xyz.lastParam() - c.xyz.firstParam()) * k / (kEdgeSamples - 1))));
      }
    }
    row.err.max = dist;  // the solver's own measure: 3D distance to the true zero set
    row.err.median = std::nan("");
    row.err.count = static_cast<size_t>(row.items);
    row.projErr = score(oracle, samples, diag).max;
    row.residual = res;
    writeTradeoff(out.tradeoff, name, light.name, row);
  }

  // Contap: its per-face Perform times from the comparison, its points scored here
  {
    TradeoffRow row;
    row.method = "contap";
    row.param = "-";
    row.times = run.ctTotals;
    std::vector<glm::dvec2> pts;
    for (const gp_Pnt& p : run.contapOutput) pts.push_back(oracle.project(glm::dvec3(p.X(), p.Y(), p.Z())));
    row.err = score(oracle, pts, diag);
    row.residual = run.row.ctMid;
    row.size = run.row.ctPoints;
    row.items = run.row.ctLines;
    if (run.row.ctFailed) row.status = "ok; " + std::to_string(run.row.ctFailed) + " faces failed";
    writeTradeoff(out.tradeoff, name, light.name, row);
  }

  // HLRBRep_Algo and HLRBRep_PolyAlgo on the whole shape, each in a child with a time limit
  writeTradeoff(out.tradeoff, name, light.name,
                outlineRow("hlr_exact", "-", [&] { return svbench::hlrExactOutlines(shape, V, kEdgeSamples); }, oracle,
                           diag, args));
  for (double defl : kPolyDeflections)
    writeTradeoff(out.tradeoff, name, light.name,
                  outlineRow("polyalgo", g(defl, 2), [&] { return svbench::hlrPolyOutlines(shape, V, defl * diag, 5); },
                             oracle, diag, args));
}

// ---------------------------------------------------------------------------------------------
// The skips turned off, same faces, same run: patches on which F keeps one sign (interior
// silhouettes), co-edges and shared edges decided by the patch signs (edge contours).

void pruningBench(const std::string& path, const sv::Model& model, const NamedLight& light, const LightRun& run,
                  const Args& args, Output& out) {
  const double diag = model.box.diagonal();
  for (bool prune : {true, false}) {
    sv::SilhouetteOptions opt;
    opt.diagonal = diag;
    opt.prune = prune;
    opt.timeBudgetMs = args.faceTimeoutS * 1000;
    std::vector<double> totals;
    long visited = 0, pruned = 0;
    int unfinished = 0;
    for (int rep = 0; rep < args.reps && (rep == 0 || median(totals) * rep < kRepBudgetMs); ++rep) {
      double total = 0;
      visited = pruned = 0;
      unfinished = 0;
      for (size_t i = 0; i < model.faces.size(); ++i) {
        if (!run.svOk[i]) continue;
        const auto t0 = Clock::now();
        const sv::FaceSilhouettes s = sv::faceSilhouettes(model.faces[i], &model, light.light, opt);
        total += msSince(t0);
        visited += s.stats.patchesVisited;
        pruned += s.stats.patchesPruned;
        unfinished += s.finished ? 0 : 1;
      }
      totals.push_back(total);
    }
    const auto mm = std::minmax_element(totals.begin(), totals.end());
    out.pruning << shortName(path) << ",\"" << light.name << "\"," << (prune ? "on" : "off") << ',' << g(median(totals))
                << ',' << g(*mm.first) << ',' << g(*mm.second) << ',' << totals.size() << ',' << visited << ','
                << pruned << ',' << unfinished << '\n';
    out.pruning.flush();
  }

  // The second skip: co-edges decided and shared edges skipped by the patch signs alone, on and
  // off; the face fields (built once, shared by both) are not timed
  std::vector<sv::FaceField> fields;
  for (const sv::Face& f : model.faces) fields.push_back(sv::faceField(f.surface, light.light, diag));
  size_t piecesOn = 0;
  for (bool decide : {true, false}) {
    std::vector<double> totals;
    sv::EdgeContours ec;
    for (int rep = 0; rep < args.reps && (rep == 0 || median(totals) * rep < kRepBudgetMs); ++rep) {
      const auto t0 = Clock::now();
      ec = sv::edgeContours(model, fields, light.light, decide);
      totals.push_back(msSince(t0));
    }
    if (decide) piecesOn = ec.pieces.size();
    const auto mm = std::minmax_element(totals.begin(), totals.end());
    out.edgeSkip << shortName(path) << ",\"" << light.name << "\"," << (decide ? "on" : "off") << ','
                 << g(median(totals)) << ',' << g(*mm.first) << ',' << g(*mm.second) << ',' << totals.size() << ','
                 << ec.stats.edgesShared << ',' << ec.stats.edgesSkipped << ',' << ec.stats.coedgesComposed << ','
                 << ec.stats.coedgesCertain << ',' << ec.pieces.size() << ',' << (ec.pieces.size() == piecesOn ? 1 : 0)
                 << '\n';
    out.edgeSkip.flush();
  }
}

void printTable(const std::vector<ModelRow>& table) {
  std::printf("\n%-18s %-20s %5s %9s %9s %7s %9s %9s %9s %8s %9s %9s %s\n", "model", "light", "faces", "sv_ms", "contap_ms",
              "t_ratio", "sv_res", "ct_midres", "res_ratio", "sv_poles", "sv_dist", "ct_gap", "notes");
  for (const ModelRow& r : table) {
    std::string notes;
    if (r.svFailed) notes += "sv failed " + std::to_string(r.svFailed) + "; ";
    if (r.unfinished) notes += "sv unfinished " + std::to_string(r.unfinished) + "; ";
    if (r.ctFailed) notes += "contap failed " + std::to_string(r.ctFailed) + "; ";
    if (r.ctRestriction)
      notes += "contap restriction lines " + std::to_string(r.ctRestriction) + " res " + g(r.ctRestrictionResidual, 2) + "; ";
    if (r.pairingMismatches) notes += "type mismatch " + std::to_string(r.pairingMismatches) + "; ";
    std::printf("%-18s %-20s %5d %9s %9s %7s %9s %9s %9s %8d %9s %9s %s\n", r.model.c_str(), r.light.c_str(), r.faces,
                g(r.svMs).c_str(), g(r.ctMs).c_str(), g(r.svMs / r.ctMs, 3).c_str(), g(r.svResidual, 2).c_str(),
                g(r.ctMid, 2).c_str(), g(r.svResidual > 0 ? r.ctMid / r.svResidual : std::nan(""), 3).c_str(), r.poles,
                g(r.svDistRel, 2).c_str(), g(r.ctGapRel, 2).c_str(), notes.c_str());
  }
  std::printf("t_ratio = shadowvol time / Contap time; res_ratio = Contap mid-segment residual / shadowvol residual;\n"
              "sv_dist = shadowvol max distance / diagonal; ct_gap = Contap max 3D gap between points / diagonal\n");
}

std::vector<std::string> stepFiles(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    std::cerr << "skipping missing folder " << folder << "\n";
    return files;
  }
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() && (ext == ".step" || ext == ".stp")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      args.quick = true;
    } else if (a == "--no-tradeoff") {
      args.noTradeoff = true;
    } else if (a == "--reps" && i + 1 < argc) {
      args.reps = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--face-timeout" && i + 1 < argc) {
      args.faceTimeoutS = std::atof(argv[++i]);
    } else if (!a.empty() && a[0] != '-') {
      args.outDir = a;
    } else {
      std::cerr << "usage: silhouette_bench [OUT_DIR] [--quick] [--reps N] [--face-timeout SECONDS] [--no-tradeoff]\n";
      return 2;
    }
  }
  if (args.quick) args.reps = 1;
  std::error_code ec;
  fs::create_directories(args.outDir, ec);
  Output out;
  out.models.open(args.outDir + "/models.csv");
  out.faces.open(args.outDir + "/faces.csv");
  out.sweep.open(args.outDir + "/sweep.csv");
  out.tradeoff.open(args.outDir + "/tradeoff.csv");
  out.pruning.open(args.outDir + "/pruning.csv");
  out.edgeSkip.open(args.outDir + "/edge_skip.csv");
  if (!out.models || !out.faces || !out.sweep || !out.tradeoff || !out.pruning || !out.edgeSkip) {
    std::cerr << "cannot write into " << args.outDir << "\n";
    return 1;
  }
  out.models << "model,light,method,faces,faces_failed,faces_unfinished,time_ms,patches_visited,patches_pruned,"
                "curves_or_lines,poles_or_points,max_residual,median_residual,max_distance_rel,max_gap_rel,"
                "max_point_residual,restriction_lines,restriction_max_residual,type_mismatches\n";
  out.faces << "model,light,face,type,sv_status,sv_ms,patches_visited,patches_pruned,curves,poles,sv_max_residual,"
               "sv_max_distance_rel,sv_unfinished,sv_edge_on,sv_message,ct_status,ct_ms,ct_lines,ct_walking,ct_analytic,"
               "ct_restriction,ct_points,ct_point_residual,ct_mid_residual_max,ct_mid_residual_median,"
               "ct_analytic_residual,ct_restriction_residual,ct_max_gap_rel\n";
  out.sweep << "tol,time_ms,curves,poles,max_distance,max_distance_rel,max_residual,patches_visited,finished\n";
  out.tradeoff << "model,light,method,param,time_ms,time_min_ms,time_max_ms,reps,err_max_rel,err_median_rel,"
                  "err_points,sv_projected_err_max_rel,residual_max,size,items,faces_unfinished,status\n";
  out.pruning << "model,light,prune,time_ms,time_min_ms,time_max_ms,reps,patches_visited,patches_pruned,"
                 "faces_unfinished\n";
  out.edgeSkip << "model,light,decide_by_sign,time_ms,time_min_ms,time_max_ms,reps,shared_edges,shared_edges_skipped,"
                  "coedges_composed,coedges_certain,pieces,same_pieces_as_on\n";

  std::vector<std::string> files;
  for (const std::string& f : stepFiles(SV_SAMPLES_DIR))
    if (!args.quick || shortName(f) == "torus_sphere.step") files.push_back(f);
  if (!args.quick)
    for (const std::string& f : sv::test::sharedStepFiles()) files.push_back(f);

  const NamedLight fixed{"dir:-0.3,-0.5,-0.8", sv::Light::directional(glm::normalize(glm::dvec3(-0.3, -0.5, -0.8)))};
  const NamedLight preset{"dir:-1,-0.3,-0.5", sv::Light::directional(glm::normalize(glm::dvec3(-1, -0.3, -0.5)))};
  for (const std::string& file : files) {
    const sv::occ::ReadResult r = sv::occ::readStep(file);
    if (!sv::occ::hasModel(r.status)) {
      std::cerr << "skipping " << r.message << "\n";
      continue;
    }
    TopoDS_Shape shape;
    const std::vector<TopoDS_Face> occt = occtFaces(file, &shape);
    const bool torusSphere = shortName(file) == "torus_sphere.step";
    std::cerr << shortName(file) << ": " << r.model.faces.size() << " faces (" << r.model.problems.size()
              << " not converted), OCCT " << occt.size() << " faces\n";
    std::vector<NamedLight> lights = {fixed};
    if (torusSphere) lights.push_back(preset);
    for (const NamedLight& l : lights) {
      const LightRun run = benchModelLight(file, r.model, occt, l, args, out);
      if (l.name != fixed.name) continue;
      if (!args.noTradeoff) tradeoff(file, r.model, shape, l, run, args, out);
      pruningBench(file, r.model, l, run, args, out);
    }
    if (torusSphere) sweep(r.model, preset, args, out);
  }
  printTable(out.table);
  std::printf("CSV: %s/models.csv, faces.csv, sweep.csv, tradeoff.csv, pruning.csv, edge_skip.csv\n", args.outDir.c_str());
  return out.table.empty() ? 1 : 0;
}
