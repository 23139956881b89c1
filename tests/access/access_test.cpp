/// \file access_test.cpp
/// `shadowvol access` against an independent oracle: area-weighted random samples on every
/// face, each classified by the definition (n·d < 0 and the ray p − t·d, t > 0, meets the part
/// nowhere else) with OpenCASCADE's ray intersector on the part as read; the per-face
/// accessible fractions of the report must match within kFractionTol (absolute).
///
/// Sampling: a jittered grid × grid grid (64, or 160 where 64 does not give the confidence)
/// over the face's uv bounds (one uniform point per
/// cell), points outside the trim dropped, each weighted by |Su × Sv| (stratified importance
/// sampling, seeded). Only cells that the class boundary crosses have a non-zero variance
/// (at most 1/4), so the standard error is at most 0.5·sqrt(Σ_boundary w²)/Σw, taking as
/// boundary cells those next to a cell of the other class; the test checks that this bound
/// is at most kFractionTol / kSigmas: a confidence of at least 99.9 % (3.3σ two-sided) per
/// face (boundary features narrower than a cell aside).
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRep_Tool.hxx>
#include <TopoDS_Edge.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRepBndLib.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopExp.hxx>
#include <gp_Lin.hxx>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cli_runner.h"
#include "step_loading.h"

namespace {

using sv::test::Outcome;

/// Per-face accessible fraction: report against oracle, absolute.
constexpr double kFractionTol = 0.005;
/// The oracle's worst-case standard error must be below kFractionTol / kSigmas.
constexpr double kSigmas = 3.3;
/// Samples per face: kGridCoarse² cells (fewer inside trims), or kGrid² where the coarse
/// grid's error bound is above kFractionTol / kSigmas.
constexpr int kGridCoarse = 64, kGrid = 160;
/// Split pieces' areas against the face's own (relative; issue #7's bar, met by the report's areas
/// on every part here — the written file read back is compared with the total within the faces'
/// area uncertainty too, as reading re-projects the pcurves).
constexpr double kAreaSumRel = 1e-6;
/// The oracle's ray starts this far off the surface along the normal (relative to the diagonal).
constexpr double kLiftRel = 1e-6;
/// Front-facing: n̂·d̂ below −kFacing.
constexpr double kFacing = 1e-9;
/// The undercut fraction combines two oracles (1 − a − b): their tolerances add.
constexpr double kUndercutTol = 2 * kFractionTol;
/// Sums and exact areas (sums of reported numbers, plane areas), relative.
constexpr double kExactRel = 1e-9;
/// The sphere: exactly half of its area is accessible (relative).
constexpr double kHalfRel = 1e-6;

std::string folder() {
  const std::string f = sv::test::cliFolder() + "/access";
  std::filesystem::create_directories(f);
  return f;
}

struct OracleFace {
  double fraction = 0, sigmaBound = 0;
  bool sampled = false;
  /// How far the face's edges define its area: Σ max(tolerance, pcurve deviation) × length.
  double areaUncertainty = 0;
};

/// Σ over the face's edges of max(its tolerance, the largest distance between its 3D curve and
/// its pcurve on the face, sampled) × its length: a trim may lie that far off the edge, so the
/// face's area is defined only to within this.
double areaUncertainty(const TopoDS_Face& face) {
  constexpr int kSamples = 200;
  double u = 0;
  for (TopExp_Explorer x(face, TopAbs_EDGE); x.More(); x.Next()) {
    const TopoDS_Edge e = TopoDS::Edge(x.Current());
    if (BRep_Tool::Degenerated(e)) continue;
    BRepAdaptor_Curve c3(e);
    BRepAdaptor_Curve c2(e, face);  // the pcurve, evaluated on the surface
    double dev = 0;
    for (int k = 0; k <= kSamples; ++k) {
      const double t = c3.FirstParameter() + (c3.LastParameter() - c3.FirstParameter()) * k / kSamples;
      dev = std::max(dev, c3.Value(t).Distance(c2.Value(t)));
    }
    GProp_GProps g;
    BRepGProp::LinearProperties(e, g);
    u += std::max(dev, BRep_Tool::Tolerance(e)) * g.Mass();
  }
  return u;
}

/// One face of the oracle on a grid × grid jittered uv grid.
OracleFace sampleFace(const TopoDS_Face& face, int grid, IntCurvesFace_ShapeIntersector& inter, const gp_Dir& d,
                      double diag, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  BRepTopAdaptor_FClass2d fc(face, 1e-9);
  BRepAdaptor_Surface s(face);
  // Per cell: weight and class (−1 outside the face).
  std::vector<double> w(grid * grid, 0);
  std::vector<int> in(grid * grid, -1);
  double sw = 0, swIn = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const double u = u0 + (u1 - u0) * (i + U(rng)) / grid, v = v0 + (v1 - v0) * (j + U(rng)) / grid;
      if (fc.Perform(gp_Pnt2d(u, v)) != TopAbs_IN) continue;
      BRepLProp_SLProps p(s, u, v, 1, 1e-12);
      if (!p.IsNormalDefined()) continue;
      const double wk = p.D1U().Crossed(p.D1V()).Magnitude();
      gp_Dir n = p.Normal();
      if (face.Orientation() == TopAbs_REVERSED) n.Reverse();
      sw += wk;
      w[i * grid + j] = wk;
      in[i * grid + j] = 0;
      if (!(n.Dot(d) < -kFacing)) continue;
      // From just off the surface (along n, which the ray also climbs away from): no touch
      // of the point's own surface near it.
      const gp_Pnt start = p.Value().Translated(gp_Vec(n) * (kLiftRel * diag));
      inter.Perform(gp_Lin(start, d.Reversed()), 0, Precision::Infinite());
      const bool blocked = inter.IsDone() && inter.NbPnt() > 0;
      if (!blocked) {
        swIn += wk;
        in[i * grid + j] = 1;
      }
    }
  // Only cells next to a cell of the other class (or to the trim) can hold the boundary:
  // the others have variance 0 under jittered sampling; each boundary cell at most 1/4.
  double sw2 = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const int c = in[i * grid + j];
      if (c < 0) continue;
      bool edge = false;
      for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int a = i + di, b = j + dj;
        if (a >= 0 && a < grid && b >= 0 && b < grid && in[a * grid + b] >= 0 && in[a * grid + b] != c) edge = true;
      }
      if (edge) sw2 += w[i * grid + j] * w[i * grid + j];
    }
  OracleFace f;
  f.fraction = sw > 0 ? swIn / sw : 0;
  f.sigmaBound = sw > 0 ? 0.5 * std::sqrt(sw2) / sw : 1;
  f.sampled = sw > 0;
  return f;
}

