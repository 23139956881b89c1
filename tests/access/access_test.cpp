/// \file access_test.cpp
/// `shadowvol access` against an independent oracle: area-weighted random samples on every
/// face, each classified by the definition (n·d < 0 and the ray p − t·d, t > 0, meets the part
/// nowhere else) on the part as read; the per-face accessible fractions of the report must match
/// within kFractionTol (absolute).
///
/// The oracle (mesh_oracle.h): rays against a fine BRepMesh triangulation of the part in a BVH
/// of our own, the few ambiguous samples re-tested with OpenCASCADE's ray intersector; that
/// intersector alone (OcctRayOracle, ~30-100x slower) is its reference in AccessOracles.*.
///
/// Sampling: a jittered grid × grid grid (64, or 160 where 64 does not give the confidence)
/// over the face's uv bounds (one uniform point per
/// cell), points outside the trim dropped, each weighted by |Su × Sv| (stratified importance
/// sampling, seeded). Only cells that the class boundary crosses have a non-zero variance
/// (at most 1/4), so the standard error is at most 0.5·sqrt(Σ_boundary w²)/Σw, taking as
/// boundary cells those next to a cell of the other class; the test checks that this bound
/// is at most kFractionTol / kSigmas: a confidence of at least 99.9 % (3.3σ two-sided) per
/// face (boundary features narrower than a cell aside).
///
/// AccessExact*: analytic answers through the command (kAnalyticRel). AccessSweep.Part/*: every
/// sample and real part × 9 directions (six axis pulls, three oblique), one gtest per part, a
/// table per part on stdout.
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Builder.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Ax2.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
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
#include <TopoDS_Face.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopExp.hxx>
#include <gp_Lin.hxx>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cli_runner.h"
#include "mesh_oracle.h"
#include "shared_step_dir.h"
#include "step_loading.h"

namespace {

using sv::test::OracleFace;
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
/// The undercut fraction combines two oracles (1 − a − b): their tolerances add.
constexpr double kUndercutTol = 2 * kFractionTol;
/// Sums and exact areas (sums of reported numbers, plane areas), relative.
constexpr double kExactRel = 1e-9;
/// The sphere: exactly half of its area is accessible (relative).
constexpr double kHalfRel = 1e-6;
/// Analytic areas through the command (relative).
constexpr double kAnalyticRel = 1e-6;
constexpr unsigned kSeed = 12345u;

std::string folder() {
  const std::string f = sv::test::cliFolder() + "/access";
  std::filesystem::create_directories(f);
  return f;
}

/// A part as the bridge reads it, with its samples and its mesh oracle (built once, any number
/// of directions).
struct PartOracle {
  explicit PartOracle(const std::string& path) : loaded(sv::occ::detail::loadStep(path, {})), sampler(loaded.shape, kSeed) {
    EXPECT_TRUE(loaded.status == sv::occ::ReadStatus::Ok) << loaded.message;
    mesh = std::make_unique<sv::test::MeshOracle>(sampler, sv::test::MeshOracle::Options{});
  }
  std::vector<OracleFace> run(const glm::dvec3& dir) {
    const glm::dvec3 u = glm::normalize(dir);
    return mesh->run(gp_Dir(u.x, u.y, u.z), kGridCoarse, kGrid, kFractionTol / kSigmas);
  }
  sv::occ::detail::LoadedStep loaded;
  sv::test::FaceSampler sampler;
  std::unique_ptr<sv::test::MeshOracle> mesh;
};

std::string dirSpec(const glm::dvec3& dir) {
  char spec[128];
  std::snprintf(spec, sizeof spec, "%.17g,%.17g,%.17g", dir.x, dir.y, dir.z);
  return spec;
}

struct AccessRun {
  bool ok = false;  ///< exit 0 and a report
  int code = -1;
  std::string err, out, report;
  nlohmann::json r;
};

/// `shadowvol access path --dir dir -o OUT --report R [extra]`, killed after `hardLimitS` seconds
/// (coreutils timeout: exit 124) when that is positive.
AccessRun runAccess(const std::string& path, const glm::dvec3& dir, const std::string& tag, const std::string& extra = "",
                    int hardLimitS = 0) {
  AccessRun x;
  x.out = folder() + "/" + tag + "_access.step";
  x.report = folder() + "/" + tag + "_access.json";
  std::filesystem::remove(x.out);
  std::filesystem::remove(x.report);
  const std::string args = "access " + sv::test::quoted(path) + " --dir " + dirSpec(dir) + " -o " + sv::test::quoted(x.out) +
                           " --report " + sv::test::quoted(x.report) + (extra.empty() ? "" : " " + extra);
  Outcome o;
  if (hardLimitS > 0) {
    const std::string so = folder() + "/" + tag + "_stdout.txt", se = folder() + "/" + tag + "_stderr.txt";
    const std::string cmd = "timeout -k 10 " + std::to_string(hardLimitS) + " '" SHADOWVOL_EXE "' " + args + " >'" + so + "' 2>'" + se + "'";
    const int status = std::system(cmd.c_str());
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.err = sv::test::slurp(se);
  } else {
    o = sv::test::runShadowvol(args);
  }
  x.code = o.code;
  x.err = o.err;
  if (o.code == 0 && std::filesystem::exists(x.report)) {
    x.r = nlohmann::json::parse(sv::test::slurp(x.report));
    x.ok = true;
  }
  return x;
}

/// OpenCASCADE's area of a shape's faces (BRepGProp at 1e-10) and the spread of its quadrature:
/// Σ |area at 1e-10 − area at 1e-12| over the faces. On patches with collapsed edges (the
/// teapot's lid and spout) its stated error is 1e-10 while the two precisions differ by 1e-3 of
/// a face — and a 1e-5 BRepMesh of those faces agrees with the report's areas, not with it — so
/// the spread is the oracle's own uncertainty in the check of the written total.
struct QuadratureArea {
  double area = 0, spread = 0;
};
QuadratureArea quadratureArea(const TopoDS_Shape& shape) {
  QuadratureArea q;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    GProp_GProps coarse, fine;
    BRepGProp::SurfaceProperties(ex.Current(), coarse, 1e-10);
    BRepGProp::SurfaceProperties(ex.Current(), fine, 1e-12);
    q.area += coarse.Mass();
    q.spread += std::abs(coarse.Mass() - fine.Mass());
  }
  return q;
}

