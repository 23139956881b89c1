/// \file piece_writer_test.cpp
/// writePiecesStep (issue #16): pieces defined in a face's own (u, v) written to STEP and read
/// back with OpenCASCADE's own readers (and FreeCAD's, when freecadcmd is installed). Oracles:
/// the original faces' areas in the original file (BRepGProp), exact polygon and parabolic
/// segment areas on a plane, and the analytic areas of bands and lunes of the cylinder, torus
/// and sphere cut at the surfaces' knots (where the rational parameterisation gives the exact
/// angle). The loops are made here by hand from the model's co-edge pcurves and straight or
/// quadratic cuts.
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <chrono>
#include <map>
#include <optional>

#include "occ_bridge/piece_writer.h"
#include "occ_bridge/step_reader.h"
#include "step_loading.h"
#include "shared_step_dir.h"
#include "test_support.h"

namespace sv::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
/// Areas read back against their oracle, relative (the bar).
constexpr double kAreaRel = 1e-7;
/// BRepGProp's requested relative accuracy (well below kAreaRel).
constexpr double kGPropEps = 1e-11;
/// Colours through STEP's COLOUR_RGB (written with full precision).
constexpr double kColorTol = 1e-6;

std::string sample(const char* name) { return std::string(SV_SOURCE_DIR) + "/samples/" + name; }

double area(const TopoDS_Shape& face, double eps = kGPropEps) {
  GProp_GProps g;
  BRepGProp::SurfaceProperties(face, g, eps);
  return g.Mass();
}

// ---- Loops made by hand -------------------------------------------------------------------

/// A co-edge's pcurve in traversal order.
UvStretch trimStretch(const Model& m, int coedge) {
  const CoEdge& ce = m.coedges[coedge];
  UvStretch s;
  s.source = UvStretch::Source::Trim;
  s.index = coedge;
  s.t0 = ce.pcurve.firstParam();
  s.t1 = ce.pcurve.lastParam();
  s.curve = ce.reversed ? reverseCurve(ce.pcurve) : ce.pcurve;
  if (ce.reversed) std::swap(s.t0, s.t1);
  return s;
}

/// The face's own trimming loops, outer first.
std::vector<UvLoop> faceLoops(const Model& m, int face) {
  std::vector<UvLoop> out;
  for (const Loop& l : m.faces[face].loops) {
    UvLoop u;
    u.outer = l.outer;
    for (int c : l.coedges) u.stretches.push_back(trimStretch(m, c));
    if (l.outer)
      out.insert(out.begin(), u);
    else
      out.push_back(u);
  }
  return out;
}

/// A straight cut (degree 1) from a to b.
Curve2 line(glm::dvec2 a, glm::dvec2 b) { return Curve2::fromPoles(1, {0, 0, 1, 1}, {a, b}); }

/// A quadratic Bézier cut a → (control c) → b.
Curve2 parabola(glm::dvec2 a, glm::dvec2 c, glm::dvec2 b) { return Curve2::fromPoles(2, {0, 0, 0, 1, 1, 1}, {a, c, b}); }

/// A point on a loop: stretch index and parameter on its curve.
struct At {
  size_t stretch;
  double t;
};

/// The parameter on stretch s of loop l where coordinate `axis` (0 = u, 1 = v) equals x
/// (bisection; the coordinate is monotonic along the stretches used here).
At where(const UvLoop& l, size_t s, int axis, double x) {
  const Curve2& c = l.stretches[s].curve;
  double a = c.firstParam(), b = c.lastParam();
  const bool rising = c.eval(b)[axis] > c.eval(a)[axis];
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (a + b);
    ((c.eval(mid)[axis] < x) == rising ? a : b) = mid;
  }
  return {s, 0.5 * (a + b)};
}

UvStretch cutStretch(const Curve2& c) {
  UvStretch s;
  s.source = UvStretch::Source::Cut;
  s.index = 0;
  s.t0 = c.firstParam();
  s.t1 = c.lastParam();
  s.curve = c;
  return s;
}

UvStretch part(const UvStretch& s, double a, double b) {
  UvStretch out = s;
  out.curve = restrictCurve(s.curve, a, b);
  return out;
}

