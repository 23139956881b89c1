/// \file mesh_oracle.cpp
/// The samplers and the two oracles of mesh_oracle.h.
///
/// The mesh oracle's classification of a front-facing sample p (outward unit normal n, sinθ =
/// −n·d > 0, the ray's climb rate away from p's tangent plane):
///
/// - δ_f: the deflection BRepMesh reports for face f's triangulation (Poly_Triangulation::
///   Deflection, the largest triangle–surface distance it measured; on the samples 1-4x the
///   requested 1e-4·diag on B-spline faces, ~0 on planes), at least 1e-9·diag; the triangles
///   of f lie within about δ_f of the exact surface and the surface within δ_f of them.
/// - The ray starts at p + L·n, L = 2·δ_own + kLiftRel·diag: above the own face's mesh near p
///   (which is within δ_own of the surface), so no own-face triangle is met near p — that is
///   how own-face hits near p are left out, rather than by a cut-off distance along the ray,
///   which would have to grow like δ/sinθ. The ray climbs from there at sinθ.
/// - A triangle hit at ray parameter t is at height h = n·(hit − p) above p's tangent plane. A
///   hit with h > 4·max(δ_own, δ_hit) + 2·kLiftRel·diag is "clear": the mesh there is at least
///   ~3δ above p's tangent plane, farther than any mesh error can put it, so the exact surface
///   blocks too (crossings near a blocker's silhouette aside: next item). Any clear hit blocks.
///   A hit below that height is ambiguous: the own face's mesh standing up to δ above the
///   surface near p (a concave face), a neighbour across a tangent edge, or a genuine blocker at
///   a concave corner near p. On a planar own face an own-face hit is ignored (a plane cannot
///   block its own points); any other ambiguous hit, when no clear hit exists, sends the sample
///   to OCCT's intersector (Options::occtRetest): a band of width ~4δ/sinθ along the concave
///   edges, a few samples a face.
/// - Fat ray (Options::fatRay): four more rays, ±ρ across the ray (ρ = 2·max δ of the own face
///   and of the faces the ray passed near); a disagreement with the central ray is ambiguous
///   (OCCT). The exact part lies within δ of the mesh, so its projection along the ray lies
///   within δ of the mesh's: a ray whose ρ-neighbourhood is all blocked or all free on the mesh
///   is so on the exact part. Without it the mesh's chords, inside every convex surface, shrink
///   every shadow by ~δ (0.2 % of the pawn's slab, 0.3 % of a teapot face).
/// - Low ray (Options::lowRay): the same ray from p + kLiftRel·diag·n, the own face left out,
///   any other face's hit counting; a disagreement with the lifted ray about other faces is
///   ambiguous (the lift can carry the start past a neighbour near a concave edge).
/// - Faces whose mesh area is off their area by more than kMeshAreaRel: where the mesh lets a
///   ray through, those faces are tested exactly (OCCT's intersector on the face).
/// - Grazing on a curved own face (Options::grazing): the lift moves where a grazing ray meets
///   its own concave face again by up to sqrt(2L/κ) (see blocked()); there the own face is
///   decided exactly (OCCT's intersector on that one face) and its triangles are left out.
///
/// Measured against the OCCT oracle (AccessOracles.*, the same samples): identical fractions on
/// part_undercut and the pawn, 1.2e-4 at worst on the teapot mug, 5.5e-4 on wrenchnut along −z;
/// the mesh alone (no re-tests, no fat or low rays, no grazing rule) 3.7e-3 on the pawn at
/// 1e-4·diag and 6.5e-3 at 1e-3·diag; with the rules 1e-3·diag gives the same answers as
/// 1e-4 on the pawn, with more re-tests. Not resolved: mambo_s34.step along ±x, 2.2 % of its
/// faces 7 and 28 (grazing rays of those faces that OCCT finds meeting the plane x = −27.5,
/// face 38, 8.8 away, where face 38's mesh — its area right — has no triangle), and 0.47 % on
/// face 9 along ±y.
///
/// BVH: median split of the triangles' centroids along the longest axis of their bounds, up to
/// 4 triangles a leaf (deterministic: std::nth_element with ties broken by index). Any-hit
/// traversal, near child first. Möller–Trumbore with a barycentric slack of 1e-9 (triangles of
/// one face share their nodes, faces share their edges' discretisation, so the slack closes
/// the cracks rounding could open).
#include "mesh_oracle.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IntCurvesFace_Intersector.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <gp_Lin.hxx>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <numeric>
#include <random>