/// Every face's pieces against the face's area (kAreaSumRel), OUT.step valid and covering the total.
void checkPiecesAndOutput(const AccessRun& x, const std::string& tag, double uncertainty) {
  for (const auto& f : x.r["faces"]) {
    const double area = f["area"].get<double>();
    double sum = 0;
    for (const auto& p : f["pieces"]) sum += p["area"].get<double>();
    EXPECT_NEAR(sum, area, kAreaSumRel * area) << tag << " face " << f["index"] << ": pieces' areas";
  }
  STEPControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(x.out.c_str()), IFSelect_RetDone) << tag;
  reader.TransferRoots();
  const TopoDS_Shape written = reader.OneShape();
  EXPECT_TRUE(BRepCheck_Analyzer(written).IsValid()) << tag << ": OUT.step not valid under BRepCheck_Analyzer";
  const QuadratureArea total = quadratureArea(written);
  EXPECT_NEAR(total.area, x.r["total_area"].get<double>(),
              kAreaSumRel * x.r["total_area"].get<double>() + uncertainty + total.spread)
      << tag;
}

struct Check {
  AccessRun run;
  double worst = 0;  ///< largest |report − oracle| over the faces
  int worstFace = 0, compared = 0;
};

/// Run `access` on path with the direction and compare every face with the mesh oracle (of
/// `part` when given, else built here).
Check checkAgainstOracle(const std::string& path, const glm::dvec3& dir, const std::string& tag, PartOracle* part = nullptr,
                         const std::string& extra = "", int hardLimitS = 0) {
  Check c;
  c.run = runAccess(path, dir, tag, extra, hardLimitS);
  EXPECT_EQ(c.run.code, 0) << tag << ": " << c.run.err;
  if (!c.run.ok) return c;
  const nlohmann::json& r = c.run.r;
  std::unique_ptr<PartOracle> own;
  if (!part) part = (own = std::make_unique<PartOracle>(path)).get();
  const std::vector<OracleFace> truth = part->run(dir);
  EXPECT_LE(r["faces"].size(), truth.size());  // a face repeated in the shape is reported once
  for (const auto& f : r["faces"]) {
    const size_t i = f["index"].get<size_t>() - 1;
    if (i >= truth.size()) { ADD_FAILURE() << "face index " << i + 1; continue; }
    const double area = f["area"].get<double>();
    const double mine = area > 0 ? f["accessible_area"].get<double>() / area : 0;
    EXPECT_LE(truth[i].sigmaBound, kFractionTol / kSigmas) << tag << " face " << i + 1 << ": too few samples";
    EXPECT_NEAR(mine, truth[i].fraction, kFractionTol) << tag << " face " << i + 1 << " (" << f["class"] << ")";
    ++c.compared;
    if (std::abs(mine - truth[i].fraction) > c.worst) {
      c.worst = std::abs(mine - truth[i].fraction);
      c.worstFace = static_cast<int>(i + 1);
    }
  }
  double uncertainty = 0;
  for (const OracleFace& f : truth) uncertainty += f.areaUncertainty;
  checkPiecesAndOutput(c.run, tag, uncertainty);
  return c;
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
  const nlohmann::json rep = checkAgainstOracle(p, {0.3, -0.2, -1}, "sphere").run.r;
  EXPECT_NEAR(rep["accessible_area"].get<double>(), 2 * M_PI * r * r, kHalfRel * 4 * M_PI * r * r);
}

TEST(Access, BoxFacesTowardTheToolAreAccessible) {
  const std::string p = writeShape(BRepPrimAPI_MakeBox(2, 3, 1).Shape(), "box");
  const nlohmann::json rep = checkAgainstOracle(p, {-1, -0.5, -2}, "box").run.r;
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

/// The teapot along +x and +z (regression, issue #16): along +x two copies of one contour lying
/// on a trim left a zero-width sliver (an unorientable piece of face 40), along +z a traced run
/// extended to its contour's end through the air pinched a region (face 27); both wrote invalid
/// pieces (exit 4). Every face against the mesh oracle, OUT.step valid.
TEST(Access, TeapotAlongPlusXAndPlusZ) {
  PartOracle part(SV_SAMPLES_DIR "/teapot_mug.step");
  for (const glm::dvec3 d : {glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1)}) {
    const Check c = checkAgainstOracle(SV_SAMPLES_DIR "/teapot_mug.step", d, "teapot_axis", &part);
    EXPECT_EQ(c.run.err.find("not valid"), std::string::npos) << c.run.err;
  }
}

TEST(Access, MouldOfThePartWithUndercut) {
  const std::string out = folder() + "/mould.step", rep = folder() + "/mould.json";
  const Outcome o = sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_undercut.step --dir 0.05,0.03,-1 --mould -o " +
                                                sv::test::quoted(out) + " --report " + sv::test::quoted(rep));
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
  // The oracle of the undercut: front-facing to d or −d, reachable from neither.
  PartOracle part(SV_SAMPLES_DIR "/part_undercut.step");
  const auto a = part.run(glm::dvec3(0.05, 0.03, -1));
  const auto b = part.run(-glm::dvec3(0.05, 0.03, -1));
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