/// Split a loop by a cut from point a to point b (both strictly inside their stretches, a's
/// stretch before b's... in either order): the part after a up to b closed by the cut b → a,
/// and the part after b up to a closed by the cut a → b. `cut` runs from a to b.
std::pair<UvLoop, UvLoop> splitLoop(const UvLoop& loop, At a, At b, const Curve2& cut) {
  const size_t n = loop.stretches.size();
  auto arc = [&](At from, At to) {  // along the loop from `from` to `to`
    UvLoop out;
    out.outer = true;
    const UvStretch& first = loop.stretches[from.stretch];
    if (from.stretch == to.stretch && from.t < to.t) {
      out.stretches.push_back(part(first, from.t, to.t));
      return out;
    }
    out.stretches.push_back(part(first, from.t, first.curve.lastParam()));
    for (size_t k = (from.stretch + 1) % n; k != to.stretch; k = (k + 1) % n) out.stretches.push_back(loop.stretches[k]);
    const UvStretch& last = loop.stretches[to.stretch];
    out.stretches.push_back(part(last, last.curve.firstParam(), to.t));
    return out;
  };
  UvLoop left = arc(a, b), right = arc(b, a);
  left.stretches.push_back(cutStretch(reverseCurve(cut)));
  right.stretches.push_back(cutStretch(cut));
  return {left, right};
}

glm::dvec2 pointAt(const UvLoop& l, At a) { return l.stretches[a.stretch].curve.eval(a.t); }

// ---- Reading back ------------------------------------------------------------------------

std::string labelName(const TDF_Label& l) {
  Handle(TDataStd_Name) n;
  return l.FindAttribute(TDataStd_Name::GetID(), n) ? TCollection_AsciiString(n->Get()).ToCString() : "";
}

struct ReadFace {
  TopoDS_Face face;
  std::string name;
  std::optional<std::array<double, 3>> color;
  double area = 0;
};

struct ReadPart {
  std::vector<std::string> roots;  ///< names of the top-level shapes
  bool valid = false;              ///< BRepCheck_Analyzer on the part
  int solids = 0;
  std::vector<ReadFace> faces;     ///< of the part (the first top-level shape)
  std::map<std::string, const ReadFace*> byName;
};

/// Read a written file with XCAF: the part's faces with their names, colours and areas.
ReadPart readBack(const std::string& path, double eps = kGPropEps) {
  ReadPart out;
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  STEPCAFControl_Reader reader;
  Interface_Static::SetIVal("read.stepcaf.subshapes.name", 1);
  reader.SetNameMode(true);
  reader.SetColorMode(true);
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone) << path;
  EXPECT_TRUE(reader.Transfer(doc)) << path;
  Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  TDF_LabelSequence roots;
  shapes->GetFreeShapes(roots);
  for (int i = 1; i <= roots.Length(); ++i) out.roots.push_back(labelName(roots(i)));
  if (roots.IsEmpty()) return out;
  const TopoDS_Shape partShape = XCAFDoc_ShapeTool::GetShape(roots(1));
  out.valid = BRepCheck_Analyzer(partShape).IsValid();
  for (TopExp_Explorer ex(partShape, TopAbs_SOLID); ex.More(); ex.Next()) ++out.solids;
  for (TopExp_Explorer ex(partShape, TopAbs_FACE); ex.More(); ex.Next()) {
    ReadFace f;
    f.face = TopoDS::Face(ex.Current());
    f.area = area(f.face, eps);
    TDF_Label sub;
    if (shapes->FindSubShape(roots(1), f.face, sub)) {
      f.name = labelName(sub);
      Quantity_Color c;
      if (colors->GetColor(sub, XCAFDoc_ColorSurf, c)) f.color = std::array<double, 3>{c.Red(), c.Green(), c.Blue()};
    }
    out.faces.push_back(f);
  }
  for (const ReadFace& f : out.faces) out.byName[f.name] = &f;
  app->Close(doc);
  return out;
}

/// The original file's faces' areas, in the model's order (TopExp_Explorer over the healed
/// shape, as readStep converts them).
std::vector<double> originalAreas(const std::string& path, double eps = kGPropEps) {
  const occ::detail::LoadedStep loaded = occ::detail::loadStep(path, occ::ReadOptions{});
  std::vector<double> out;
  for (TopExp_Explorer ex(loaded.shape, TopAbs_FACE); ex.More(); ex.Next()) out.push_back(area(ex.Current(), eps));
  return out;
}

std::array<double, 3> colorOf(size_t i, size_t n) {
  const double x = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.5;
  return {x, 0.25, 1.0 - x};
}