namespace sv::test {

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

// ---------------------------------------------------------------------------------------------
// FaceSampler

FaceSampler::FaceSampler(const TopoDS_Shape& shape, unsigned seed) : shape_(shape), seed_(seed) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  diag_ = box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) faces_.push_back(TopoDS::Face(ex.Current()));
  cache_.resize(faces_.size());
  uncertainty_.assign(faces_.size(), -1);
}

const FaceSamples& FaceSampler::samples(size_t k, int grid) {
  auto it = cache_[k].find(grid);
  if (it != cache_[k].end()) return it->second;
  FaceSamples& out = cache_[k][grid];
  out.grid = grid;
  const TopoDS_Face& face = faces_[k];
  std::seed_seq seq{seed_, static_cast<unsigned>(k), static_cast<unsigned>(grid)};
  std::mt19937 rng(seq);
  std::uniform_real_distribution<double> U(0, 1);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  BRepTopAdaptor_FClass2d fc(face, 1e-9);
  BRepAdaptor_Surface s(face);
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const double u = u0 + (u1 - u0) * (i + U(rng)) / grid;
      const double v = v0 + (v1 - v0) * (j + U(rng)) / grid;
      if (fc.Perform(gp_Pnt2d(u, v)) != TopAbs_IN) continue;
      BRepLProp_SLProps p(s, u, v, 1, 1e-12);
      if (!p.IsNormalDefined()) continue;
      FaceSample fs;
      fs.w = p.D1U().Crossed(p.D1V()).Magnitude();
      fs.n = p.Normal();
      if (face.Orientation() == TopAbs_REVERSED) fs.n.Reverse();
      fs.p = p.Value();
      fs.cell = i * grid + j;
      fs.u = u;
      fs.v = v;
      out.samples.push_back(fs);
    }
  return out;
}

