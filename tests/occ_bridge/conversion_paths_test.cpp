/// \file conversion_paths_test.cpp
/// The conversion of issue #17 on the samples and the real parts (the real parts skipped
/// visibly when ../shared is absent):
/// - the model is the same, bit for bit, for 1, 2 and 3 conversion threads, and from the model
///   cache (whose corrupted, truncated and stale entries are rebuilt);
/// - σ of the elementary faces (the face's (u, v) → its B-spline's) against OpenCASCADE's
///   evaluation of both surfaces;
/// - the direct conversion (B-spline, Bezier, plane, cylinder, cone, sphere and torus faces
///   without NurbsConvert) against the NurbsConvert conversion it replaced
///   (convertShape(…, direct = false)), face by face: the same faces, orientations and loops;
///   each surface against OpenCASCADE's evaluation of the face's own surface (BRep_Tool::Surface,
///   an independent oracle) to 1e-12 of the diagonal — at the same (u, v), or for the elementary
///   surfaces at the point's own parameters (ElSLib) and against NurbsConvert's B-spline at the
///   same (u, v);
///   each trim no further from the file's edge curve (GeomAPI_ProjectPointOnCurve) than the
///   NurbsConvert conversion's trim, within kEdgeAgreement of the diagonal.
#include <BRepTopAdaptor_FClass2d.hxx>
#include <Precision.hxx>
#include <BRepTools.hxx>
#include <Bnd_Box.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <unistd.h>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "glm_occt.h"
#include "occ_bridge/step_reader.h"
#include "shape_conversion.h"
#include "model_cache.h"
#include "step_loading.h"
#include "shared_step_dir.h"
#include "test_support.h"