/// OUT.step opens in FreeCAD 0.20 both ways users open it: Part.read (the plugin's path) and
/// Import.insert (File > Open; it crashed on the edge compounds of parting lines, which now go to
/// their own file), with every piece a valid face; the parting-line file reads back too.
TEST(Access, OutputOpensInFreeCad) {
  if (std::system("command -v freecadcmd >/dev/null 2>&1") != 0) GTEST_SKIP() << "freecadcmd is not on PATH (Debian package freecad)";
  const std::string out = folder() + "/freecad.step", rep = folder() + "/freecad.json", lines = folder() + "/freecad_lines.step";
  const Outcome o = sv::test::runShadowvol("access " SV_SAMPLES_DIR "/part_undercut.step --dir 0,0,-1 -o " + sv::test::quoted(out) +
                                           " --report " + sv::test::quoted(rep) + " --parting-lines " + sv::test::quoted(lines));
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
  size_t pieces = 0;
  for (const auto& f : r["faces"]) pieces += f["pieces"].size();
  // (Not "freecad.py": FreeCAD imports its own module `freecad` at start-up, and the script's
  // folder comes first on its path.)
  const std::string script = folder() + "/access_fc_check.py", result = folder() + "/access_fc_check.txt",
                    log = folder() + "/access_fc_check.log";
  {
    std::ofstream py(script);
    py << "import FreeCAD, Part, Import\n"
       << "s = Part.read('" << out << "')\n"
       << "doc = FreeCAD.newDocument('t')\n"
       << "Import.insert('" << out << "', 't')\n"
       << "e = Part.read('" << lines << "')\n"
       << "open('" << result << "', 'w').write('%d %d %d %d\\n' % (len(s.Faces), 1 if s.isValid() else 0, len(doc.Objects), len(e.Edges)))\n";
  }
  std::filesystem::remove(result);
  EXPECT_EQ(std::system(("timeout 300 freecadcmd " + script + " >" + log + " 2>&1").c_str()), 0) << "see " << log;
  std::ifstream in(result);
  int faces = -1, valid = -1, objects = -1, edges = -1;
  in >> faces >> valid >> objects >> edges;
  EXPECT_EQ(faces, static_cast<int>(pieces)) << "see " << log;
  EXPECT_EQ(valid, 1);
  EXPECT_GT(objects, 0) << "Import.insert made no object (see " << log << ")";
  EXPECT_GT(edges, 0) << "no parting line read back";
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
/// The real part `name` of the real-part folder (shared_step_dir.h), or a skip naming it when
/// the folder or the file is absent (a clone on its own).
#define SV_REAL_PART(name)                      \
  SV_SKIP_WITHOUT_SHARED_STEP_FILE(name);       \
  const std::string path = sv::test::sharedStepFile(name)

TEST(AccessReal, T20Data) {
  SV_REAL_PART("t20_data.step");
  checkAgainstOracle(path, {0.3, 0.5, -0.8}, "t20_data");
}
TEST(AccessReal, MamboS34) {
  SV_REAL_PART("mambo_s34.step");
  checkAgainstOracle(path, {0.3, 0.5, -0.8}, "mambo_s34");
}
TEST(AccessReal, Wrenchnut) {
  SV_REAL_PART("wrenchnut.stp");
  checkAgainstOracle(path, {0.3, 0.5, -0.8}, "wrenchnut");
}
/// Pulled straight down: the slab under the hub has a hole touching its outer loop (face 2,
/// once one region over the hole, wholly shadowed against the oracle's 100 % accessible), and
/// the blade root's face 33 is split by a shadow whose outline passes where a silhouette and an
/// edge meet (their runs landed 0.03 apart in u: the face was one region, 0.0001 accessible
/// against 0.640).
/// Along −x a self-shadow on face 12 is bounded by a trace that converges on the face's
/// silhouette at its start; its fit dipped through the silhouette and back, face tracing went
/// round the sliver the wrong way, and the wedge was one region with the lit part (0.938
/// accessible against the oracle's 0.591).
TEST(AccessReal, WrenchnutAlongMinusX) {
  SV_REAL_PART("wrenchnut.stp");
  checkAgainstOracle(path, {-1, 0, 0}, "wrenchnut_minus_x");
}
TEST(AccessReal, EcTurbineAlongMinusZ) {
  SV_REAL_PART("ec_turbine-A.stp");
  checkAgainstOracle(path, {0, 0, -1}, "ec_turbine_A");
}
/// The slab (face 2) under an oblique pull: a shadow line's overshoot past the slab's outer
/// loop, both its ends joined to one node of that loop, was a loop edge at that node, and the
/// shadow line through it was dropped (0 % shadowed against the oracle's 9.7 %).
TEST(AccessReal, EcTurbineOblique) {
  SV_REAL_PART("ec_turbine-A.stp");
  checkAgainstOracle(path, glm::normalize(glm::dvec3(-0.6, 0.2, -0.75)), "ec_turbine_A_oblique");
}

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
  SV_SKIP_WITHOUT_SHARED_STEP();
  int files = 0;
  for (const std::string& file : sv::test::sharedStepFiles()) {
    const std::filesystem::path part(file);
    ++files;
    const std::string tag = part.stem().string();
    const std::string out = folder() + "/" + tag + "_every.step", rep = folder() + "/" + tag + "_every.json";
    std::filesystem::remove(out);
    const Outcome o = sv::test::runShadowvol("access " + sv::test::quoted(part.string()) + " --dir 0.3,0.5,-0.8 -o " +
                                             sv::test::quoted(out) + " --report " + sv::test::quoted(rep));
    if (o.code == 0 || o.code == 4) {
      EXPECT_TRUE(std::filesystem::exists(out)) << tag;
      const nlohmann::json r = nlohmann::json::parse(sv::test::slurp(rep));
      EXPECT_GT(r["total_area"].get<double>(), 0) << tag;
      EXPECT_LE(r["accessible_area"].get<double>(), r["total_area"].get<double>() * (1 + kExactRel)) << tag;
    } else {
      EXPECT_EQ(o.code, 3) << tag << ": " << o.err;
      EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << tag << ": " << o.err;
      EXPECT_NE(o.err.find(part.filename().string()), std::string::npos) << tag << ": " << o.err;
      EXPECT_FALSE(std::filesystem::exists(out)) << tag;
    }
  }
  EXPECT_GT(files, 0);
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// The mesh oracle against the OCCT-ray oracle, face by face, on the same samples (label "slow":
// the OCCT rays take minutes).

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void compareOracles(const std::string& path, const glm::dvec3& dir, const std::string& tag,
                    const sv::test::MeshOracle::Options& options = {}) {
  const glm::dvec3 u = glm::normalize(dir);
  const gp_Dir d(u.x, u.y, u.z);
  // Two readings and two samplers with the same seed: the same faces and the same sample points,
  // each oracle timed from the reading on (sampling included).
  auto t0 = std::chrono::steady_clock::now();
  const auto a = sv::occ::detail::loadStep(path, {});
  ASSERT_TRUE(a.status == sv::occ::ReadStatus::Ok) << a.message;
  sv::test::FaceSampler sa(a.shape, kSeed);
  sv::test::OcctRayOracle occt(sa);
  const std::vector<OracleFace> ref = occt.run(d, kGridCoarse, kGrid, kFractionTol / kSigmas);
  const double occtS = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  const auto b = sv::occ::detail::loadStep(path, {});
  ASSERT_TRUE(b.status == sv::occ::ReadStatus::Ok) << b.message;
  sv::test::FaceSampler sb(b.shape, kSeed);
  sv::test::MeshOracle mesh(sb, options);
  const std::vector<OracleFace> got = mesh.run(d, kGridCoarse, kGrid, kFractionTol / kSigmas);
  const double meshS = secondsSince(t0);
  // Again on the warm sampler: the classification alone.
  t0 = std::chrono::steady_clock::now();
  const size_t retestsBefore = mesh.stats().retests, raysBefore = mesh.stats().rays, offsetBefore = mesh.stats().offsetRays, grazingBefore = mesh.stats().grazingRetests;
  const std::vector<OracleFace> again = mesh.run(d, kGridCoarse, kGrid, kFractionTol / kSigmas);
  const double meshClassifyS = secondsSince(t0);
  ASSERT_EQ(ref.size(), got.size());
  double worst = 0;
  size_t worstFace = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(got[i].fraction, ref[i].fraction, kFractionTol) << tag << " face " << i + 1;
    EXPECT_EQ(again[i].fraction, got[i].fraction) << tag << " face " << i + 1 << ": not deterministic";
    if (std::abs(got[i].fraction - ref[i].fraction) >= worst) {
      worst = std::abs(got[i].fraction - ref[i].fraction);
      worstFace = i + 1;
    }
  }
  const auto& st = mesh.stats();
  std::printf("[oracles] %-14s d=(%.3g,%.3g,%.3g) faces %zu  worst |mesh-occt| %.5f (face %zu)\n"
              "          OCCT: %.1f s, %zu rays (%.2f ms/ray)  mesh: %.2f s end to end (mesh %.0f ms, bvh %.0f ms, "
              "%zu triangles, max deflection %.3g = %.2g diag), %.2f s classifying %zu samples (%zu offset rays, %zu OCCT re-tests, %zu of them grazing)\n"
              "          speed-up: %.0fx end to end, %.0fx classifying\n",
              tag.c_str(), u.x, u.y, u.z, ref.size(), worst, worstFace, occtS, occt.rays(), 1e3 * occtS / std::max<size_t>(1, occt.rays()),
              meshS, st.meshMs, st.bvhMs, st.triangles, st.maxDeflection, st.maxDeflection / sb.diagonal(), meshClassifyS,
              st.rays - raysBefore, st.offsetRays - offsetBefore, st.retests - retestsBefore, st.grazingRetests - grazingBefore, occtS / meshS, occtS / std::max(1e-9, meshClassifyS));
}