// ---- (1) every face whole ------------------------------------------------------------------

void writeWholeFaces(const char* file) {
  SCOPED_TRACE(file);
  const occ::ReadResult r = occ::readStep(sample(file));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  std::vector<occ::PieceFace> pieces;
  for (size_t f = 0; f < m.faces.size(); ++f)
    pieces.push_back({static_cast<int>(f), faceLoops(m, static_cast<int>(f)), "face " + std::to_string(f + 1),
                      colorOf(f, m.faces.size())});
  const std::string path = tempFolder() + "/whole_" + file;
  const occ::WriteResult w = occ::writePiecesStep(path, m, "part", pieces, {{"lines", {{"l1", m.edges[0].curve.value()}}}});
  ASSERT_TRUE(w.ok()) << w.message;

  const ReadPart back = readBack(path);
  ASSERT_EQ(back.roots.size(), 2u);
  EXPECT_EQ(back.roots[0], "part");
  EXPECT_EQ(back.roots[1], "lines");
  EXPECT_TRUE(back.valid);
  // Each solid of the model comes back as a solid (its pieces sewn).
  EXPECT_EQ(back.solids, m.solidCount);
  ASSERT_EQ(back.faces.size(), m.faces.size());
  const std::vector<double> original = originalAreas(sample(file));
  ASSERT_EQ(original.size(), m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const std::string name = "face " + std::to_string(f + 1);
    ASSERT_EQ(back.byName.count(name), 1u) << name;
    const ReadFace& rf = *back.byName.at(name);
    const double want = original[m.faces[f].sourceIndex];
    EXPECT_NEAR(rf.area, want, kAreaRel * want) << name << " (" << toString(m.faces[f].originalType) << ")";
    ASSERT_TRUE(rf.color.has_value()) << name;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR((*rf.color)[k], colorOf(f, m.faces.size())[k], kColorTol) << name;
    // Orientation: the written face is REVERSED exactly when the model's face is.
    EXPECT_EQ(rf.face.Orientation() == TopAbs_REVERSED, m.faces[f].reversed) << name;
  }
}

TEST(PieceWriter, WholeFacesOfTheUndercutPart) { writeWholeFaces("part_undercut.step"); }

/// Planes, a doubly periodic torus (seams only) and a sphere (seam and two collapsed poles).
TEST(PieceWriter, WholeFacesOfTorusAndSphere) { writeWholeFaces("torus_sphere.step"); }

// ---- (2) faces split by hand -------------------------------------------------------------

/// Write the pieces of one face, read them back, and compare each with its expected area and
/// their sum with the original face's.
void checkSplit(const char* file, const Model& m, int face, const std::vector<UvLoop>& loops,
                const std::vector<double>& expected, const std::string& tag) {
  std::vector<occ::PieceFace> pieces;
  for (size_t i = 0; i < loops.size(); ++i)
    pieces.push_back({face, {loops[i]}, tag + " " + std::to_string(i + 1), colorOf(i, loops.size())});
  const std::string path = tempFolder() + "/" + tag + ".step";
  const occ::WriteResult w = occ::writePiecesStep(path, m, tag, pieces);
  ASSERT_TRUE(w.ok()) << w.message;
  const ReadPart back = readBack(path);
  EXPECT_TRUE(back.valid) << tag;
  ASSERT_EQ(back.faces.size(), loops.size()) << tag;
  const double whole = originalAreas(sample(file))[m.faces[face].sourceIndex];
  double sum = 0;
  for (size_t i = 0; i < loops.size(); ++i) {
    const std::string name = tag + " " + std::to_string(i + 1);
    ASSERT_EQ(back.byName.count(name), 1u) << name;
    const double a = back.byName.at(name)->area;
    EXPECT_NEAR(a, expected[i], kAreaRel * whole) << name;
    sum += a;
  }
  EXPECT_NEAR(sum, whole, kAreaRel * whole) << tag << ": pieces against the face";
}

/// Area of a planar polygon from its 3D vertices.
double polygonArea(const std::vector<glm::dvec3>& p) {
  glm::dvec3 s(0.0);
  for (size_t i = 0; i < p.size(); ++i) s += glm::cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * glm::length(s);
}