namespace sv::test {
namespace {

/// Surfaces of directly converted faces meet OpenCASCADE's evaluation of the face's own surface
/// within this fraction of the box diagonal.
constexpr double kSameSurface = 1e-12;
/// Samples per face (surfaces) and per co-edge (trims).
constexpr int kSurfaceSamples = 25;
constexpr int kTrimSamples = 16;
/// Sampling of the box oracle (sampledBox): grid per face, points per edge; the model's box
/// contains the samples within kBoxContains of the diagonal and exceeds them by at most
/// kBoxSampling (what a kBoxGrid² grid can miss of a face's extreme, plus BRepBndLib's gap
/// around the faces it boxes by their edges).
constexpr int kBoxGrid = 100;
constexpr int kBoxEdgeSamples = 100;
constexpr double kBoxContains = 1e-9;
constexpr double kBoxSampling = 1e-4;
/// Random points per face at which σ is checked.
constexpr int kReparamSamples = 200;

std::vector<std::string> stepFiles() {
  std::vector<std::string> out;
  for (const char* name : {"pawn.step", "part_draft.step", "part_undercut.step", "torus_sphere.step", "teapot_mug.step"})
    out.push_back(std::string(SV_SOURCE_DIR) + "/samples/" + name);
  for (const std::string& f : sharedStepFiles()) out.push_back(f);
  std::sort(out.begin(), out.end());
  return out;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
template <class V>
bool sameVec(const V& a, const V& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
}
template <class C>
bool sameCurve(const C& a, const C& b) {
  return a.degree == b.degree && a.rational == b.rational && sameVec(a.knots, b.knots) && sameVec(a.poles, b.poles);
}

// The first difference between two models (every field, doubles bit for bit), or "".
std::string firstDifference(const Model& a, const Model& b) {
  std::ostringstream d;
  if (a.faces.size() != b.faces.size() || a.edges.size() != b.edges.size() || a.coedges.size() != b.coedges.size() ||
      a.problems.size() != b.problems.size())
    return "counts of faces, edges, co-edges or problems";
  if (a.solidCount != b.solidCount || a.shellCount != b.shellCount) return "solid or shell counts";
  for (int k = 0; k < 3; ++k)
    if (!same(a.box.lo[k], b.box.lo[k]) || !same(a.box.hi[k], b.box.hi[k])) return "box";
  for (size_t i = 0; i < a.faces.size(); ++i) {
    const Face &x = a.faces[i], &y = b.faces[i];
    const BSplineSurface &S = x.surface, &T = y.surface;
    bool ok = x.sourceIndex == y.sourceIndex && x.reversed == y.reversed && x.originalType == y.originalType &&
              x.solid == y.solid && x.name == y.name && x.color == y.color && x.loops.size() == y.loops.size() &&
              S.degreeU == T.degreeU && S.degreeV == T.degreeV && S.nu == T.nu && S.nv == T.nv &&
              S.rational == T.rational && sameVec(S.knotsU, T.knotsU) && sameVec(S.knotsV, T.knotsV) &&
              sameVec(S.poles, T.poles);
    for (size_t l = 0; ok && l < x.loops.size(); ++l)
      ok = x.loops[l].outer == y.loops[l].outer && x.loops[l].coedges == y.loops[l].coedges;
    if (!ok) return (d << "face " << i, d.str());
  }
  for (size_t i = 0; i < a.edges.size(); ++i) {
    const Edge &x = a.edges[i], &y = b.edges[i];
    if (x.kind != y.kind || !same(x.t0, y.t0) || !same(x.t1, y.t1) || !same(x.tolerance, y.tolerance) ||
        x.coedges != y.coedges || x.curve.has_value() != y.curve.has_value() ||
        (x.curve && !sameCurve(*x.curve, *y.curve)))
      return (d << "edge " << i, d.str());
  }
  for (size_t i = 0; i < a.coedges.size(); ++i) {
    const CoEdge &x = a.coedges[i], &y = b.coedges[i];
    if (x.edge != y.edge || x.face != y.face || x.reversed != y.reversed || !sameCurve(x.pcurve, y.pcurve))
      return (d << "co-edge " << i, d.str());
  }
  for (size_t i = 0; i < a.problems.size(); ++i)
    if (a.problems[i].face != b.problems[i].face || a.problems[i].reason != b.problems[i].reason)
      return (d << "problem " << i, d.str());
  return {};
}

TEST(ConversionPaths, TheModelIsTheSameForEveryThreadCount) {
  int files = 0;
  for (const std::string& path : stepFiles()) {
    SCOPED_TRACE(path);
    occ::ReadOptions one, two, three;
    one.threads = 1, two.threads = 2, three.threads = 3;
    const occ::ReadResult r1 = occ::readStep(path, one);
    if (!occ::hasModel(r1.status)) continue;  // e.g. bug29241.stp: no shape
    ++files;
    const occ::ReadResult r2 = occ::readStep(path, two), r3 = occ::readStep(path, three);
    ASSERT_EQ(r2.status, r1.status);
    ASSERT_EQ(r3.status, r1.status);
    EXPECT_EQ(firstDifference(r1.model, r2.model), "") << "1 and 2 threads";
    EXPECT_EQ(firstDifference(r1.model, r3.model), "") << "1 and 3 threads";
  }
  EXPECT_GE(files, 5);
  if (const std::string missing = sharedStepMissing(); !missing.empty()) std::cout << "[          ] " << missing << "\n";
}

// The model cache (ReadOptions::cacheDir): a second read of a file comes from the cache with the
// same result (status, message, model bit for bit) as a read without it; an entry corrupted
// (a byte flipped), truncated, or holding another file's model is detected and rebuilt.
TEST(ConversionPaths, TheModelCacheGivesTheSameResultAndRebuildsBadEntries) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("sv_cache_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  occ::ReadOptions plain, cached;
  plain.threads = cached.threads = 1;
  cached.cacheDir = dir.string();
  auto entryOf = [&](const std::string& path) { return occ::detail::cacheEntry(path, cached).file; };
  auto expectSame = [&](const occ::ReadResult& a, const occ::ReadResult& b) {
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.message, b.message);
    EXPECT_EQ(firstDifference(a.model, b.model), "");
    EXPECT_EQ(a.model.source, b.model.source);
  };
  auto rewrite = [](const std::string& file, const std::function<void(std::string&)>& change) {
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    change(bytes);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  };
  std::vector<std::string> files;
  for (const std::string& path : stepFiles())
    if (occ::hasModel(occ::readStep(path, plain).status)) files.push_back(path);
  ASSERT_GE(files.size(), 2u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const occ::ReadResult truth = occ::readStep(path, plain);
    const occ::ReadResult first = occ::readStep(path, cached);
    EXPECT_EQ(first.cache, occ::CacheUse::Stored) << first.cacheNote;
    expectSame(first, truth);
    const occ::ReadResult hit = occ::readStep(path, cached);
    EXPECT_EQ(hit.cache, occ::CacheUse::Hit);
    expectSame(hit, truth);
    // Corrupted: one byte of the model flipped.
    rewrite(entryOf(path), [](std::string& b) { b[b.size() / 2] = static_cast<char>(b[b.size() / 2] ^ 0x5a); });
    const occ::ReadResult flipped = occ::readStep(path, cached);
    EXPECT_EQ(flipped.cache, occ::CacheUse::Rebuilt);
    expectSame(flipped, truth);
    EXPECT_EQ(occ::readStep(path, cached).cache, occ::CacheUse::Hit);
    // Truncated.
    rewrite(entryOf(path), [](std::string& b) { b.resize(b.size() - 7); });
    const occ::ReadResult truncated = occ::readStep(path, cached);
    EXPECT_EQ(truncated.cache, occ::CacheUse::Rebuilt);
    expectSame(truncated, truth);
  }
  // Stale: another file's (valid) entry in this file's place.
  std::filesystem::copy_file(entryOf(files[0]), entryOf(files[1]), std::filesystem::copy_options::overwrite_existing);
  const occ::ReadResult stale = occ::readStep(files[1], cached);
  EXPECT_EQ(stale.cache, occ::CacheUse::Rebuilt);
  EXPECT_NE(stale.cacheNote.find("stale"), std::string::npos) << stale.cacheNote;
  expectSame(stale, occ::readStep(files[1], plain));
  // Probes bypass the cache.
  occ::ReadOptions probing = cached;
  probing.probes.push_back(glm::dvec3(0.0));
  EXPECT_EQ(occ::readStep(files[0], probing).cache, occ::CacheUse::Off);
  std::filesystem::remove_all(dir);
}

// The largest distance from the model's trim points S(q(t)) of the co-edges of `edge` to the
// file's 3D curve of that edge (GeomAPI_ProjectPointOnCurve); 0 without a 3D curve.
double trimDistance(const Model& m, int edge, const Handle(Geom_Curve)& original, double f, double l) {
  if (original.IsNull()) return 0;
  const Edge& e = m.edges[edge];
  double worst = 0;
  for (int c : e.coedges) {
    const CoEdge& ce = m.coedges[c];
    for (int k = 0; k <= kTrimSamples; ++k) {
      const glm::dvec2 uv = ce.pcurve.eval(e.t0 + (e.t1 - e.t0) * k / kTrimSamples);
      GeomAPI_ProjectPointOnCurve proj(occ::detail::toPnt(m.faces[ce.face].surface.eval(uv.x, uv.y)), original, f, l);
      if (proj.NbPoints() > 0) worst = std::max(worst, proj.LowerDistance());
    }
  }
  return worst;
}

bool isElementary(const Handle(Geom_Surface)& s) {
  const GeomAbs_SurfaceType t = GeomAdaptor_Surface(s).GetType();
  return t == GeomAbs_Cylinder || t == GeomAbs_Cone || t == GeomAbs_Sphere || t == GeomAbs_Torus;
}

// The point of the elementary surface `s` at the parameters of P (ElSLib::Parameters): P itself
// when P is on s.
gp_Pnt onOwn(const Handle(Geom_Surface)& s, const glm::dvec3& p) {
  const GeomAdaptor_Surface a(s);
  const gp_Pnt P = occ::detail::toPnt(p);
  double u = 0, v = 0;
  switch (a.GetType()) {
    case GeomAbs_Cylinder: ElSLib::Parameters(a.Cylinder(), P, u, v); break;
    case GeomAbs_Cone: ElSLib::Parameters(a.Cone(), P, u, v); break;
    case GeomAbs_Sphere: ElSLib::Parameters(a.Sphere(), P, u, v); break;
    default: ElSLib::Parameters(a.Torus(), P, u, v); break;
  }
  return s->Value(u, v);
}

// The box of points of the shape's faces sampled by OpenCASCADE: each face's own surface on a
// kBoxGrid² grid over its uv bounds — only the points inside the face
// (BRepTopAdaptor_FClass2d) when `trimmed` — and kBoxEdgeSamples points of each edge's 3D curve.
Bnd_Box sampledBox(const TopoDS_Shape& shape, bool trimmed) {
  Bnd_Box box;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face face = TopoDS::Face(ex.Current());
    const Handle(Geom_Surface) S = BRep_Tool::Surface(face);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    BRepTopAdaptor_FClass2d inside(face, Precision::PConfusion());
    for (int i = 0; i <= kBoxGrid; ++i)
      for (int j = 0; j <= kBoxGrid; ++j) {
        const gp_Pnt2d uv(u0 + (u1 - u0) * i / kBoxGrid, v0 + (v1 - v0) * j / kBoxGrid);
        if (!trimmed || inside.Perform(uv) != TopAbs_OUT) box.Add(S->Value(uv.X(), uv.Y()));
      }
  }
  for (TopExp_Explorer ex(shape, TopAbs_EDGE); ex.More(); ex.Next()) {
    double f, l;
    const Handle(Geom_Curve) C = BRep_Tool::Curve(TopoDS::Edge(ex.Current()), f, l);
    if (C.IsNull()) continue;
    for (int k = 0; k <= kBoxEdgeSamples; ++k) box.Add(C->Value(f + (l - f) * k / kBoxEdgeSamples));
  }
  return box;
}

// The model's box (each face's surface over its uv bounds, or its edges for ruled faces)
// against boxes of the shape's sampled points (sampledBox): it contains the points of the
// trimmed faces (within kBoxContains of the diagonal) and exceeds the box of the faces'
// surfaces over their whole uv bounds by no more than the sampling misses (kBoxSampling).
// (OpenCASCADE's own BRepBndLib::AddOptimal, the box before, fails the first on wrenchnut.stp:
// its optimiser misses extremes of B-spline and sphere faces — over their uv bounds by up to
// 4 % of the diagonal on ec_turbine-A.stp, t20_data.step and wrenchnut.stp.)
TEST(ConversionPaths, TheBoxContainsTheFacesAndNoMore) {
  int files = 0;
  for (const std::string& path : stepFiles()) {
    SCOPED_TRACE(path);
    const occ::detail::LoadedStep loaded = occ::detail::loadStep(path, {});
    if (loaded.status != occ::ReadStatus::Ok) continue;
    ++files;
    const Model m = occ::detail::convertShape(loaded.shape, loaded.attributes, true, 1);
    const Bnd_Box faces = sampledBox(loaded.shape, true), rectangles = sampledBox(loaded.shape, false);
    ASSERT_FALSE(faces.IsVoid());
    double lo[3], hi[3], LO[3], HI[3];
    faces.Get(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    rectangles.Get(LO[0], LO[1], LO[2], HI[0], HI[1], HI[2]);
    const double diag = m.box.diagonal();
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE("coordinate " + std::to_string(k));
      EXPECT_LE(m.box.lo[k], lo[k] + kBoxContains * diag);
      EXPECT_GE(m.box.hi[k], hi[k] - kBoxContains * diag);
      EXPECT_GE(m.box.lo[k], LO[k] - kBoxSampling * diag);
      EXPECT_LE(m.box.hi[k], HI[k] + kBoxSampling * diag);
    }
  }
  EXPECT_GE(files, 5);
}

// σ (elementary_reparam.h) of every directly converted cylinder, cone, sphere and torus face:
// the converted B-spline at σ(u, v) against OpenCASCADE's evaluation of the face's own surface
// at (u, v), at random points of the face's uv bounds (σ's own check uses a 5 × 5 grid).
TEST(ConversionPaths, ElementaryReparamMapsTheFaceOntoItsBSpline) {
  int checked = 0;
  std::mt19937 rng(29u);
  for (const std::string& path : stepFiles()) {
    SCOPED_TRACE(path);
    const occ::detail::LoadedStep loaded = occ::detail::loadStep(path, {});
    if (loaded.status != occ::ReadStatus::Ok) continue;
    int index = 0;
    for (TopExp_Explorer ex(loaded.shape, TopAbs_FACE); ex.More(); ex.Next(), ++index) {
      const TopoDS_Face face = TopoDS::Face(ex.Current());
      const Handle(Geom_Surface) own = BRep_Tool::Surface(face);
      if (own.IsNull() || !isElementary(own) || !occ::detail::convertsDirectly(face)) continue;
      SCOPED_TRACE("face " + std::to_string(index));
      const occ::detail::ConvertedFace cf = occ::detail::convertFaceDirect(face);
      ASSERT_EQ(cf.error, "");
      ASSERT_TRUE(cf.reparam);
      ++checked;
      double u0, u1, v0, v1;
      BRepTools::UVBounds(face, u0, u1, v0, v1);
      std::uniform_real_distribution<double> U(u0, u1), V(v0, v1);
      double worst = 0;
      for (int k = 0; k < kReparamSamples; ++k) {
        const double u = U(rng), v = V(rng);
        const gp_Pnt2d st = cf.reparam->map(gp_Pnt2d(u, v));
        worst = std::max(worst, cf.surface->Value(st.X(), st.Y()).Distance(own->Value(u, v)));
      }
      EXPECT_LE(worst, kSameSurface * cf.size);
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(ConversionPaths, DirectFacesAgreeWithOcctAndWithNurbsConvert) {
  int direct = 0, elementaryFaces = 0, elementaryDirect = 0;
  for (const std::string& path : stepFiles()) {
    SCOPED_TRACE(path);
    const occ::detail::LoadedStep loaded = occ::detail::loadStep(path, {});
    if (loaded.status != occ::ReadStatus::Ok) continue;
    std::vector<std::string> methods;
    const Model now = occ::detail::convertShape(loaded.shape, loaded.attributes, true, 1, true, &methods);
    const Model before = occ::detail::convertShape(loaded.shape, loaded.attributes, true, 1, false);
    ASSERT_EQ(now.faces.size(), before.faces.size());
    ASSERT_EQ(now.edges.size(), before.edges.size());
    std::vector<TopoDS_Face> faces;
    for (TopExp_Explorer ex(loaded.shape, TopAbs_FACE); ex.More(); ex.Next()) faces.push_back(TopoDS::Face(ex.Current()));
    const double diag = now.box.diagonal();
    std::mt19937 rng(17u);
    for (size_t i = 0; i < now.faces.size(); ++i) {
      const Face &x = now.faces[i], &y = before.faces[i];
      SCOPED_TRACE("face " + std::to_string(x.sourceIndex));
      ASSERT_EQ(x.sourceIndex, y.sourceIndex);
      EXPECT_EQ(x.reversed, y.reversed);
      ASSERT_EQ(x.loops.size(), y.loops.size());
      for (size_t l = 0; l < x.loops.size(); ++l) {
        ASSERT_EQ(x.loops[l].coedges.size(), y.loops[l].coedges.size());
        for (size_t c = 0; c < x.loops[l].coedges.size(); ++c) {
          const CoEdge &p = now.coedges[x.loops[l].coedges[c]], &q = before.coedges[y.loops[l].coedges[c]];
          EXPECT_EQ(p.edge, q.edge);
          EXPECT_EQ(p.reversed, q.reversed);
        }
      }
      // The surface against the face's own: at the same (u, v) for the faces whose surface
      // keeps its parameterisation (B-spline, Bezier, plane); for a cylinder, cone, sphere or
      // torus, each point's distance to the face's own surface at the point's own parameters
      // (ElSLib, closed form) and the point against NurbsConvert's surface at the same (u, v).
      const TopoDS_Face& face = faces[x.sourceIndex];
      if (!occ::detail::convertsDirectly(face)) continue;
      ++direct;
      const Handle(Geom_Surface) own = BRep_Tool::Surface(face);
      const bool elementary = isElementary(own);
      if (elementary) {
        ++elementaryFaces;
        elementaryDirect += methods[x.sourceIndex] == "direct" ? 1 : 0;
      }
      std::uniform_real_distribution<double> U(x.surface.u0(), x.surface.u1()), V(x.surface.v0(), x.surface.v1());
      double worst = 0, worstBefore = 0;
      for (int k = 0; k < kSurfaceSamples; ++k) {
        const double u = U(rng), v = V(rng);
        const glm::dvec3 p = x.surface.eval(u, v);
        worst = std::max(worst, glm::length(p - occ::detail::toGlm(elementary ? onOwn(own, p) : own->Value(u, v))));
        if (elementary) worstBefore = std::max(worstBefore, glm::length(p - y.surface.eval(u, v)));
      }
      EXPECT_LE(worst, kSameSurface * diag) << (elementary ? "off the face's own surface" : "");
      EXPECT_LE(worstBefore, kSameSurface * diag) << "NurbsConvert's surface differs";
    }
    // Trims: no further from the file's edge curves than NurbsConvert's.
    TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
    TopExp::MapShapesAndAncestors(loaded.shape, TopAbs_EDGE, TopAbs_FACE, edgeFaces);
    int worse = 0;
    for (int k = 1; k <= edgeFaces.Extent(); ++k) {
      double f, l;
      const Handle(Geom_Curve) C = BRep_Tool::Curve(TopoDS::Edge(edgeFaces.FindKey(k)), f, l);
      const double a = trimDistance(now, k - 1, C, f, l), b = trimDistance(before, k - 1, C, f, l);
      if (a > b + kEdgeAgreement * diag && worse++ < 5)
        ADD_FAILURE() << "edge " << k - 1 << ": trim " << a << " from the file's curve, NurbsConvert's " << b;
    }
    EXPECT_EQ(worse, 0);
  }
  EXPECT_GT(direct, 0);
  std::cout << "[          ] " << elementaryDirect << " of " << elementaryFaces << " elementary faces converted directly\n";
  EXPECT_GT(elementaryFaces, 0);
}

}  // namespace
}  // namespace sv::test