std::vector<OracleFace> FaceSampler::run(const gp_Dir& d, const Blocked& blocked, int coarse, int fine,
                                         double sigmaLimit) {
  std::vector<OracleFace> out;
  for (size_t k = 0; k < faces_.size(); ++k) {
    OracleFace f;
    for (int grid : {coarse, fine}) {
      const FaceSamples& S = samples(k, grid);
      std::vector<double> w(grid * grid, 0);
      std::vector<int> in(grid * grid, -1);
      double sw = 0, swIn = 0;
      for (const FaceSample& s : S.samples) {
        sw += s.w;
        w[s.cell] = s.w;
        in[s.cell] = 0;
        if (!(s.n.Dot(d) < -kFacing)) continue;
        if (!blocked(k, s)) {
          swIn += s.w;
          in[s.cell] = 1;
        }
      }
      // Only cells next to a cell of the other class can hold the boundary: the others have
      // variance 0 under jittered sampling; each boundary cell at most 1/4.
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
      f.fraction = sw > 0 ? swIn / sw : 0;
      f.sigmaBound = sw > 0 ? 0.5 * std::sqrt(sw2) / sw : 1;
      f.sampled = sw > 0;
      f.grid = grid;
      if (f.sigmaBound <= sigmaLimit) break;
    }
    if (uncertainty_[k] < 0) uncertainty_[k] = areaUncertainty(faces_[k]);
    f.areaUncertainty = uncertainty_[k];
    out.push_back(f);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// OcctRayOracle

OcctRayOracle::OcctRayOracle(FaceSampler& sampler)
    : sampler_(sampler), inter_(std::make_unique<IntCurvesFace_ShapeIntersector>()) {
  inter_->Load(sampler.shape(), 1e-7 * sampler.diagonal());
}
OcctRayOracle::~OcctRayOracle() = default;

bool OcctRayOracle::blocked(const FaceSample& s, const gp_Dir& d) {
  ++rays_;
  // From just off the surface (along n, which the ray also climbs away from): no touch of the
  // point's own surface near it.
  const gp_Pnt start = s.p.Translated(gp_Vec(s.n) * (kLiftRel * sampler_.diagonal()));
  inter_->Perform(gp_Lin(start, d.Reversed()), 0, Precision::Infinite());
  return inter_->IsDone() && inter_->NbPnt() > 0;
}

std::vector<OracleFace> OcctRayOracle::run(const gp_Dir& d, int coarse, int fine, double sigmaLimit) {
  return sampler_.run(d, [&](size_t, const FaceSample& s) { return blocked(s, d); }, coarse, fine, sigmaLimit);
}

// ---------------------------------------------------------------------------------------------
// MeshOracle

namespace {

using V3 = std::array<double, 3>;
inline V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

struct Tri {
  V3 v0, e1, e2;
  int face;  ///< canonical face (first explorer index of the IsSame class)
};

struct Node {
  V3 lo, hi;
  int first = 0, count = 0;  ///< leaf: triangles [first, first+count); inner: count 0, children first, first+1
};

constexpr double kBarySlack = 1e-9;
constexpr double kMeshAreaRel = 1e-3;
constexpr int kLeaf = 4;

}  // namespace

struct MeshOracle::Impl {
  std::vector<Tri> tris;
  std::vector<Node> nodes;
  std::vector<int> canon;          ///< explorer index → canonical index
  std::vector<double> deflection;  ///< per canonical face
  std::vector<bool> planar;        ///< per canonical face
  double maxDeflection = 0;
  std::vector<std::unique_ptr<BRepAdaptor_Surface>> adaptors;  ///< per canonical face, for curvatures
  std::vector<std::unique_ptr<IntCurvesFace_Intersector>> faceInter;  ///< per canonical face, exact own-face rays
  std::vector<std::vector<int>> neighbourLists;  ///< per canonical face: the canonical faces sharing an edge
  bool neighboursBuilt = false;
  std::vector<int> unreliable;  ///< canonical faces whose mesh's area is off (kMeshAreaRel)
  std::vector<Bnd_Box> unreliableBox;
  const std::vector<int>& neighbours(int f, FaceSampler& sampler) {
    if (!neighboursBuilt) {
      neighboursBuilt = true;
      neighbourLists.assign(sampler.size(), {});
      TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
      TopExp::MapShapesAndAncestors(sampler.shape(), TopAbs_EDGE, TopAbs_FACE, edgeFaces);
      TopTools_IndexedMapOfShape faces;
      std::vector<int> faceCanon;
      for (size_t k = 0; k < sampler.size(); ++k) {
        if (faces.Add(sampler.face(k)) > static_cast<int>(faceCanon.size())) faceCanon.push_back(canon[k]);
      }
      for (int e = 1; e <= edgeFaces.Extent(); ++e) {
        std::vector<int> fs;
        for (const TopoDS_Shape& x : edgeFaces(e)) {
          const int i = faces.FindIndex(x);
          if (i > 0) fs.push_back(faceCanon[i - 1]);
        }
        for (int a : fs)
          for (int b : fs)
            if (a != b && std::find(neighbourLists[a].begin(), neighbourLists[a].end(), b) == neighbourLists[a].end())
              neighbourLists[a].push_back(b);
      }
      for (auto& l : neighbourLists) std::sort(l.begin(), l.end());
    }
    return neighbourLists[f];
  }
  std::unique_ptr<OcctRayOracle> occt;

  int build(std::vector<int>& idx, std::vector<V3>& cent, int b, int e) {
    const int me = static_cast<int>(nodes.size());
    nodes.emplace_back();
    Node n;
    n.lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    n.hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    V3 clo = n.lo, chi = n.hi;
    for (int k = b; k < e; ++k) {
      const Tri& t = tris[idx[k]];
      for (int a = 0; a < 3; ++a) {
        const double p0 = t.v0[a], p1 = t.v0[a] + t.e1[a], p2 = t.v0[a] + t.e2[a];
        n.lo[a] = std::min({n.lo[a], p0, p1, p2});
        n.hi[a] = std::max({n.hi[a], p0, p1, p2});
        clo[a] = std::min(clo[a], cent[idx[k]][a]);
        chi[a] = std::max(chi[a], cent[idx[k]][a]);
      }
    }
    if (e - b <= kLeaf) {
      n.first = b;
      n.count = e - b;
      nodes[me] = n;
      return me;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (chi[a] - clo[a] > chi[axis] - clo[axis]) axis = a;
    const int mid = (b + e) / 2;
    std::nth_element(idx.begin() + b, idx.begin() + mid, idx.begin() + e, [&](int x, int y) {
      return cent[x][axis] < cent[y][axis] || (cent[x][axis] == cent[y][axis] && x < y);
    });
    // Children adjacent: the left one right after the parent is not guaranteed, so store both.
    const int l = build(idx, cent, b, mid);
    const int r = build(idx, cent, mid, e);
    (void)r;
    n.first = l;  // r == the node after l's subtree; kept in `second` below
    n.count = 0;
    nodes[me] = n;
    second.resize(nodes.size());
    second[me] = r;
    return me;
  }
  std::vector<int> second;  ///< inner node → its right child
};

MeshOracle::MeshOracle(FaceSampler& sampler, const Options& options)
    : sampler_(sampler), options_(options), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const double diag = sampler.diagonal();
  auto t0 = std::chrono::steady_clock::now();
  BRepMesh_IncrementalMesh mesher(sampler.shape(), options.deflectionRel * diag, Standard_False, options.angular,
                                  Standard_False);
  auto t1 = std::chrono::steady_clock::now();
  stats_.meshMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
  TopTools_IndexedMapOfShape map;
  m.canon.resize(sampler.size());
  m.deflection.assign(sampler.size(), 1e-9 * diag);
  m.planar.assign(sampler.size(), false);
  for (size_t k = 0; k < sampler.size(); ++k) {
    const TopoDS_Face& face = sampler.face(k);
    const int before = map.Extent();
    const int id = map.Add(face) - 1;
    // The canonical index of an IsSame class: its first explorer index.
    if (id == before) {
      m.canon[k] = static_cast<int>(k);
    } else {
      for (size_t j = 0; j < k; ++j)
        if (sampler.face(j).IsSame(face)) {
          m.canon[k] = m.canon[j];
          break;
        }
      continue;  // meshed once
    }
    m.planar[k] = BRepAdaptor_Surface(face, Standard_False).GetType() == GeomAbs_Plane;
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull()) continue;
    m.deflection[k] = std::max(m.deflection[k], tri->Deflection());
    if (std::getenv("SV_ORACLE_VERBOSE"))
      std::printf("face %zu: %d triangles, deflection %.3g (%.2g diag)\n", k + 1, tri->NbTriangles(), tri->Deflection(),
                  tri->Deflection() / diag);
    stats_.maxDeflection = std::max(stats_.maxDeflection, tri->Deflection());
    const gp_Trsf tr = loc.Transformation();
    std::vector<V3> nodes(tri->NbNodes() + 1);
    for (int i = 1; i <= tri->NbNodes(); ++i) {
      const gp_Pnt p = tri->Node(i).Transformed(tr);
      nodes[i] = {p.X(), p.Y(), p.Z()};
    }
    double meshArea = 0;
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      m.tris.push_back({nodes[a], sub(nodes[b], nodes[a]), sub(nodes[c], nodes[a]), static_cast<int>(k)});
      const V3 cr = cross(m.tris.back().e1, m.tris.back().e2);
      meshArea += 0.5 * std::sqrt(dot(cr, cr));
    }
    {
      // A face whose mesh's area is off its own by more than kMeshAreaRel has holes or slivers
      // in its mesh (wrenchnut.stp: 4 faces 0.2-0.5 % short): rays the mesh lets through are
      // tested on it exactly (OCCT's intersector on that face, when the ray meets its box).
      GProp_GProps g;
      BRepGProp::SurfaceProperties(face, g, 1e-9);
      if (std::abs(meshArea - g.Mass()) > kMeshAreaRel * g.Mass()) {
        m.unreliable.push_back(static_cast<int>(k));
        Bnd_Box b;
        BRepBndLib::Add(face, b, Standard_False);
        b.Enlarge(1e-6 * diag);
        m.unreliableBox.push_back(b);
      }
    }
    if (std::getenv("SV_ORACLE_VERBOSE")) {
      GProp_GProps g;
      BRepGProp::SurfaceProperties(face, g, 1e-9);
      std::printf("face %zu: mesh area %.9g, face area %.9g, relative %.3g\n", k + 1, meshArea, g.Mass(),
                  (meshArea - g.Mass()) / g.Mass());
    }
  }
  stats_.triangles = m.tris.size();
  m.maxDeflection = std::max(stats_.maxDeflection, 1e-9 * diag);
  std::vector<int> idx(m.tris.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<V3> cent(m.tris.size());
  for (size_t i = 0; i < m.tris.size(); ++i)
    for (int a = 0; a < 3; ++a) cent[i][a] = m.tris[i].v0[a] + (m.tris[i].e1[a] + m.tris[i].e2[a]) / 3;
  if (!m.tris.empty()) m.build(idx, cent, 0, static_cast<int>(idx.size()));
  std::vector<Tri> sorted(m.tris.size());
  for (size_t i = 0; i < idx.size(); ++i) sorted[i] = m.tris[idx[i]];
  m.tris.swap(sorted);
  stats_.bvhMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
}

MeshOracle::~MeshOracle() = default;

std::pair<int, double> MeshOracle::nearestNode(const gp_Pnt& q) const {
  std::pair<int, double> best{-1, HUGE_VAL};
  const V3 x = {q.X(), q.Y(), q.Z()};
  for (const Tri& T : impl_->tris)
    for (const V3& v : {T.v0, V3{T.v0[0] + T.e1[0], T.v0[1] + T.e1[1], T.v0[2] + T.e1[2]},
                        V3{T.v0[0] + T.e2[0], T.v0[1] + T.e2[1], T.v0[2] + T.e2[2]}}) {
      const V3 dd = sub(v, x);
      const double dist = std::sqrt(dot(dd, dd));
      if (dist < best.second) best = {T.face + 1, dist};
    }
  return best;
}

namespace {

/// One ray through the BVH: is there a clear hit (see the file's comment); `ambiguousOwn` /
/// `ambiguousOther` set when a hit below the clear height was seen (of the own face, of another).
/// Heights are measured along n from p; `extra` is added to the clear height.
struct RayQuery {
  V3 o, r, inv, p, n;
  int own;
  double tMin, extra;
  bool ambiguousOwn = false, ambiguousOther = false;
  int hitFace = -1;
  double hitT = 0, hitH = 0;
  double nearDeflection = 0;  ///< the largest δ of the faces of the triangles tested
  bool skipOwn = false;
  bool anyHit = false;  ///< any hit of another face counts, at any height
};

}  // namespace

bool MeshOracle::blocked(size_t face, const FaceSample& s, const gp_Dir& d) {
  Impl& m = *impl_;
  ++stats_.rays;
  if (m.nodes.empty()) return false;
  const double diag = sampler_.diagonal();
  const int own = m.canon[face];
  const double lift = 2 * m.deflection[own] + kLiftRel * diag;
  const V3 n = {s.n.X(), s.n.Y(), s.n.Z()};
  const V3 p = {s.p.X(), s.p.Y(), s.p.Z()};
  const V3 r = {-d.X(), -d.Y(), -d.Z()};
  bool skipOwn = false;  // the own face decided exactly (below): its triangles left out
  auto cast = [&](RayQuery& q) -> bool {
    int stack[128];
    int sp = 0;
    stack[sp++] = 0;
    auto boxHit = [&](const Node& b, double& tn) {
      double t0 = q.tMin, t1 = HUGE_VAL;
      for (int a = 0; a < 3; ++a) {
        double ta = (b.lo[a] - q.o[a]) * q.inv[a], tb = (b.hi[a] - q.o[a]) * q.inv[a];
        if (std::isnan(ta) || std::isnan(tb)) {  // r[a] == 0 with o on the slab's plane
          if (q.o[a] < b.lo[a] || q.o[a] > b.hi[a]) return false;
          continue;
        }
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      tn = t0;
      return t0 <= t1 * (1 + 1e-12) + 1e-15 * diag;  // a little slack for the boxes' rounding
    };
    while (sp > 0) {
      const int ni = stack[--sp];
      const Node& b = m.nodes[ni];
      ++stats_.nodesVisited;
      if (b.count > 0) {
        for (int k = b.first; k < b.first + b.count; ++k) {
          const Tri& T = m.tris[k];
          if (q.skipOwn && T.face == q.own) continue;
          q.nearDeflection = std::max(q.nearDeflection, m.deflection[T.face]);
          const V3 pv = cross(q.r, T.e2);
          const double det = dot(T.e1, pv);
          if (det == 0) continue;
          const double id = 1 / det;
          const V3 tv = sub(q.o, T.v0);
          const double u = dot(tv, pv) * id;
          if (u < -kBarySlack || u > 1 + kBarySlack) continue;
          const V3 qv = cross(tv, T.e1);
          const double v = dot(q.r, qv) * id;
          if (v < -kBarySlack || u + v > 1 + kBarySlack) continue;
          const double t = dot(T.e2, qv) * id;
          if (!(t > q.tMin)) continue;
          const V3 hit = {q.o[0] + t * q.r[0], q.o[1] + t * q.r[1], q.o[2] + t * q.r[2]};
          const double h = dot(n, sub(hit, q.p));
          const double clear = 4 * std::max(m.deflection[q.own], m.deflection[T.face]) + 2 * kLiftRel * diag + q.extra;
          if (q.anyHit && T.face != q.own) {
            q.hitFace = T.face;
            return true;
          }
          if (h > clear) {
            q.hitFace = T.face;
            q.hitT = t;
            q.hitH = h;
            return true;
          }
          if (T.face == q.own && m.planar[q.own]) continue;  // a plane cannot block its own points
          (T.face == q.own ? q.ambiguousOwn : q.ambiguousOther) = true;
        }
        continue;
      }
      const int l = b.first, rr = m.second[ni];
      double tl = 0, tr = 0;
      const bool hl = boxHit(m.nodes[l], tl), hr = boxHit(m.nodes[rr], tr);
      if (sp + 2 > 128) continue;  // cannot happen with a median split (depth ~ log2 N)
      if (hl && hr) {
        stack[sp++] = tl <= tr ? rr : l;  // the near one on top
        stack[sp++] = tl <= tr ? l : rr;
      } else if (hl) {
        stack[sp++] = l;
      } else if (hr) {
        stack[sp++] = rr;
      }
    }
    return false;
  };
  auto query = [&](const V3& o, double extra) {
    RayQuery q;
    q.o = o;
    q.r = r;
    q.inv = {1 / r[0], 1 / r[1], 1 / r[2]};
    q.p = p;
    q.n = n;
    q.own = own;
    q.tMin = 1e-12 * diag;
    q.extra = extra;
    q.skipOwn = skipOwn;
    return q;
  };
  if (options_.grazing && !m.planar[own]) {
    // The lift moves where a grazing ray meets its own face again where the face curves up to
    // the ray (concave along the ray's tangent direction w): with normal curvature κ > 0 toward
    // the outward normal and the ray at angle θ over the tangent plane, the exact ray meets the
    // surface again at x0 = 2·tanθ/κ, the lifted one at x1 = (tanθ + sqrt(tan²θ + 2κL))/κ: a
    // shift of ~L/tanθ, but of sqrt(2L/κ) ≫ L once tan²θ ≲ 2κL (a bore pulled nearly along its
    // axis: 0.1 % of its samples in part_undercut, the first version's largest disagreement).
    // Those samples are ambiguous: tanθ < 4·sqrt(2κL) (the re-hit then moves by < 1.5 %).
    // Convex along w (κ ≤ 0): no re-hit, the lift changes nothing.
    const double sinT = -s.n.Dot(d), tanT = sinT / std::sqrt(std::max(1e-300, 1 - sinT * sinT));
    if (tanT < 0.5) {  // cheap pre-filter
      if (m.adaptors.size() <= static_cast<size_t>(own)) m.adaptors.resize(sampler_.size());
      if (!m.adaptors[own]) m.adaptors[own] = std::make_unique<BRepAdaptor_Surface>(sampler_.face(own));
      gp_Pnt P;
      gp_Vec Su, Sv, Suu, Svv, Suv;
      m.adaptors[own]->D2(s.u, s.v, P, Su, Sv, Suu, Svv, Suv);
      // w = the ray's direction projected on the tangent plane; (a, b) with a·Su + b·Sv = w.
      const gp_Vec r3(-d.X(), -d.Y(), -d.Z()), nv(s.n.XYZ());
      const gp_Vec w = r3 - nv * r3.Dot(nv);
      const double E = Su.Dot(Su), F = Su.Dot(Sv), G = Sv.Dot(Sv), det = E * G - F * F;
      double kn = HUGE_VAL;  // undefined: ambiguous
      if (w.Magnitude() > 1e-12 && det > 0) {
        const double wu = w.Dot(Su), wv = w.Dot(Sv);
        const double a = (G * wu - F * wv) / det, b = (E * wv - F * wu) / det;
        const gp_Vec dd = Suu * (a * a) + Suv * (2 * a * b) + Svv * (b * b);  // second derivative along w
        kn = dd.Dot(nv) / w.SquareMagnitude();  // > 0: the face bends toward the outward normal
      }
      if (kn > 0 && tanT < 4 * std::sqrt(2 * kn * lift)) {
        // The own face alone exactly (OCCT's intersector on that face, from p + kLiftRel·diag·n
        // as the reference oracle does), the other faces on the mesh with the own face's
        // triangles left out.
        ++stats_.grazingRetests;
        if (m.faceInter.size() < sampler_.size()) m.faceInter.resize(sampler_.size());
        if (!m.faceInter[own])
          m.faceInter[own] = std::make_unique<IntCurvesFace_Intersector>(sampler_.face(own), 1e-7 * diag);
        const gp_Pnt start = s.p.Translated(gp_Vec(s.n) * (kLiftRel * diag));
        m.faceInter[own]->Perform(gp_Lin(start, d.Reversed()), 0, Precision::Infinite());
        if (m.faceInter[own]->IsDone() && m.faceInter[own]->NbPnt() > 0) {
          last_ = {true, false, own, 0, 0};
          return true;
        }
        skipOwn = true;
        // A ray grazing its own face runs within ~δ of it for long and may meet a neighbour
        // right at their common edge, where the mesh's chords leave a sliver of the
        // neighbour uncovered (mambo_s34 along +x: a plane met within 0.01 of its trim by 3 % of
        // a face's rays, all missed by the mesh): the faces sharing an edge with the own face
        // are decided exactly too.
        for (int nb : m.neighbours(own, sampler_)) {
          if (m.faceInter[nb] == nullptr)
            m.faceInter[nb] = std::make_unique<IntCurvesFace_Intersector>(sampler_.face(nb), 1e-7 * diag);
          m.faceInter[nb]->Perform(gp_Lin(start, d.Reversed()), 0, Precision::Infinite());
          if (m.faceInter[nb]->IsDone() && m.faceInter[nb]->NbPnt() > 0) {
            last_ = {true, false, nb, 0, 0};
            return true;
          }
        }
      }
    }
  }
  RayQuery central = query({p[0] + lift * n[0], p[1] + lift * n[1], p[2] + lift * n[2]}, 0);
  const bool hit = cast(central);
  bool ambiguous = !hit && (central.ambiguousOwn || central.ambiguousOther);
  if (!ambiguous && options_.lowRay && (!hit || central.hitFace != own)) {
    // The lift (2·δ_own, up to 3e-4·diag on coarse B-spline faces) can carry the start past a
    // neighbour near a concave edge (wrenchnut.stp: side walls under a lip, met 0.02-0.3 from p
    // by the exact ray, not by the lifted one). A second ray from p + kLiftRel·diag·n, the own
    // face left out, any other face's hit counting: when it and the lifted ray disagree about
    // other faces, the sample is ambiguous.
    RayQuery low = query({p[0] + kLiftRel * diag * n[0], p[1] + kLiftRel * diag * n[1], p[2] + kLiftRel * diag * n[2]}, 0);
    low.skipOwn = true;
    low.anyHit = true;
    ++stats_.offsetRays;
    if (cast(low) != hit) ambiguous = true;
  }
  if (!ambiguous && options_.fatRay) {
    // The exact part lies within δ of the mesh, so its projection along the ray within δ of the
    // mesh's (projection is 1-Lipschitz): when the mesh rays at ±ρ (ρ ≥ 2·δ, below)
    // across the ray all agree with it, the exact ray is taken to agree too; otherwise it runs
    // near a shadow's or silhouette's boundary (a mesh's chords lie inside a convex surface,
    // its shadow is a little smaller) and is ambiguous. Near hits of the offset rays (their
    // start may sit below the own face's mesh) are not counted.
    // ρ: twice the largest deflection among the own face and the faces of the triangles the
    // central ray was tested against (those in the leaves whose boxes it crossed: the faces it
    // passes near), not the part's largest (a few coarse B-spline faces would widen every band).
    const double rho = 2 * std::max(m.deflection[own], central.nearDeflection);
    const V3 e1 = [&] {
      const V3 a = std::abs(r[0]) < 0.6 ? V3{1, 0, 0} : V3{0, 1, 0};
      V3 c = cross(r, a);
      const double l = std::sqrt(dot(c, c));
      return V3{c[0] / l, c[1] / l, c[2] / l};
    }();
    const V3 e2 = cross(r, e1);
    for (const auto& [a, b] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
      const V3 off = {central.o[0] + rho * (a * e1[0] + b * e2[0]), central.o[1] + rho * (a * e1[1] + b * e2[1]),
                      central.o[2] + rho * (a * e1[2] + b * e2[2])};
      RayQuery q = query(off, rho);
      ++stats_.offsetRays;
      if (cast(q) != hit) {
        ambiguous = true;
        break;
      }
    }
  }
  last_ = {hit, ambiguous, central.hitFace, central.hitT, central.hitH};
  if (!ambiguous && !hit && !m.unreliable.empty()) {
    const gp_Pnt start = s.p.Translated(gp_Vec(s.n) * (kLiftRel * diag));
    const gp_Lin line(start, d.Reversed());
    if (m.faceInter.size() < sampler_.size()) m.faceInter.resize(sampler_.size());
    for (size_t k = 0; k < m.unreliable.size(); ++k) {
      if (m.unreliableBox[k].IsOut(line)) continue;
      const int f = m.unreliable[k];
      if (!m.faceInter[f]) m.faceInter[f] = std::make_unique<IntCurvesFace_Intersector>(sampler_.face(f), 1e-7 * diag);
      m.faceInter[f]->Perform(line, 0, Precision::Infinite());
      ++stats_.unreliableRays;
      if (m.faceInter[f]->IsDone() && m.faceInter[f]->NbPnt() > 0) {
        last_ = {true, false, f, 0, 0};
        return true;
      }
    }
  }
  if (!ambiguous) return hit;
  // Without OCCT: a curved own face's low hits are taken as its mesh's error, other faces' as
  // genuine blockers; a disagreement of the offset rays keeps the central ray's answer.
  if (!options_.occtRetest) return hit || central.ambiguousOther;
  ++stats_.retests;
  if (!m.occt) m.occt = std::make_unique<OcctRayOracle>(sampler_);
  return m.occt->blocked(s, d);
}

std::vector<OracleFace> MeshOracle::run(const gp_Dir& d, int coarse, int fine, double sigmaLimit) {
  return sampler_.run(d, [&](size_t k, const FaceSample& s) { return blocked(k, s, d); }, coarse, fine, sigmaLimit);
}

}  // namespace sv::test