/// The oracle for every face of `path` (the bridge's reading: the same faces, the same order).
std::vector<OracleFace> oracle(const std::string& path, const glm::dvec3& dir, unsigned seed) {
  const auto loaded = sv::occ::detail::loadStep(path, {});
  EXPECT_TRUE(loaded.status == sv::occ::ReadStatus::Ok) << loaded.message;
  const TopoDS_Shape& shape = loaded.shape;
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  const double diag = std::sqrt(box.SquareExtent());
  IntCurvesFace_ShapeIntersector inter;
  inter.Load(shape, 1e-7 * diag);
  const gp_Dir d(dir.x, dir.y, dir.z);
  std::mt19937 rng(seed);
  std::vector<OracleFace> out;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face face = TopoDS::Face(ex.Current());
    // The coarse grid first; the fine one where its error bound is too wide.
    OracleFace f = sampleFace(face, kGridCoarse, inter, d, diag, rng);
    if (f.sigmaBound > kFractionTol / kSigmas) f = sampleFace(face, kGrid, inter, d, diag, rng);
    f.areaUncertainty = areaUncertainty(face);
    out.push_back(f);
  }
  return out;
}

/// Run `access` on path with the direction and compare every face with the oracle; returns the report.
nlohmann::json checkAgainstOracle(const std::string& path, const glm::dvec3& dir, const std::string& tag) {
  const std::string out = folder() + "/" + tag + "_access.step", rep = folder() + "/" + tag + "_access.json";
  char spec[128];
  std::snprintf(spec, sizeof spec, "%.17g,%.17g,%.17g", dir.x, dir.y, dir.z);
  const Outcome o = sv::test::runShadowvol("access " + sv::test::quoted(path) + " --dir " + spec + " -o " +
                                                sv::test::quoted(out) + " --report " + sv::test::quoted(rep));
  EXPECT_EQ(o.code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
  const std::vector<OracleFace> truth = oracle(path, glm::normalize(dir), 12345u);
  EXPECT_LE(r["faces"].size(), truth.size());  // a face repeated in the shape is reported once
  for (const auto& f : r["faces"]) {
    const size_t i = f["index"].get<size_t>() - 1;
    if (i >= truth.size()) { ADD_FAILURE() << "face index " << i + 1; continue; }
    const double area = f["area"].get<double>();
    const double mine = area > 0 ? f["accessible_area"].get<double>() / area : 0;
    EXPECT_LE(truth[i].sigmaBound, kFractionTol / kSigmas) << tag << " face " << i + 1 << ": too few samples";
    EXPECT_NEAR(mine, truth[i].fraction, kFractionTol) << tag << " face " << i + 1 << " (" << f["class"] << ")";
    double sum = 0;
    for (const auto& p : f["pieces"]) sum += p["area"].get<double>();
    EXPECT_NEAR(sum, area, kAreaSumRel * area) << tag << " face " << i + 1 << ": pieces' areas";
  }
  // OUT.step: valid, and its faces (the part's pieces) cover the part's area.
  STEPControl_Reader reader;
  EXPECT_EQ(reader.ReadFile(out.c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  const TopoDS_Shape written = reader.OneShape();
  EXPECT_TRUE(BRepCheck_Analyzer(written).IsValid()) << tag;
  double total = 0, uncertainty = 0;
  for (const OracleFace& f : truth) uncertainty += f.areaUncertainty;
  for (TopExp_Explorer ex(written, TopAbs_FACE); ex.More(); ex.Next()) {
    GProp_GProps g;
    BRepGProp::SurfaceProperties(ex.Current(), g, 1e-10);
    total += g.Mass();
  }
  EXPECT_NEAR(total, r["total_area"].get<double>(), kAreaSumRel * r["total_area"].get<double>() + uncertainty) << tag;
  return r;
}

std::string writeShape(const TopoDS_Shape& s, const std::string& name) {
  const std::string p = folder() + "/" + name + ".step";
  STEPControl_Writer w;
  w.Transfer(s, STEPControl_AsIs);
  EXPECT_EQ(w.Write(p.c_str()), IFSelect_RetDone);
  return p;
}

TEST(Access, SphereIsExactlyHalfAccessible) {
  const double r = 1.5;
  const std::string p = writeShape(BRepPrimAPI_MakeSphere(r).Shape(), "sphere");
  const nlohmann::json rep = checkAgainstOracle(p, {0.3, -0.2, -1}, "sphere");
  EXPECT_NEAR(rep["accessible_area"].get<double>(), 2 * M_PI * r * r, kHalfRel * 4 * M_PI * r * r);
}

TEST(Access, BoxFacesTowardTheToolAreAccessible) {
  const std::string p = writeShape(BRepPrimAPI_MakeBox(2, 3, 1).Shape(), "box");
  const nlohmann::json rep = checkAgainstOracle(p, {-1, -0.5, -2}, "box");
  // d = (−1, −0.5, −2) reaches the faces x = 2 (3 × 1), y = 3 (2 × 1) and z = 1 (2 × 3).
  EXPECT_NEAR(rep["accessible_area"].get<double>(), 3 * 1 + 2 * 1 + 2 * 3, kExactRel * 11);
}

TEST(Access, PartWithUndercut) { checkAgainstOracle(SV_SAMPLES_DIR "/part_undercut.step", {0.05, 0.03, -1}, "part_undercut"); }

TEST(Access, PartWithoutUndercut) { checkAgainstOracle(SV_SAMPLES_DIR "/part_draft.step", {0.05, 0.03, -1}, "part_draft"); }

TEST(Access, PartFromTheSide) { checkAgainstOracle(SV_SAMPLES_DIR "/part_draft.step", {1, 0, -0.2}, "part_draft_side"); }

/// The pawn stands on its slab: its base circle lies on the slab's top, so the footprint's edge is
/// a cut line on the slab (the contour lies on another face).
TEST(Access, PawnStandingOnItsSlab) { checkAgainstOracle(SV_SAMPLES_DIR "/pawn.step", {0.3, 0.5, -0.8}, "pawn"); }

TEST(Access, TorusSphere) { checkAgainstOracle(SV_SAMPLES_DIR "/torus_sphere.step", {0.3, 0.5, -0.8}, "torus_sphere"); }

TEST(Access, MouldOfThePartWithUndercut) {
  const std::string out = folder() + "/mould.step", rep = folder() + "/mould.json";
  const Outcome o = sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_undercut.step --dir 0.05,0.03,-1 --mould -o " +
                                                sv::test::quoted(out) + " --report " + sv::test::quoted(rep));
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
  // The oracle of the undercut: front-facing to d or −d, reachable from neither.
  const auto a = oracle(SV_SAMPLES_DIR "/part_undercut.step", glm::normalize(glm::dvec3(0.05, 0.03, -1)), 7u);
  const auto b = oracle(SV_SAMPLES_DIR "/part_undercut.step", -glm::normalize(glm::dvec3(0.05, 0.03, -1)), 7u);
  double undercut = 0;
  for (const auto& f : r["faces"]) {
    const size_t i = f["index"].get<size_t>() - 1;
    const double area = f["area"].get<double>();
    // Accessible from d and from −d exclude each other on a non-edge-on face: the undercut
    // fraction is 1 − a − b.
    const double truth = 1 - a[i].fraction - b[i].fraction;
    const double mine = f["areas_by_class"].contains("undercut") ? f["areas_by_class"]["undercut"].get<double>() / area : 0;
    EXPECT_NEAR(mine, truth, kUndercutTol) << "face " << i + 1;
    undercut += mine * area;
  }
  EXPECT_GT(r["undercut_area"].get<double>(), 0);
  EXPECT_NEAR(r["undercut_area"].get<double>(), undercut, kExactRel * r["total_area"].get<double>());
}

TEST(Access, BadInput) {
  const std::string out = folder() + "/bad.step";
  std::filesystem::remove(out);
  EXPECT_EQ(sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_draft.step --dir 0,0,0 -o " + out).code, 2);
  EXPECT_EQ(sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_draft.step --dir nan,0,1 -o " + out).code, 2);
  EXPECT_EQ(sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_draft.step -o " + out).code, 2);
  EXPECT_EQ(sv::test::runShadowvol("access /nonexistent.step --dir 0,0,-1 -o " + out).code, 3);
  EXPECT_EQ(sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_draft.step --dir 0,0,-1 -o /nonexistent/x.step").code, 5);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace

namespace {

/// Three parts of ../shared/data/step (issue #7's acceptance; label `real`, the Release pass).
TEST(AccessReal, T20Data) { checkAgainstOracle(SV_SHARED_STEP_DIR "/t20_data.step", {0.3, 0.5, -0.8}, "t20_data"); }
TEST(AccessReal, MamboS34) { checkAgainstOracle(SV_SHARED_STEP_DIR "/mambo_s34.step", {0.3, 0.5, -0.8}, "mambo_s34"); }
TEST(AccessReal, Wrenchnut) { checkAgainstOracle(SV_SHARED_STEP_DIR "/wrenchnut.stp", {0.3, 0.5, -0.8}, "wrenchnut"); }

}  // namespace

namespace {

/// --search on the drafted part: pulled along its draft axis (z) nothing is an undercut, and
/// that candidate ranks first; the written part is that candidate's.
TEST(Access, SearchFindsTheDraftAxis) {
  const std::string out = folder() + "/search.step", rep = folder() + "/search.json";
  const Outcome o = sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_draft.step --search -o " + sv::test::quoted(out) +
                                           " --report " + sv::test::quoted(rep));
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
  ASSERT_GE(r["search"].size(), 3u);
  const auto& best = r["search"][0];
  EXPECT_NEAR(std::abs(best["direction"][2].get<double>()), 1.0, kExactRel);
  EXPECT_LE(best["undercut_area"].get<double>(), kExactRel * r["total_area"].get<double>());
  for (size_t k = 1; k < r["search"].size(); ++k)
    EXPECT_GE(r["search"][k]["undercut_area"].get<double>(), best["undercut_area"].get<double>());
  EXPECT_EQ(r["mode"], "mould");
  EXPECT_DOUBLE_EQ(r["undercut_area"].get<double>(), best["undercut_area"].get<double>());
}

}  // namespace

namespace {

/// Every file of ../shared/data/step through `access`: a result (exit 0, or 4 with the faces
/// not finished reported) with a valid report, or a one-line error with exit 3 and no output.
TEST(AccessFiles, EveryRealFileGivesAResultOrAClearError) {
  const std::filesystem::path dir(SV_SHARED_STEP_DIR);
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " not present";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".step" && ext != ".stp") continue;
    ++files;
    const std::string tag = entry.path().stem().string();
    const std::string out = folder() + "/" + tag + "_every.step", rep = folder() + "/" + tag + "_every.json";
    std::filesystem::remove(out);
    const Outcome o = sv::test::runShadowvol("access " + sv::test::quoted(entry.path().string()) + " --dir 0.3,0.5,-0.8 -o " +
                                             sv::test::quoted(out) + " --report " + sv::test::quoted(rep));
    if (o.code == 0 || o.code == 4) {
      EXPECT_TRUE(std::filesystem::exists(out)) << tag;
      const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
      EXPECT_GT(r["total_area"].get<double>(), 0) << tag;
      EXPECT_LE(r["accessible_area"].get<double>(), r["total_area"].get<double>() * (1 + kExactRel)) << tag;
    } else {
      EXPECT_EQ(o.code, 3) << tag << ": " << o.err;
      EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << tag << ": " << o.err;
      EXPECT_NE(o.err.find(entry.path().filename().string()), std::string::npos) << tag << ": " << o.err;
      EXPECT_FALSE(std::filesystem::exists(out)) << tag;
    }
  }
  EXPECT_GT(files, 0);
}

}  // namespace