TEST(AccessOracles, PartUndercutTilted) { compareOracles(SV_SAMPLES_DIR "/part_undercut.step", {0.05, 0.03, -1}, "part_undercut"); }
TEST(AccessOracles, PartUndercutDown) { compareOracles(SV_SAMPLES_DIR "/part_undercut.step", {0, 0, -1}, "part_undercut"); }
TEST(AccessOracles, Pawn) { compareOracles(SV_SAMPLES_DIR "/pawn.step", {0.3, 0.5, -0.8}, "pawn"); }
TEST(AccessOracles, TeapotMug) { compareOracles(SV_SAMPLES_DIR "/teapot_mug.step", {0.3, 0.5, -0.8}, "teapot_mug"); }
/// By hand: SV_ORACLE_PART=path SV_ORACLE_DIR=x,y,z [SV_ORACLE_DEFLECTION=rel] [SV_ORACLE_NO_RETEST=1]
/// access_tests --gtest_also_run_disabled_tests --gtest_filter=AccessOracles.DISABLED_FromTheEnvironment
/// (how the mesh oracle's deflection was chosen).
TEST(AccessOracles, DISABLED_FromTheEnvironment) {
  const char* part = std::getenv("SV_ORACLE_PART");
  const char* dir = std::getenv("SV_ORACLE_DIR");
  if (!part || !dir) GTEST_SKIP() << "SV_ORACLE_PART and SV_ORACLE_DIR not set";
  glm::dvec3 d;
  ASSERT_EQ(std::sscanf(dir, "%lf,%lf,%lf", &d.x, &d.y, &d.z), 3);
  sv::test::MeshOracle::Options options;
  if (const char* e = std::getenv("SV_ORACLE_DEFLECTION")) options.deflectionRel = std::atof(e);
  if (std::getenv("SV_ORACLE_NO_RETEST")) options.occtRetest = false;
  if (std::getenv("SV_ORACLE_NO_FAT")) options.fatRay = false;
  if (std::getenv("SV_ORACLE_NO_GRAZING")) options.grazing = false;
  std::printf("[oracles] mesh deflection %g diag, OCCT re-tests %s\n", options.deflectionRel, options.occtRetest ? "on" : "off");
  if (std::getenv("SV_ORACLE_MESH_ONLY")) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto l = sv::occ::detail::loadStep(part, {});
    sv::test::FaceSampler sb(l.shape, kSeed);
    sv::test::MeshOracle mesh(sb, options);
    const glm::dvec3 u = glm::normalize(d);
    mesh.run(gp_Dir(u.x, u.y, u.z), kGridCoarse, kGrid, kFractionTol / kSigmas);
    const auto& st = mesh.stats();
    std::printf("[oracles] mesh only: %.2f s (mesh %.0f ms), %zu samples, %zu offset rays, %zu re-tests (%zu grazing)\n",
                secondsSince(t0), st.meshMs, st.rays, st.offsetRays, st.retests, st.grazingRetests);
    return;
  }
  compareOracles(part, d, std::filesystem::path(part).stem().string(), options);
}

