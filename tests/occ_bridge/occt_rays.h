#pragma once
/// Shared by the ray caster's OCCT test and its benchmark: the same STEP file read by OCCT
/// (the bridge's healed shape, so face indices match Face::sourceIndex), seeded rays through
/// the model's box, OCCT's IntCurvesFace_ShapeIntersector hits, and the 3D distance of a point
/// to a face's edges (to leave out hits within rounding of a face boundary).
#include <BRepAdaptor_Surface.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_Curve.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <NCollection_DataMap.hxx>
#include <Precision.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ShapeMapHasher.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Lin.hxx>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <memory>
#include <random>
#include <vector>

#include <glm/glm.hpp>

namespace sv::test {

/// The STEP files of a folder (.step, .stp, either case), sorted; none when it is absent.
inline std::vector<std::string> stepFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".step" || ext == ".stp" || ext == ".STEP" || ext == ".STP") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Ray {
  glm::dvec3 o, d;  ///< d unit
};

/// n rays from a sphere of radius diag about the box centre towards uniform points of the box.
inline std::vector<Ray> raysThroughBox(const glm::dvec3& lo, const glm::dvec3& hi, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  const glm::dvec3 c = 0.5 * (lo + hi);
  const double diag = glm::length(hi - lo);
  std::vector<Ray> rays;
  for (int k = 0; k < n; ++k) {
    glm::dvec3 s(N(rng), N(rng), N(rng));
    s = glm::normalize(s);
    const glm::dvec3 o = c + diag * s;
    const glm::dvec3 target = lo + glm::dvec3(U(rng), U(rng), U(rng)) * (hi - lo);
    rays.push_back({o, glm::normalize(target - o)});
  }
  return rays;
}

struct OcctHit {
  int face = -1;  ///< explorer index
  double t = 0;   ///< along the unit direction
  glm::dvec3 p{0.0};
  double u = 0, v = 0;
};

/// The shape's faces in TopExp_Explorer order and a map face → first explorer index.
struct OcctFaces {
  std::vector<TopoDS_Face> faces;
  NCollection_DataMap<TopoDS_Shape, int, TopTools_ShapeMapHasher> index;
  explicit OcctFaces(const TopoDS_Shape& shape) {
    for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
      const TopoDS_Face f = TopoDS::Face(ex.Current());
      if (!index.IsBound(f)) index.Bind(f, static_cast<int>(faces.size()));
      faces.push_back(f);
    }
  }
  int of(const TopoDS_Face& f) const { return index.IsBound(f) ? index.Find(f) : -1; }
};

inline std::vector<OcctHit> occtHits(IntCurvesFace_ShapeIntersector& inter, const OcctFaces& faces, const Ray& r) {
  inter.Perform(gp_Lin(gp_Pnt(r.o.x, r.o.y, r.o.z), gp_Dir(r.d.x, r.d.y, r.d.z)), 0, Precision::Infinite());
  std::vector<OcctHit> out;
  if (!inter.IsDone()) return out;
  for (int i = 1; i <= inter.NbPnt(); ++i) {
    OcctHit h;
    const gp_Pnt p = inter.Pnt(i);
    h.p = glm::dvec3(p.X(), p.Y(), p.Z());
    h.t = inter.WParameter(i);
    h.face = faces.of(inter.Face(i));
    h.u = inter.UParameter(i), h.v = inter.VParameter(i);
    out.push_back(h);
  }
  return out;
}

/// The nearest OCCT hit (Perform and the least WParameter), as a benchmark would use it.
inline bool occtFirstHit(IntCurvesFace_ShapeIntersector& inter, const Ray& r, glm::dvec3& p) {
  inter.Perform(gp_Lin(gp_Pnt(r.o.x, r.o.y, r.o.z), gp_Dir(r.d.x, r.d.y, r.d.z)), 0, Precision::Infinite());
  if (!inter.IsDone() || inter.NbPnt() == 0) return false;
  int best = 1;
  for (int i = 2; i <= inter.NbPnt(); ++i)
    if (inter.WParameter(i) < inter.WParameter(best)) best = i;
  const gp_Pnt q = inter.Pnt(best);
  p = glm::dvec3(q.X(), q.Y(), q.Z());
  return true;
}