/// Face 13 of part_undercut (a rectangle [0, 2] × [0.5, 3.5] in uv): a straight cut from the
/// left side to the right side, then a parabolic cut across the upper piece.
TEST(PieceWriter, PlaneSplitStraightAndCurved) {
  const occ::ReadResult r = occ::readStep(sample("part_undercut.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  const int face = 12;
  ASSERT_EQ(m.faces[face].originalType, SurfaceType::Plane);
  const UvLoop loop = faceLoops(m, face)[0];  // left side first (0, 3.5) → (0, 0.5), then bottom, right, top
  ASSERT_EQ(loop.stretches.size(), 4u);
  // Straight cut from (0, 1.5) on the left side to (2, 2.5) on the right side.
  const At a = where(loop, 0, 1, 1.5), b = where(loop, 2, 1, 2.5);
  const glm::dvec2 pa = pointAt(loop, a), pb = pointAt(loop, b);
  const auto [upper, lower] = splitLoop(loop, b, a, line(pb, pa));
  // The upper piece: right side from b up, top, left side down to a, the cut a → b. Cut it by a
  // parabola from the top side (u = 1.5) to the left side (v = 3): pieces above and below it.
  ASSERT_EQ(upper.stretches.size(), 4u);
  const At c = where(upper, 1, 0, 1.5), d = where(upper, 2, 1, 3.0);
  const glm::dvec2 pc = pointAt(upper, c), pd = pointAt(upper, d), ctrl(1.2, 2.6);
  const auto [corner, middle] = splitLoop(upper, c, d, parabola(pc, ctrl, pd));

  // Exact areas: the plane maps uv affinely, so areas scale by |Su × Sv| (from three corners).
  const BSplineSurface& s = m.faces[face].surface;
  auto P = [&](glm::dvec2 uv) { return s.eval(uv.x, uv.y); };
  const double jac = polygonArea({P({0, 0.5}), P({1, 0.5}), P({1, 1.5}), P({0, 1.5})});
  const double lowerArea = polygonArea({P({0, 0.5}), P({2, 0.5}), P(pb), P(pa)});
  // Between a quadratic Bézier arc and its chord: 2/3 of its control triangle.
  const double segment = 2.0 / 3.0 * 0.5 * std::abs(glm::determinant(glm::dmat2(ctrl - pc, pd - pc))) * jac;
  const double cornerTriangle = polygonArea({P(pc), P({0, 3.5}), P(pd)});
  // The control point lies below the chord (towards the middle piece): the corner piece gains it.
  const double cornerArea = cornerTriangle + segment;
  const double upperArea = polygonArea({P(pa), P(pb), P({2, 3.5}), P({0, 3.5})});
  checkSplit("part_undercut.step", m, face, {lower, corner, middle}, {lowerArea, cornerArea, upperArea - cornerArea},
             "plane_split");
}

/// The same straight cut with its ends a small gap (1e-6 model units, 10 × OpenCASCADE's
/// confusion distance) off the sides, as an arrangement's intersection points may be: each
/// piece is still one valid face (the vertex tolerance covers the gap) and the pieces, whose
/// jumps cancel, still sum to the face.
TEST(PieceWriter, SmallGapsBetweenStretchesAreClosed) {
  const occ::ReadResult r = occ::readStep(sample("part_undercut.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  const int face = 12;
  const UvLoop loop = faceLoops(m, face)[0];
  const At a = where(loop, 0, 1, 1.5), b = where(loop, 2, 1, 2.5);
  const glm::dvec2 gap(0, 1e-6);
  const glm::dvec2 pa = pointAt(loop, a) + gap, pb = pointAt(loop, b) - gap;
  const auto [upper, lower] = splitLoop(loop, b, a, line(pb, pa));
  const BSplineSurface& s = m.faces[face].surface;
  auto P = [&](glm::dvec2 uv) { return s.eval(uv.x, uv.y); };
  // The exact pieces (the cut as drawn, closed along the sides): off by about gap × side.
  const double lowerArea = polygonArea({P({0, 0.5}), P({2, 0.5}), P(pb), P(pa)});
  const double upperArea = polygonArea({P(pa), P(pb), P({2, 3.5}), P({0, 3.5})});
  const double whole = lowerArea + upperArea;
  std::vector<occ::PieceFace> pieces{{face, {lower}, "lower", std::nullopt}, {face, {upper}, "upper", std::nullopt}};
  const std::string path = tempFolder() + "/plane_gaps.step";
  const occ::WriteResult w = occ::writePiecesStep(path, m, "gaps", pieces);
  ASSERT_TRUE(w.ok()) << w.message;
  const ReadPart back = readBack(path);
  EXPECT_TRUE(back.valid);
  ASSERT_EQ(back.faces.size(), 2u);
  const double lo = back.byName.at("lower")->area, up = back.byName.at("upper")->area;
  EXPECT_NEAR(lo, lowerArea, 10 * gap.y * whole);
  EXPECT_NEAR(up, upperArea, 10 * gap.y * whole);
  EXPECT_NEAR(lo + up, whole, kAreaRel * whole);
}

/// Split a periodic face at u = 2π/3 and 4π/3 (knots of the converted surface: there the
/// rational parameter gives the exact angle). The loop's stretch `low` runs along the low-v
/// side in +u and `high` along the high-v side in −u.
std::vector<UvLoop> thirdsInU(const UvLoop& loop, size_t low, size_t high) {
  const double c1 = 2 * kPi / 3, c2 = 4 * kPi / 3;
  const At a = where(loop, low, 0, c1), b = where(loop, high, 0, c1);
  const auto [rightOf, leftOf] = splitLoop(loop, a, b, line(pointAt(loop, a), pointAt(loop, b)));
  // rightOf: u ∈ [c1, 2π], starting on the low side at a; its stretch 0 is the low side.
  const size_t highInRight = rightOf.stretches.size() - 2;
  const At a2 = where(rightOf, 0, 0, c2), b2 = where(rightOf, highInRight, 0, c2);
  const auto [last, middle] = splitLoop(rightOf, a2, b2, line(pointAt(rightOf, a2), pointAt(rightOf, b2)));
  return {leftOf, middle, last};
}

/// A through hole of part_undercut: a full cylinder (radius 0.2, height 1.2) with its seam.
TEST(PieceWriter, CylinderWithSeamInThirds) {
  const occ::ReadResult r = occ::readStep(sample("part_undercut.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  const int face = 15;
  ASSERT_EQ(m.faces[face].originalType, SurfaceType::Cylinder);
  // Loop: top (v = 1.7) in −u, seam u = 0 down, bottom (v = 0.5) in +u, seam u = 2π up.
  const UvLoop loop = faceLoops(m, face)[0];
  ASSERT_EQ(loop.stretches.size(), 4u);
  const BSplineSurface& s = m.faces[face].surface;
  const double radius = 0.5 * glm::length(s.eval(0, 0.5) - s.eval(kPi, 0.5));
  const double height = glm::length(s.eval(0, 0.5) - s.eval(0, 1.7));
  const double third = 2 * kPi / 3 * radius * height;
  checkSplit("part_undercut.step", m, face, thirdsInU(loop, 2, 0), {third, third, third}, "cylinder_thirds");
}

/// The torus (R = 2, r = 0.5): doubly periodic, its loop the four seam sides. Bands in u (the
/// major angle) of 2π/3 each: area 2π/3 · 2πRr.
TEST(PieceWriter, TorusInThirds) {
  const occ::ReadResult r = occ::readStep(sample("torus_sphere.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  const int face = 6;
  ASSERT_EQ(m.faces[face].originalType, SurfaceType::Torus);
  // Loop: u = 2π up, v = 2π in −u, u = 0 down, v = 0 in +u.
  const UvLoop loop = faceLoops(m, face)[0];
  ASSERT_EQ(loop.stretches.size(), 4u);
  const double band = 2 * kPi / 3 * 2 * kPi * 2.0 * 0.5;
  checkSplit("torus_sphere.step", m, face, thirdsInU(loop, 3, 1), {band, band, band}, "torus_thirds");
}

/// The sphere (r = 0.8): lunes between u = 0, 2π/3, 4π/3, 2π, each cut from pole to pole, so
/// every piece keeps a part of both collapsed pole sides: area 2π/3 · 2r².
TEST(PieceWriter, SphereLunesWithCollapsedPoles) {
  const occ::ReadResult r = occ::readStep(sample("torus_sphere.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  const int face = 7;
  ASSERT_EQ(m.faces[face].originalType, SurfaceType::Sphere);
  // Loop: seam u = 0 down, south pole in +u, seam u = 2π up, north pole in −u.
  const UvLoop loop = faceLoops(m, face)[0];
  ASSERT_EQ(loop.stretches.size(), 4u);
  const double lune = 2 * kPi / 3 * 2 * 0.8 * 0.8;
  checkSplit("torus_sphere.step", m, face, thirdsInU(loop, 1, 3), {lune, lune, lune}, "sphere_lunes");
}

// ---- (3) errors ---------------------------------------------------------------------------

TEST(PieceWriter, MissingFolderFailsAndLeavesNoFile) {
  const occ::ReadResult r = occ::readStep(sample("part_undercut.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const std::string path = tempFolder() + "/no/such/folder/pieces.step";
  const occ::WriteResult w = occ::writePiecesStep(path, r.model, "part", {{0, faceLoops(r.model, 0), "f", std::nullopt}});
  EXPECT_EQ(w.status, occ::WriteStatus::FolderMissing) << w.message;
  EXPECT_NE(w.message.find(path), std::string::npos) << w.message;
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(tempFolder() + "/no"));
}

TEST(PieceWriter, InvalidInputIsNamed) {
  const occ::ReadResult r = occ::readStep(sample("part_undercut.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const std::string path = tempFolder() + "/invalid_pieces.step";
  EXPECT_EQ(occ::writePiecesStep(path, r.model, "part", {}).status, occ::WriteStatus::InvalidInput);
  const occ::WriteResult badFace = occ::writePiecesStep(path, r.model, "part", {{99, faceLoops(r.model, 0), "x", std::nullopt}});
  EXPECT_EQ(badFace.status, occ::WriteStatus::InvalidInput);
  EXPECT_NE(badFace.message.find("piece 1 (x)"), std::string::npos) << badFace.message;
  // A loop that does not close: the top side of a rectangle dropped.
  std::vector<UvLoop> open = faceLoops(r.model, 12);
  open[0].stretches.pop_back();
  const occ::WriteResult gap = occ::writePiecesStep(path, r.model, "part", {{12, open, "open", std::nullopt}});
  EXPECT_EQ(gap.status, occ::WriteStatus::WriteFailed);
  EXPECT_NE(gap.message.find("do not meet"), std::string::npos) << gap.message;
  // A self-intersecting (bow-tie) loop, and a clockwise outer loop (the piece would be the
  // unbounded rest of the plane): OpenCASCADE's checker rejects them, healing does not save them;
  // the file is written and the piece named among the warnings.
  auto polygon = [](const std::vector<glm::dvec2>& p) {
    UvLoop l;
    for (size_t i = 0; i < p.size(); ++i) l.stretches.push_back(cutStretch(line(p[i], p[(i + 1) % p.size()])));
    return l;
  };
  for (const auto& [name, loop] : {std::pair{"bowtie", polygon({{0.2, 1}, {1.8, 1}, {0.2, 2}, {1.8, 2}})},
                                   std::pair{"clockwise", polygon({{0.2, 1}, {0.2, 2}, {1.8, 2}, {1.8, 1}})}}) {
    std::vector<std::string> warnings;
    const occ::WriteResult bad = occ::writePiecesStep(path, r.model, "part", {{12, {loop}, name, std::nullopt}}, {}, true, &warnings);
    EXPECT_EQ(bad.status, occ::WriteStatus::Ok) << name << ": " << bad.message;
    ASSERT_EQ(warnings.size(), 1u) << name;
    EXPECT_NE(warnings[0].find(std::string("(") + name + "): the face is not valid"), std::string::npos) << warnings[0];
    std::filesystem::remove(path);
  }
}

// ---- (4) FreeCAD reads the file ----------------------------------------------------------

bool onPath(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

/// Write every face of `file` whole except `split`, which goes in thirds (thirdsInU with the
/// loop's stretches `low`, `high`), and read the file with FreeCAD: the face count, the solids
/// (the thirds sewn back with the rest) and Shape.isValid().
void checkWithFreeCad(const char* file, int split, size_t low, size_t high) {
  SCOPED_TRACE(file);
  const occ::ReadResult r = occ::readStep(sample(file));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  std::vector<occ::PieceFace> pieces;
  for (int f = 0; f < static_cast<int>(m.faces.size()); ++f)
    if (f != split) pieces.push_back({f, faceLoops(m, f), "face " + std::to_string(f + 1), std::nullopt});
  for (const UvLoop& l : thirdsInU(faceLoops(m, split)[0], low, high)) pieces.push_back({split, {l}, "third", std::nullopt});
  const std::string folder = tempFolder(), stem = std::string("freecad_") + file;
  const std::string path = folder + "/" + stem;
  ASSERT_TRUE(occ::writePiecesStep(path, m, "part", pieces).ok());
  const std::string script = folder + "/" + stem + ".py", out = folder + "/" + stem + ".txt", log = folder + "/" + stem + ".log";
  {
    std::ofstream py(script);
    py << "import Part\n"
       << "s = Part.read(" << '"' << path << '"' << ")\n"
       << "open(" << '"' << out << '"' << ", 'w').write('%d %d %d\\n' % (len(s.Faces), len(s.Solids), 1 if s.isValid() else 0))\n";
  }
  std::filesystem::remove(out);
  const int code = std::system(("timeout 300 freecadcmd " + script + " >" + log + " 2>&1").c_str());
  EXPECT_EQ(code, 0) << "see " << log;
  std::ifstream in(out);
  int faces = -1, solids = -1, valid = -1;
  in >> faces >> solids >> valid;
  EXPECT_EQ(faces, static_cast<int>(pieces.size())) << "see " << log;
  EXPECT_EQ(solids, m.solidCount) << "every solid back, the split face's thirds sewn in";
  EXPECT_EQ(valid, 1) << "see " << log;
}

TEST(PieceWriter, FreeCadReadsThePieces) {
  if (!onPath("freecadcmd")) GTEST_SKIP() << "freecadcmd is not on PATH (Debian package freecad)";
  checkWithFreeCad("torus_sphere.step", 6, 3, 1);   // the torus in thirds
  checkWithFreeCad("part_undercut.step", 15, 2, 0);  // a through hole's cylinder in thirds
}

// ---- Real parts (shared_step_dir.h) ----------------------------------------------------------

/// Every face of the real parts written whole: valid, every face back with its name. Their
/// areas are compared within kRealAreaRel only: OpenCASCADE's own STEP round trip of the
/// original shape (STEPControl_Writer, then the reader) already moves some of their B-spline
/// faces' areas by up to 1.3e-5 (wrenchnut.stp faces 7 and 12). Solids are kept where sewing
/// leaves every area unchanged (none of these: their edges lie up to their tolerances apart).
constexpr double kRealAreaRel = 1e-4, kRealGPropEps = 1e-8;

TEST(PieceWriterReal, WholeFacesOfRealParts) {
  int files = 0;
  for (const char* file : {"t20_data.step", "wrenchnut.stp", "mambo_s34.step", "linkrods.step", "ec_turbine-A.stp"}) {
    const std::string src = sharedStepFile(file);
    if (!std::filesystem::exists(src)) continue;
    ++files;
    SCOPED_TRACE(file);
    const occ::ReadResult r = occ::readStep(src);
    ASSERT_TRUE(occ::hasModel(r.status)) << r.message;
    const Model& m = r.model;
    std::vector<occ::PieceFace> pieces;
    for (size_t f = 0; f < m.faces.size(); ++f)
      pieces.push_back({static_cast<int>(f), faceLoops(m, static_cast<int>(f)), "face " + std::to_string(f + 1), std::nullopt});
    const std::string path = tempFolder() + "/real_" + file;
    const auto t0 = std::chrono::steady_clock::now();
    const occ::WriteResult w = occ::writePiecesStep(path, m, "part", pieces);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(w.ok()) << w.message;
    const ReadPart back = readBack(path, kRealGPropEps);
    EXPECT_TRUE(back.valid);
    ASSERT_EQ(back.faces.size(), m.faces.size());
    const std::vector<double> original = originalAreas(src, kRealGPropEps);
    double worst = 0;
    for (size_t f = 0; f < m.faces.size(); ++f) {
      const std::string name = "face " + std::to_string(f + 1);
      ASSERT_EQ(back.byName.count(name), 1u) << name;
      const double want = original[m.faces[f].sourceIndex];
      EXPECT_NEAR(back.byName.at(name)->area, want, kRealAreaRel * want) << name << " (" << toString(m.faces[f].originalType) << ")";
      worst = std::max(worst, std::abs(back.byName.at(name)->area - want) / want);
    }
    std::printf("[          ] %s: %zu faces, %d of %d solids, worst area %.2g relative, written in %.0f ms\n", file,
                m.faces.size(), back.solids, m.solidCount, worst, ms);
  }
  if (files == 0) GTEST_SKIP() << "no real part in " << sharedStepDir() << " (set SV_SHARED_STEP_DIR to the folder of real parts)";
}

}  // namespace
}  // namespace sv::test