/// By hand (SV_ORACLE_PART, SV_ORACLE_DIR as above): the coarse-grid samples the two oracles
/// classify differently, with the mesh ray's hit.
TEST(AccessOracles, DISABLED_Disagreements) {
  const char* part = std::getenv("SV_ORACLE_PART");
  const char* dir = std::getenv("SV_ORACLE_DIR");
  if (!part || !dir) GTEST_SKIP() << "SV_ORACLE_PART and SV_ORACLE_DIR not set";
  glm::dvec3 v;
  ASSERT_EQ(std::sscanf(dir, "%lf,%lf,%lf", &v.x, &v.y, &v.z), 3);
  v = glm::normalize(v);
  const gp_Dir d(v.x, v.y, v.z);
  const auto a = sv::occ::detail::loadStep(part, {});
  sv::test::FaceSampler sa(a.shape, kSeed);
  sv::test::OcctRayOracle occt(sa);
  const auto b = sv::occ::detail::loadStep(part, {});
  sv::test::FaceSampler sb(b.shape, kSeed);
  sv::test::MeshOracle mesh(sb, {});
  int shown = 0;
  for (size_t k = 0; k < sa.size(); ++k) {
    const auto& S = sa.samples(k, kGridCoarse);
    int diff = 0;
    for (const auto& s : S.samples) {
      if (!(s.n.Dot(d) < -sv::test::kFacing)) continue;
      const bool o = occt.blocked(s, d), m = mesh.blocked(k, s, d);
      if (o == m) continue;
      ++diff;
      const auto& L = mesh.lastRay();
      double ot = 0;
      int of = 0;
      if (o) {
        auto& I = occt.intersector();
        ot = I.WParameter(1);
        for (size_t j = 0; j < sa.size(); ++j)
          if (sa.face(j).IsSame(I.Face(1))) of = static_cast<int>(j + 1);
        const gp_Pnt hp = I.Pnt(1);
        BRepExtrema_DistShapeShape dist(BRepBuilderAPI_MakeVertex(hp).Vertex(), I.Face(1));
        std::printf("  occt hit face %d at t %.6g (%d points) state %d, uv %.6g %.6g, distance to the face %.3g\n", of, ot,
                    I.NbPnt(), static_cast<int>(I.State(1)), I.UParameter(1), I.VParameter(1), dist.IsDone() ? dist.Value() : -1.0);
        const auto nn = mesh.nearestNode(hp);
        std::printf("  hit (%.6g %.6g %.6g): nearest mesh node of face %d at %.4g\n", hp.X(), hp.Y(), hp.Z(), nn.first, nn.second);
      }
      if (shown++ < 40)
        std::printf("face %zu p (%.6g %.6g %.6g) n (%.4f %.4f %.4f) n.d %.4f occt %d mesh %d (hit face %d t %.6g h %.3g amb %d)\n",
                    k + 1, s.p.X(), s.p.Y(), s.p.Z(), s.n.X(), s.n.Y(), s.n.Z(), s.n.Dot(d), o, m, L.hitFace + 1, L.t, L.h,
                    L.ambiguous);
    }
    if (diff) std::printf("face %zu: %d of %zu samples differ\n", k + 1, diff, S.samples.size());
  }
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// Exact cases through the command: analytic accessible areas (kAnalyticRel).

/// The report's face of `index` (1-based), or null.
const nlohmann::json* reportFace(const nlohmann::json& r, int index) {
  for (const auto& f : r["faces"])
    if (f["index"].get<int>() == index) return &f;
  return nullptr;
}

/// Per face of the shape at `path` (the bridge's reading): outward normal at the uv centre and
/// area; used to name the faces the analytic answers are about.
struct FaceInfo {
  gp_Dir n;
  gp_Pnt c;
  double area = 0;
  GeomAbs_SurfaceType type = GeomAbs_OtherSurface;
};
std::vector<FaceInfo> faceInfo(const std::string& path) {
  const auto loaded = sv::occ::detail::loadStep(path, {});
  EXPECT_TRUE(loaded.status == sv::occ::ReadStatus::Ok) << loaded.message;
  std::vector<FaceInfo> out;
  for (TopExp_Explorer ex(loaded.shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face face = TopoDS::Face(ex.Current());
    FaceInfo fi;
    GProp_GProps g;
    BRepGProp::SurfaceProperties(face, g, 1e-10);
    fi.area = g.Mass();
    fi.c = g.CentreOfMass();
    double u0, u1, v0, v1;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    BRepAdaptor_Surface s(face);
    fi.type = s.GetType();
    BRepLProp_SLProps p(s, (u0 + u1) / 2, (v0 + v1) / 2, 1, 1e-12);
    if (p.IsNormalDefined()) {
      fi.n = p.Normal();
      if (face.Orientation() == TopAbs_REVERSED) fi.n.Reverse();
    }
    out.push_back(fi);
  }
  return out;
}

/// The command on path along dir: total accessible area `expected`, and per face `perFace(i,
/// info)` (the face's expected accessible area), within kAnalyticRel of the face's area (and of
/// the total for the total).
void checkExact(const std::string& path, const glm::dvec3& dir, const std::string& tag, double expected,
                const std::function<double(size_t, const FaceInfo&)>& perFace) {
  const AccessRun x = runAccess(path, dir, tag);
  ASSERT_EQ(x.code, 0) << tag << ": " << x.err;
  ASSERT_TRUE(x.ok) << tag;
  const double total = x.r["total_area"].get<double>();
  EXPECT_NEAR(x.r["accessible_area"].get<double>(), expected, kAnalyticRel * total) << tag << ": accessible area";
  const std::vector<FaceInfo> info = faceInfo(path);
  for (size_t i = 0; i < info.size(); ++i) {
    const nlohmann::json* f = reportFace(x.r, static_cast<int>(i + 1));
    if (!f) { ADD_FAILURE() << tag << ": face " << i + 1 << " not in the report"; continue; }
    const double want = perFace(i, info[i]);
    EXPECT_NEAR((*f)["accessible_area"].get<double>(), want, kAnalyticRel * std::max(info[i].area, expected))
        << tag << " face " << i + 1 << " (area " << info[i].area << ", n " << info[i].n.X() << "," << info[i].n.Y() << ","
        << info[i].n.Z() << ")";
  }
  checkPiecesAndOutput(x, tag, 0);
}

struct AxisPull {
  const char* name;
  glm::dvec3 d;
};
const AxisPull kAxes[] = {{"px", {1, 0, 0}}, {"nx", {-1, 0, 0}}, {"py", {0, 1, 0}},
                          {"ny", {0, -1, 0}}, {"pz", {0, 0, 1}}, {"nz", {0, 0, -1}}};

void PrintTo(const AxisPull& a, std::ostream* os) { *os << a.name; }

class AccessExactBox : public ::testing::TestWithParam<AxisPull> {};

/// The box 2 × 3 × 1 pulled along an axis: the one face facing the tool is accessible, its
/// opposite faces away, the four walls are edge-on (n·d = 0: not accessible).
TEST_P(AccessExactBox, OneFaceFacesTheTool) {
  const AxisPull& a = GetParam();
  const std::string p = writeShape(BRepPrimAPI_MakeBox(2, 3, 1).Shape(), "exact_box");
  const gp_Dir d(a.d.x, a.d.y, a.d.z);
  // The face facing the tool: n = −d; its area: the product of the two other extents.
  const double ext[3] = {2, 3, 1};
  int axis = a.d.x != 0 ? 0 : a.d.y != 0 ? 1 : 2;
  const double want = ext[(axis + 1) % 3] * ext[(axis + 2) % 3];
  checkExact(p, a.d, std::string("exact_box_") + a.name, want,
             [&](size_t, const FaceInfo& f) { return f.n.Dot(d) < -0.5 ? want : 0.0; });
}
INSTANTIATE_TEST_SUITE_P(Axes, AccessExactBox, ::testing::ValuesIn(kAxes),
                         [](const ::testing::TestParamInfo<AxisPull>& i) { return std::string(i.param.name); });

std::string cylinderPath() { return writeShape(BRepPrimAPI_MakeCylinder(0.7, 2).Shape(), "exact_cylinder"); }

/// Cylinder r = 0.7, h = 2 under ±z: the cap facing the tool (πr²); the lateral face edge-on.
TEST(AccessExact, CylinderUnderPlusZ) {
  const double r = 0.7;
  checkExact(cylinderPath(), {0, 0, 1}, "exact_cyl_pz", M_PI * r * r, [&](size_t, const FaceInfo& f) {
    return f.type == GeomAbs_Plane && f.n.Z() < -0.5 ? M_PI * r * r : 0.0;
  });
}
TEST(AccessExact, CylinderUnderMinusZ) {
  const double r = 0.7;
  checkExact(cylinderPath(), {0, 0, -1}, "exact_cyl_nz", M_PI * r * r, [&](size_t, const FaceInfo& f) {
    return f.type == GeomAbs_Plane && f.n.Z() > 0.5 ? M_PI * r * r : 0.0;
  });
}
/// Under +x: the half x < 0 of the lateral face (πrh); the caps edge-on.
TEST(AccessExact, CylinderUnderPlusX) {
  const double r = 0.7, h = 2;
  checkExact(cylinderPath(), {1, 0, 0}, "exact_cyl_px", M_PI * r * h,
             [&](size_t, const FaceInfo& f) { return f.type == GeomAbs_Cylinder ? M_PI * r * h : 0.0; });
}

/// The sphere r = 1.5 under (0, 0, −1): its upper half (kHalfRel).
TEST(AccessExact, SphereUnderMinusZ) {
  const double r = 1.5;
  const std::string p = writeShape(BRepPrimAPI_MakeSphere(r).Shape(), "exact_sphere");
  const AccessRun x = runAccess(p, {0, 0, -1}, "exact_sphere");
  ASSERT_EQ(x.code, 0) << x.err;
  ASSERT_TRUE(x.ok);
  EXPECT_NEAR(x.r["accessible_area"].get<double>(), 2 * M_PI * r * r, kHalfRel * 4 * M_PI * r * r);
  checkPiecesAndOutput(x, "exact_sphere", 0);
}

/// A torus (R = 2, r = 0.5, axis z) pulled across its axis: its silhouettes are four iso-lines
/// — the top and bottom circles and two meridians — crossing each other and both seams of the
/// converted surface; the outer half facing the tool is reachable, r·π·(R·π + 2r), the inner
/// half facing it is hidden by the tube (the regions across the seams were merged once).
TEST(AccessExact, TorusAcrossItsAxis) {
  const double R = 2, r = 0.5;
  const std::string p = writeShape(BRepPrimAPI_MakeTorus(R, r).Shape(), "exact_torus");
  for (const glm::dvec3& d : {glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0)}) {
    const AccessRun x = runAccess(p, d, "exact_torus");
    ASSERT_EQ(x.code, 0) << x.err;
    ASSERT_TRUE(x.ok);
    const double whole = 4 * M_PI * M_PI * R * r;
    EXPECT_NEAR(x.r["accessible_area"].get<double>(), r * M_PI * (R * M_PI + 2 * r), kAnalyticRel * whole)
        << "direction " << d.x << "," << d.y << "," << d.z;
    checkPiecesAndOutput(x, "exact_torus", 0);
  }
}

/// A sheet over a slab: a dome (a sphere's surface from 30° below its equator to its pole, r = 1
/// centred at height 2, no solid, its normal turned inwards as a sheet's may be) pulled along
/// −z. Its equator is a
/// silhouette whose shadow side is against the face's normal; a solid's such silhouette sends
/// its rulings into the material, a sheet's through the air — they cast the dome's disc, πr²,
/// on the slab's top (2L)², which was left whole (the Utah teapot's lip and body under the same
/// pull).
TEST(AccessExact, ASheetDomeShadowsTheSlabUnderIt) {
  const double r = 1, h = 2, L = 3;
  const TopoDS_Shape half = BRepPrimAPI_MakeSphere(gp_Ax2(gp_Pnt(0, 0, h), gp_Dir(0, 0, 1)), r, -M_PI / 6, M_PI / 2).Shape();
  TopoDS_Face dome;
  for (TopExp_Explorer ex(half, TopAbs_FACE); ex.More(); ex.Next()) {
    BRepAdaptor_Surface s(TopoDS::Face(ex.Current()));
    if (s.GetType() == GeomAbs_Sphere) dome = TopoDS::Face(ex.Current());
  }
  ASSERT_FALSE(dome.IsNull());
  TopoDS_Compound scene;
  BRep_Builder b;
  b.MakeCompound(scene);
  b.Add(scene, dome.Reversed());
  b.Add(scene, BRepPrimAPI_MakeBox(gp_Pnt(-L, -L, -1), gp_Pnt(L, L, 0)).Shape());
  const std::string p = writeShape(scene, "sheet_dome");
  const AccessRun x = runAccess(p, {0, 0, -1}, "sheet_dome");
  ASSERT_EQ(x.code, 0) << x.err;
  ASSERT_TRUE(x.ok);
  double top = -1;  // the slab's top: of the two faces of area (2L)², the accessible one
  for (const auto& f : x.r["faces"])
    if (std::abs(f["area"].get<double>() - 4 * L * L) < 1e-9 * L * L) top = std::max(top, f["accessible_area"].get<double>());
  // The disc's rim is a traced run: within 1e-5 of the diagonal of the true circle (README), so
  // the area within its length times that.
  const double traced = 2 * M_PI * r * 1e-5 * x.r["diagonal"].get<double>();
  EXPECT_NEAR(top, 4 * L * L - M_PI * r * r, traced);
  checkPiecesAndOutput(x, "sheet_dome", 0);
}

/// Draft analysis at A = 10° on a sphere pulled along −z: the isocline |n̂·d̂| = sin A is the
/// circle of latitude at polar angle 90° − A, so the upper cap has draft_ok 2πr²(1 − sin A),
/// the band down to the equator draft_insufficient 2πr² sin A, the lower half draft_negative.
TEST(AccessExact, SphereDraftIsoclines) {
  const double r = 1.5, a = 10 * M_PI / 180, whole = 4 * M_PI * r * r;
  const std::string p = writeShape(BRepPrimAPI_MakeSphere(r).Shape(), "draft_sphere");
  const std::string out = folder() + "/draft_sphere_access.step", rep = folder() + "/draft_sphere_access.json";
  const Outcome o = sv::test::runShadowvol("access " + sv::test::quoted(p) + " --dir dir:0,0,-1 --draft-angle 10 -o " +
                                           sv::test::quoted(out) + " --report " + sv::test::quoted(rep));
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json d = nlohmann::json::parse(sv::test::slurp(rep))["areas_by_draft"];
  EXPECT_NEAR(d.value("draft_ok", 0.0), 2 * M_PI * r * r * (1 - std::sin(a)), kHalfRel * whole);
  EXPECT_NEAR(d.value("draft_insufficient", 0.0), 2 * M_PI * r * r * std::sin(a), kHalfRel * whole);
  EXPECT_NEAR(d.value("draft_negative", 0.0), 2 * M_PI * r * r, kHalfRel * whole);
}

/// part_undercut under (0, 0, −1): the T-slot's floor (the face of area 6 at z = 0.3, |x| < 1)
/// is seen through the neck |x| < 0.4 only: 2.4.
TEST(AccessExact, PartUndercutTSlotFloor) {
  const std::string path = SV_SAMPLES_DIR "/part_undercut.step";
  const std::vector<FaceInfo> info = faceInfo(path);
  int floor = 0;
  for (size_t i = 0; i < info.size(); ++i)
    if (info[i].type == GeomAbs_Plane && std::abs(info[i].area - 6) < 1e-9 * 6 && std::abs(info[i].c.Z() - 0.3) < 1e-9 &&
        info[i].n.Z() > 0.5)
      floor = static_cast<int>(i + 1);
  ASSERT_NE(floor, 0) << "no face of area 6 at z = 0.3 facing up";
  const AccessRun x = runAccess(path, {0, 0, -1}, "exact_tslot");
  ASSERT_EQ(x.code, 0) << x.err;
  ASSERT_TRUE(x.ok);
  const nlohmann::json* f = reportFace(x.r, floor);
  ASSERT_NE(f, nullptr);
  EXPECT_NEAR((*f)["accessible_area"].get<double>(), 2.4, kAnalyticRel * 6) << "face " << floor;
  checkPiecesAndOutput(x, "exact_tslot", 0);
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// The sweep: every part × 9 directions against the mesh oracle, one gtest per part.

struct SweepPart {
  const char* name;  ///< the test's name
  const char* file;
  bool real;  ///< in the real-part folder (shared_step_dir.h), else in the samples
  bool noShape = false;  ///< the file transfers no shape: the command must refuse it (exit 3)
};

/// The mesh oracle and the OCCT one disagree on mambo_s34 along ±x (2.2 % of faces 7 and 28) and
/// ±y (0.47 % of face 9) — not resolved (mesh_oracle.cpp): a failure there is not conclusively
/// the command's.
const SweepPart kSweepParts[] = {
    {"sample_part_undercut", "part_undercut.step", false}, {"sample_part_draft", "part_draft.step", false},
    {"sample_pawn", "pawn.step", false},                   {"sample_torus_sphere", "torus_sphere.step", false},
    {"sample_teapot_mug", "teapot_mug.step", false},       {"real_t20_data", "t20_data.step", true},
    {"real_mambo_s34", "mambo_s34.step", true},            {"real_wrenchnut", "wrenchnut.stp", true},
    {"real_linkrods", "linkrods.step", true},              {"real_ec_turbine_A", "ec_turbine-A.stp", true},
    {"real_bug29241", "bug29241.stp", true, true},
};

const glm::dvec3 kSweepDirs[] = {{1, 0, 0},        {-1, 0, 0},         {0, 1, 0},          {0, -1, 0},         {0, 0, 1},
                                 {0, 0, -1},       {0.3, 0.5, -0.8},   {-0.6, 0.2, -0.75}, {0.45, -0.7, 0.55}};

void PrintTo(const SweepPart& p, std::ostream* os) { *os << p.name; }

/// Seconds the command may take for one part and one direction in the sweep (its --timeout; the
/// process is killed 60 s later): the pawn along (−0.6, 0.2, −0.75) ran for over 20 minutes.
constexpr int kSweepTimeoutS = 300;

class AccessSweep : public ::testing::TestWithParam<SweepPart> {};

TEST_P(AccessSweep, Part) {
  const SweepPart& P = GetParam();
  if (P.real) {
    SV_SKIP_WITHOUT_SHARED_STEP_FILE(P.file);
  }
  const std::string path = P.real ? sv::test::sharedStepFile(P.file) : std::string(SV_SAMPLES_DIR) + "/" + P.file;
  if (P.noShape) {
    const AccessRun x = runAccess(path, kSweepDirs[0], std::string("sweep_") + P.name);
    EXPECT_EQ(x.code, 3) << P.file << " transfers no shape: " << x.err;
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  PartOracle part(path);
  const double oracleBuild = secondsSince(t0);
  std::string table;
  char line[256];
  std::snprintf(line, sizeof line, "[sweep] %s: %zu faces, mesh oracle %zu triangles built in %.1f s\n", P.name,
                part.sampler.size(), part.mesh->stats().triangles, oracleBuild);
  table += line;
  table += "  direction                     exit  worst |err|  face  compared   time\n";
  for (size_t k = 0; k < std::size(kSweepDirs); ++k) {
    const glm::dvec3& d = kSweepDirs[k];
    const auto t1 = std::chrono::steady_clock::now();
    const std::string tag = std::string("sweep_") + P.name + "_" + std::to_string(k);
    const Check c = checkAgainstOracle(path, d, tag, &part, "--timeout " + std::to_string(kSweepTimeoutS), kSweepTimeoutS + 60);
    std::snprintf(line, sizeof line, "  (%6.3f,%6.3f,%6.3f)  %8d  %11.5f  %4d  %8d  %5.1f s%s\n", d.x, d.y, d.z, c.run.code,
                  c.worst, c.worstFace, c.compared, secondsSince(t1), c.worst > kFractionTol ? "  FAIL" : "");
    table += line;
    std::printf("[sweep] %s %s", P.name, line + 1);  // as it goes, for a run cut short
    std::fflush(stdout);
  }
  std::printf("%s", table.c_str());
  std::fflush(stdout);
  std::printf("[sweep] %s: %.0f s in all\n", P.name, secondsSince(t0));
}

INSTANTIATE_TEST_SUITE_P(, AccessSweep, ::testing::ValuesIn(kSweepParts),
                         [](const ::testing::TestParamInfo<SweepPart>& i) { return std::string(i.param.name); });

}  // namespace