/// n̂·d̂ with the outward normal of the OCCT face at (u, v); 0 where it is undefined.
inline double occtCosine(const TopoDS_Face& f, double u, double v, const glm::dvec3& d) {
  BRepAdaptor_Surface s(f);
  BRepLProp_SLProps pr(s, u, v, 1, 1e-12);
  if (!pr.IsNormalDefined()) return 0;
  gp_Dir n = pr.Normal();
  if (f.Orientation() == TopAbs_REVERSED) n.Reverse();
  return n.X() * d.x + n.Y() * d.y + n.Z() * d.z;
}

/// Distance of points to the edges of OCCT faces (3D curves), cached per face.
class EdgeDistance {
 public:
  explicit EdgeDistance(const OcctFaces& f) : faces_(f), cache_(f.faces.size()) {}
  /// Whether p is within r of an edge of face fi, or within that edge's own tolerance
  /// (BRep_Tool::Tolerance: OCCT's classification is ambiguous there); a projection failure
  /// counts as near.
  bool near(int fi, const glm::dvec3& p, double r) {
    auto& edges = get(fi);
    const gp_Pnt q(p.x, p.y, p.z);
    for (const auto& e : edges) {
      const double re = std::max(r, e.tolerance);
      double dmin = INFINITY;
      for (const auto& s : e.samples) dmin = std::min(dmin, glm::length(s - p));
      if (dmin - e.chord > re) continue;  // lower bound on the distance to the arc
      if (dmin <= re) return true;
      GeomAPI_ProjectPointOnCurve pr(q, e.curve, e.first, e.last);
      if (pr.NbPoints() == 0 || pr.LowerDistance() <= re) return true;
    }
    return false;
  }
  /// The distance of p to the edges of face fi and the largest edge tolerance (diagnostics).
  std::pair<double, double> distance(int fi, const glm::dvec3& p) {
    double d = INFINITY, tol = 0;
    const gp_Pnt q(p.x, p.y, p.z);
    for (const auto& e : get(fi)) {
      tol = std::max(tol, e.tolerance);
      for (const auto& s : e.samples) d = std::min(d, glm::length(s - p));
      GeomAPI_ProjectPointOnCurve pr(q, e.curve, e.first, e.last);
      if (pr.NbPoints() > 0) d = std::min(d, pr.LowerDistance());
    }
    return {d, tol};
  }

 private:
  struct E {
    Handle(Geom_Curve) curve;
    double first = 0, last = 0, chord = 0, tolerance = 0;
    std::vector<glm::dvec3> samples;
  };
  const std::vector<E>& get(int fi) {
    auto& c = cache_[fi];
    if (c) return *c;
    c = std::make_unique<std::vector<E>>();
    for (TopExp_Explorer ex(faces_.faces[fi], TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Edge ed = TopoDS::Edge(ex.Current());
      if (BRep_Tool::Degenerated(ed)) continue;
      E e;
      e.curve = BRep_Tool::Curve(ed, e.first, e.last);
      e.tolerance = BRep_Tool::Tolerance(ed);
      if (e.curve.IsNull()) continue;
      const int n = 64;
      for (int k = 0; k <= n; ++k) {
        const gp_Pnt x = e.curve->Value(e.first + (e.last - e.first) * k / n);
        e.samples.emplace_back(x.X(), x.Y(), x.Z());
        if (k > 0) e.chord = std::max(e.chord, glm::length(e.samples[k] - e.samples[k - 1]));
      }
      c->push_back(e);
    }
    return *c;
  }
  const OcctFaces& faces_;
  std::vector<std::unique_ptr<std::vector<E>>> cache_;
};

}  // namespace sv::test
