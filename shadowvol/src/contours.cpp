#include "shadowvol/contours.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <memory>
#include <numeric>

#include "shadowvol/trim.h"
#include "shadowvol/validation.h"

namespace sv {

using namespace tol::contours;  // tolerances.h

namespace {

/// Samples per knot span of a silhouette when looking for sign changes of c''·n (cusps).
constexpr int kCuspSamplesPerSpan = 16;
constexpr int kCuspMinSamples = 64;
constexpr int kCuspBisections = 60;
/// Samples along a contour piece when choosing the point that decides its orientation.
constexpr int kOrientSamples = 9;
/// A silhouette lies along a pcurve when each of kAlongCurveSamples + 1 points is within
/// kAlongRel of the domain extent of the pcurve's polygon of kAlongPcurveSamples chords.
constexpr int kAlongCurveSamples = 16;
constexpr int kAlongPcurveSamples = 4096;
constexpr int kSmoothSamples = 3;
/// Chords measuring whether an edge piece is shorter than the tolerance.
constexpr int kShortPieceSamples = 16;
/// A silhouette runs alongside an edge piece when it passes within this share of the piece's
/// length of its midpoint (silhouetteAlongside; measured on this many chords of the silhouette).
constexpr double kAlongsideShare = 0.25;
constexpr int kAlongsideChords = 512;

double orientationMeasure(const Curve3& c, const Light& light, double t, const glm::dvec3& shadowSide);

/// Which side of an edge piece's curve c the face of the co-edge lies on, seen from the light,
/// at c's parameter t (the edge's): the sign of orientationMeasure toward the face (> 0: c's
/// C' × V points into the face, i.e. into the shadow). `secondOrder` is set when the face runs
/// along the light at the edge and its points a finite step inside decided (0 is returned when
/// nothing decides).
double edgeSideMeasure(const Model& model, int coedge, const Curve3& c, double t, const TrimRegion& trim, const Light& light,
                       bool& secondOrder) {
  secondOrder = false;
  const glm::dvec3 d = inwardDirection(model, coedge, t, trim);
  const auto cd = c.derivs(t, 1);
  const double scale = glm::length(cd[1]) * glm::length(lightDirectionAt(light, cd[0]));
  const double m = orientationMeasure(c, light, t, d);
  if (!(scale > 0) || std::abs(m) > kEdgeFlatRel * scale) return m;
  // The face along the light at the edge: where its points inside the edge lie across the light.
  const CoEdge& ce = model.coedges[coedge];
  const BSplineSurface& s = model.faces[ce.face].surface;
  const glm::dvec2 uv = ce.pcurve.eval(t), duv = inwardDirectionUV(model, coedge, t, trim);
  const double ext = std::max(s.u1() - s.u0(), s.v1() - s.v0());
  const glm::dvec3 p0 = s.eval(std::clamp(uv.x, s.u0(), s.u1()), std::clamp(uv.y, s.v0(), s.v1()));
  for (double step : kEdgeSideSteps) {
    glm::dvec2 q = wrapIntoDomain(s, closedInU(s), closedInV(s), uv + step * ext * duv);
    q = {std::clamp(q.x, s.u0(), s.u1()), std::clamp(q.y, s.v0(), s.v1())};
    const glm::dvec3 delta = s.eval(q.x, q.y) - p0;
    const double l = glm::length(delta);
    if (!(l > 0)) continue;
    const double m2 = orientationMeasure(c, light, t, delta / l);
    if (std::abs(m2) > kEdgeFlatRel * scale) {
      secondOrder = true;
      return m2;
    }
  }
  return 0;
}

/// Which side of an edge piece's curve c (the edge's parameter, on [ta, tb]) the face of
/// `coedge` lies on, seen from the light: edgeSideMeasure where it is largest among
/// kOrientSamples points, a first-order decision anywhere on the piece preferred to one from
/// the face's points inside the edge. `m` > 0: c's C' × V points into the face; 0: nothing
/// decides. `normal` is the face's geometric normal at the deciding point.
struct EdgeSide {
  double m = 0;
  bool secondOrder = true;
  glm::dvec3 normal{0.0};
};

EdgeSide edgeSide(const Model& model, int coedge, const Curve3& c, double ta, double tb, const TrimRegion& trim,
                  const Light& light) {
  EdgeSide best;
  const CoEdge& ce = model.coedges[coedge];
  for (int j = 1; j <= kOrientSamples; ++j) {
    const double t = ta + (tb - ta) * j / (kOrientSamples + 1);
    bool second = false;
    const double m = edgeSideMeasure(model, coedge, c, t, trim, light, second);
    if (m == 0) continue;
    if ((best.secondOrder && !second) || (second == best.secondOrder && std::abs(m) > std::abs(best.m))) {
      best.m = m;
      best.secondOrder = second;
      const glm::dvec2 uv = ce.pcurve.eval(t);
      best.normal = model.faces[ce.face].surface.normal(uv.x, uv.y);
    }
  }
  return best;
}

/// The unit normal C'(t) × V of contour c's shadow surface at t (zero where it vanishes).
glm::dvec3 shadowNormal(const Curve3& c, const Light& light, double t) {
  const auto d = c.derivs(t, 1);
  const glm::dvec3 m = glm::cross(d[1], lightDirectionAt(light, d[0]));
  const double l = glm::length(m);
  return l > 0 ? m / l : m;
}

/// True iff the face of `coedge` folds back across the shadow surface of edge curve c within
/// `widthAbs` of the edge at t: to first order the face leaves the edge at the angle θ (the unit
/// side measure (Ĉ' × V̂)·d), and its curvature κ across the surface, measured kCurvatureStepRel
/// of the diagonal inside, bends it back when κ·θ < 0 — after about 2|θ|/|κ| from the edge, i.e.
/// within 2θ²/|κ| of the surface. Beyond that sliver the face lies on the other side, so its
/// first-order side says nothing about the shadow.
bool foldHidden(const Model& model, int coedge, const Curve3& c, double t, const TrimRegion& trim, const Light& light,
                double diag, double widthAbs) {
  const CoEdge& ce = model.coedges[coedge];
  const BSplineSurface& s = model.faces[ce.face].surface;
  const auto cd = c.derivs(t, 1);
  const glm::dvec3 T = glm::normalize(cd[1]), V = glm::normalize(lightDirectionAt(light, cd[0]));
  const glm::dvec3 across = glm::cross(T, V);
  const double theta = glm::dot(across, inwardDirection(model, coedge, t, trim));
  const glm::dvec2 uv = ce.pcurve.eval(t), duv = inwardDirectionUV(model, coedge, t, trim);
  const glm::dvec2 at{std::clamp(uv.x, s.u0(), s.u1()), std::clamp(uv.y, s.v0(), s.v1())};
  const SurfaceDerivs D = s.derivs(at.x, at.y);
  const double speed = glm::length(D.Su * duv.x + D.Sv * duv.y);
  if (!(speed > 0) || theta == 0) return false;
  glm::dvec2 q = wrapIntoDomain(s, closedInU(s), closedInV(s), at + (kCurvatureStepRel * diag / speed) * duv);
  q = {std::clamp(q.x, s.u0(), s.u1()), std::clamp(q.y, s.v0(), s.v1())};
  const glm::dvec3 delta = s.eval(q.x, q.y) - D.S;
  const double dist = glm::length(delta - glm::dot(delta, T) * T);
  if (!(dist > 0)) return false;
  const double kappa = 2 * (glm::dot(across, delta) - theta * dist) / (dist * dist);
  return kappa * theta < 0 && 2 * theta * theta / std::abs(kappa) < widthAbs;
}

/// True iff the two faces of shared-edge piece p have outward normals within kSmoothEdgeSine
/// of each other at kSmoothSamples points of it (the edge is smooth there, G1 to that angle).
bool smoothAcross(const Model& model, const EdgeContourPiece& p) {
  for (int j = 1; j <= kSmoothSamples; ++j) {
    const double t = p.ta + (p.tb - p.ta) * j / (kSmoothSamples + 1);
    glm::dvec3 n[2];
    for (int k = 0; k < 2; ++k) {
      const CoEdge& ce = model.coedges[k == 0 ? p.coedge : p.otherCoedge];
      const Face& f = model.faces[ce.face];
      const glm::dvec2 uv = ce.pcurve.eval(t);
      const glm::dvec3 m = f.surface.normal(std::clamp(uv.x, f.surface.u0(), f.surface.u1()),
                                            std::clamp(uv.y, f.surface.v0(), f.surface.v1()));
      const double l = glm::length(m);
      if (!(l > 0)) return false;
      n[k] = (f.reversed ? -1.0 : 1.0) * m / l;
    }
    if (glm::dot(n[0], n[1]) <= 0 || glm::length(glm::cross(n[0], n[1])) > kSmoothEdgeSine) return false;
  }
  return true;
}

/// True iff a silhouette of either face of shared-edge piece cs[k], seen from the light, passes
/// within kAlongsideShare of the piece's length of its midpoint (on kAlongsideChords chords):
/// it runs beside the piece rather than meeting it at an end. Such a piece is one sheet of a
/// bundle — the edge, and the faces' silhouettes where they fold back beside it (teapot_mug's
/// spout joint, wrenchnut.stp's edges 17 and 22) — each sheet oriented on its own, the edge's by
/// the lit face's side.
bool silhouetteAlongside(const std::vector<Contour>& cs, int k, const Light& light) {
  const Contour& c = cs[k];
  const glm::dvec3 p = c.xyz.eval(0.5 * (c.xyz.firstParam() + c.xyz.lastParam()));
  const glm::dvec3 V = glm::normalize(lightDirectionAt(light, p));
  const double reach = kAlongsideShare * c.length;
  // Seen from the light: points projected across V onto the plane through the midpoint.
  auto across = [&](const glm::dvec3& q) { return q - glm::dot(q - p, V) * V; };
  for (const Contour& s : cs) {
    if (s.kind != ContourKind::Silhouette || (s.sourceFace != c.sourceFace && s.sourceFace != c.otherFace)) continue;
    glm::dvec3 a = s.xyz.eval(s.xyz.firstParam());
    for (int j = 1; j <= kAlongsideChords; ++j) {
      const glm::dvec3 b = s.xyz.eval(s.xyz.firstParam() + (s.xyz.lastParam() - s.xyz.firstParam()) * j / kAlongsideChords);
      const glm::dvec3 a2 = across(a), ab = across(b) - a2;
      const double l2 = glm::dot(ab, ab);
      const double u = l2 > 0 ? std::clamp(glm::dot(p - a2, ab) / l2, 0.0, 1.0) : 0.0;
      if (glm::length(p - (a2 + u * ab)) < reach) return true;
      a = b;
    }
  }
  return false;
}

/// Shared-edge pieces on a smooth edge (`crossings`, indices into cs; smoothAcross) are no
/// fold of the edge: g < 0 there only where V·n is within the faces' normal mismatch of zero,
/// i.e. on the stretch between where a silhouette reaches the edge on one face and where it
/// leaves on the other (their fields change sign at slightly different points). The lit face's
/// side of the piece is then that of the mismatch, which decides nothing beyond a distance of
/// (mismatch)²/curvature — the faces' curvature decides (a dome split along a line, one half
/// tilted by 1e-4: the side from the lit face was reversed, seen by rays at 1e-7..1e-5 off the
/// 1e-4-long piece). The shadow side there is the silhouettes' own: the shadow surfaces meeting
/// at each end are all nearly tangent to the faces, and their normals point the same way. Each
/// end votes with the silhouette end nearest to it (within the larger of tolAbs and the edge's
/// tolerance); the piece is reversed when its normal points against theirs.
void alignCrossingPieces(std::vector<Contour>& cs, const std::vector<int>& crossings, const Model& model,
                         const Light& light, double tolAbs) {
  for (int k : crossings) {
    Contour& c = cs[k];
    const double tol = std::max(tolAbs, kEdgeTolFactor * model.edges[c.sourceEdge].tolerance);
    int vote = 0;
    for (const double tc : {c.xyz.firstParam(), c.xyz.lastParam()}) {
      const glm::dvec3 p = c.xyz.eval(tc);
      double nearest = tol, to = 0;
      int with = -1;
      for (size_t j = 0; j < cs.size(); ++j) {
        if (cs[j].kind != ContourKind::Silhouette) continue;
        for (const double te : {cs[j].xyz.firstParam(), cs[j].xyz.lastParam()}) {
          const double d = glm::length(cs[j].xyz.eval(te) - p);
          if (d <= nearest) nearest = d, with = static_cast<int>(j), to = te;
        }
      }
      if (with < 0) continue;
      const double agree = glm::dot(shadowNormal(c.xyz, light, tc), shadowNormal(cs[with].xyz, light, to));
      vote += agree > 0 ? 1 : agree < 0 ? -1 : 0;
    }
    if (vote < 0) {
      c.xyz = reverseCurve(c.xyz);
      c.againstFaceNormal = !c.againstFaceNormal;
    }
  }
}

double curveLength(const Curve3& c, int n = 256) {
  double len = 0;
  glm::dvec3 prev = c.eval(c.firstParam());
  for (int k = 1; k <= n; ++k) {
    const glm::dvec3 p = c.eval(c.firstParam() + (c.lastParam() - c.firstParam()) * k / n);
    len += glm::length(p - prev);
    prev = p;
  }
  return len;
}

struct Curvature {
  double h = 0;      ///< c''·n̂
  double scale = 0;  ///< magnitude of the terms, for a relative zero test
  glm::dvec3 n{0.0};  ///< unit geometric normal
};

Curvature curvatureAlongLight(const BSplineSurface& s, const Light& light, double u, double v) {
  const SurfaceDerivs D = s.derivs(u, v);
  Curvature c;
  const glm::dvec3 N = glm::cross(D.Su, D.Sv);
  const double ln = glm::length(N);
  if (ln == 0) return c;
  c.n = N / ln;
  glm::dvec3 V = lightDirectionAt(light, D.S);
  const double lv = glm::length(V);
  if (lv == 0) return c;
  V /= lv;
  // Eq. 6 in the least-squares sense (V lies in the tangent plane at a silhouette point).
  const double g11 = glm::dot(D.Su, D.Su), g12 = glm::dot(D.Su, D.Sv), g22 = glm::dot(D.Sv, D.Sv);
  const double r1 = glm::dot(D.Su, V), r2 = glm::dot(D.Sv, V);
  const double det = g11 * g22 - g12 * g12;
  if (det <= 0) return c;
  const double a = (r1 * g22 - r2 * g12) / det, b = (g11 * r2 - g12 * r1) / det;
  // Eq. 10.
  const glm::dvec3 second = D.Suu * (a * a) + D.Suv * (2 * a * b) + D.Svv * (b * b);
  c.h = glm::dot(second, c.n);
  c.scale = glm::length(D.Suu) * a * a + 2 * glm::length(D.Suv) * std::abs(a * b) + glm::length(D.Svv) * b * b;
  return c;
}

/// Points out of the shadow for curve c at t, given the shadowed side `shadowSide`: true iff
/// C'(t) × V(t) points away from it.
double orientationMeasure(const Curve3& c, const Light& light, double t, const glm::dvec3& shadowSide) {
  const auto d = c.derivs(t, 1);
  return glm::dot(glm::cross(d[1], lightDirectionAt(light, d[0])), shadowSide);
}

/// True iff the uv curve runs along the co-edge's pcurve (every sample within a tiny distance).
bool liesAlong(const Curve2& uv, const CoEdge& ce, const Edge& ed, const BSplineSurface& s) {
  const bool cu = closedInU(s), cv = closedInV(s);
  const double ext = std::max(s.u1() - s.u0(), s.v1() - s.v0());
  std::vector<glm::dvec2> pc(kAlongPcurveSamples + 1);
  for (int k = 0; k <= kAlongPcurveSamples; ++k)
    pc[k] = wrapIntoDomain(s, cu, cv, ce.pcurve.eval(ed.t0 + (ed.t1 - ed.t0) * k / kAlongPcurveSamples));
  double chord = 0;
  for (int k = 0; k < kAlongPcurveSamples; ++k) chord = std::max(chord, glm::length(pc[k + 1] - pc[k]));
  for (int j = 0; j <= kAlongCurveSamples; ++j) {
    const glm::dvec2 q = wrapIntoDomain(s, cu, cv, uv.eval(uv.firstParam() + (uv.lastParam() - uv.firstParam()) * j / kAlongCurveSamples));
    double d = INFINITY;
    for (int k = 0; k < kAlongPcurveSamples; ++k) {
      const glm::dvec2 a = pc[k], ab = pc[k + 1] - a;
      const double l2 = glm::dot(ab, ab);
      const double t = l2 > 0 ? std::clamp(glm::dot(q - a, ab) / l2, 0.0, 1.0) : 0.0;
      d = std::min(d, glm::length(q - (a + t * ab)));
    }
    // Chords of the dense polygon sag by at most ~chord²·curvature; allow a fraction of a chord.
    if (d > kAlongRel * ext + 0.01 * chord) return false;
  }
  return true;
}

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) { return p[x] == x ? x : p[x] = find(p[x]); }
  void unite(int a, int b) { p[find(a)] = find(b); }
};

/// Chain contours at their ends: two ends are one node when closer than the larger of their
/// tolerances — tolAbs, or the tolerance of the edge an end lies on (the file's own gap between
/// that edge's 3D curve and its pcurves, which separates an edge's contour from the silhouettes
/// that meet it on the faces).
std::vector<ContourLoop> chainLoops(const std::vector<Contour>& cs, const Model& model, double tolAbs) {
  const int n = static_cast<int>(cs.size());
  std::vector<glm::dvec3> ends;  // 2k: start of contour k, 2k+1: its end
  std::vector<double> endTol;
  auto edgeTol = [&](int e) { return e >= 0 ? std::max(tolAbs, kEdgeTolFactor * model.edges[e].tolerance) : tolAbs; };
  for (const auto& c : cs) {
    ends.push_back(c.xyz.eval(c.xyz.firstParam()));
    ends.push_back(c.xyz.eval(c.xyz.lastParam()));
    endTol.push_back(edgeTol(c.sourceEdge >= 0 ? c.sourceEdge : c.startEdge));
    endTol.push_back(edgeTol(c.sourceEdge >= 0 ? c.sourceEdge : c.endEdge));
  }
  const double maxTol = *std::max_element(endTol.begin(), endTol.end());
  UnionFind nodes(2 * n);
  // Sort along x so that near ends are found without comparing all pairs.
  std::vector<int> order(2 * n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ends[a].x < ends[b].x; });
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size() && ends[order[j]].x - ends[order[i]].x <= maxTol; ++j)
      if (glm::length(ends[order[i]] - ends[order[j]]) <= std::max(endTol[order[i]], endTol[order[j]]))
        nodes.unite(order[i], order[j]);
  for (int k = 0; k < n; ++k)
    if (glm::length(ends[2 * k] - ends[2 * k + 1]) <= std::min(endTol[2 * k], endTol[2 * k + 1])) nodes.unite(2 * k, 2 * k + 1);
  // Contours sharing a node are one component.
  UnionFind comp(n);
  std::map<int, int> firstAtNode;
  for (int e = 0; e < 2 * n; ++e) {
    const int node = nodes.find(e);
    auto it = firstAtNode.find(node);
    if (it == firstAtNode.end()) firstAtNode[node] = e / 2;
    else comp.unite(e / 2, it->second);
  }
  std::map<int, int> loopOf;
  std::vector<ContourLoop> loops;
  for (int k = 0; k < n; ++k) {
    const int r = comp.find(k);
    if (!loopOf.count(r)) {
      loopOf[r] = static_cast<int>(loops.size());
      loops.emplace_back();
    }
    loops[loopOf[r]].contours.push_back(k);
  }
  std::map<int, std::vector<int>> endsAtNode;
  for (int e = 0; e < 2 * n; ++e) endsAtNode[nodes.find(e)].push_back(e);
  // A node closes when the contour generator passes through it: an even number of boundary
  // ends (the open surface's boundary loops), and an even number of count-2 ends (silhouettes
  // and shared-edge pieces are closed curves on the surface) unless boundary ends meet there
  // too (a silhouette may end on an open boundary, which is split there).
  std::map<int, bool> nodeOk;
  for (const auto& [node, at] : endsAtNode) {
    int ones = 0, twos = 0;
    for (int e : at) (cs[e / 2].occlusion == 1 ? ones : twos) += 1;
    nodeOk[node] = ones % 2 == 0 && (ones > 0 || twos % 2 == 0);
  }
  for (auto& L : loops) {
    L.closed = true;
    for (int k : L.contours)
      for (int e : {2 * k, 2 * k + 1}) {
        const int node = nodes.find(e);
        for (int o : endsAtNode[node]) L.maxGap = std::max(L.maxGap, glm::length(ends[e] - ends[o]));
        if (!nodeOk[node]) {
          L.closed = false;
          L.openEnds.push_back(ends[e]);
          const Contour& c = cs[e / 2];
          std::string w = std::string(toString(c.kind)) + " of face " + std::to_string(model.faces[c.sourceFace].sourceIndex + 1);
          if (c.sourceEdge >= 0) w += " on edge " + std::to_string(c.sourceEdge + 1);
          const int meet = static_cast<int>(endsAtNode[node].size()) - 1;
          w += meet == 0 ? " meets no other contour" : " meets " + std::to_string(meet) + " contour end(s) of the wrong count";
          if (c.kind == ContourKind::Silhouette) w += std::string(" (solver: ") + toString(e % 2 ? c.endEnd : c.startEnd) + ")";
          L.why.push_back(std::move(w));
        }
      }
  }
  return loops;
}

}  // namespace

const char* toString(ContourKind k) {
  switch (k) {
    case ContourKind::Silhouette: return "silhouette";
    case ContourKind::SharedEdge: return "shared_edge";
    case ContourKind::Boundary: return "boundary";
  }
  return "silhouette";
}

glm::dvec3 lightDirectionAt(const Light& light, const glm::dvec3& p) {
  return light.kind == Light::Kind::Directional ? light.v : p - light.v;
}

double normalCurvatureAlongLight(const BSplineSurface& s, const Light& light, double u, double v) {
  return curvatureAlongLight(s, light, u, v).h;
}

double normalCurvatureAlongLightFD(const BSplineSurface& s, const Light& light, double u, double v, double h) {
  const SurfaceDerivs D = s.derivs(u, v);
  const glm::dvec3 N = glm::cross(D.Su, D.Sv);
  glm::dvec3 V = lightDirectionAt(light, D.S);
  V /= glm::length(V);
  const double g11 = glm::dot(D.Su, D.Su), g12 = glm::dot(D.Su, D.Sv), g22 = glm::dot(D.Sv, D.Sv);
  const double r1 = glm::dot(D.Su, V), r2 = glm::dot(D.Sv, V);
  const double det = g11 * g22 - g12 * g12;
  const double a = (r1 * g22 - r2 * g12) / det, b = (g11 * r2 - g12 * r1) / det;
  // c(t) = S(u + a t, v + b t): c'' ≈ (c(h) − 2 c(0) + c(−h)) / h². The stencil wraps across a
  // periodic seam (a point within h of it would otherwise evaluate S outside its domain).
  const glm::dvec3 cpp = (evalWrapped(s, u + a * h, v + b * h) - 2.0 * D.S + evalWrapped(s, u - a * h, v - b * h)) / (h * h);
  return glm::dot(cpp, N / glm::length(N));
}

namespace {
/// Validation (validation.h): a model or a light the solver does not accept is reported in
/// `out` (every face not finished, the problems listed), never solved. True when it is.
bool reportInvalid(const Model& model, const Light& light, LightContours& out) {
  std::vector<std::string> invalid = modelProblems(model);
  if (const std::string e = lightProblem(light); !e.empty()) invalid.insert(invalid.begin(), "light: " + e);
  if (!invalid.empty()) {
    out.interior.faces.resize(model.faces.size());
    for (FaceSilhouettes& f : out.interior.faces) {
      f.finished = false;
      f.message = "not solved: " + invalid.front();
    }
    out.interior.unfinishedFaces = static_cast<int>(model.faces.size());
    out.problems = std::move(invalid);
    return true;
  }
  return false;
}

/// The parameters at which the silhouette sc of `face` is cut: its ends and the sign changes
/// of c''·n between them (cusps seen from the light, section 4.1), located by bisection.
std::vector<double> cuspCuts(const Face& face, const SilhouetteCurve& sc, const Light& light) {
  const bool closedU = closedInU(face.surface), closedV = closedInV(face.surface);
  const double ta = sc.uv.firstParam(), tb = sc.uv.lastParam();
  const int spans = static_cast<int>(distinctKnots(sc.uv.knots).size()) - 1;
  const int n = std::max(kCuspMinSamples, kCuspSamplesPerSpan * spans);
  auto hAt = [&](double t) {
    const glm::dvec2 uv = wrapIntoDomain(face.surface, closedU, closedV, sc.uv.eval(t));
    return curvatureAlongLight(face.surface, light, uv.x, uv.y);
  };
  std::vector<double> cuts{ta};
  int prevSign = 0;
  double prevT = ta;
  for (int k = 0; k <= n; ++k) {
    const double t = ta + (tb - ta) * k / n;
    const Curvature c = hAt(t);
    const int sgn = std::abs(c.h) <= kFlatRel * c.scale ? 0 : (c.h > 0 ? 1 : -1);
    if (sgn == 0) continue;
    if (prevSign != 0 && sgn != prevSign) {
      double lo = prevT, hi = t;
      for (int it = 0; it < kCuspBisections; ++it) {
        const double m = 0.5 * (lo + hi);
        ((hAt(m).h > 0 ? 1 : -1) == prevSign ? lo : hi) = m;
      }
      const double cut = 0.5 * (lo + hi);
      // A cusp at an end of the curve (or two met in one sample step) cuts nothing.
      if (cut - cuts.back() > kMinPieceRel * (tb - ta) && tb - cut > kMinPieceRel * (tb - ta)) cuts.push_back(cut);
    }
    prevSign = sgn;
    prevT = t;
  }
  cuts.push_back(tb);
  return cuts;
}

/// A stretch of a silhouette between two cuts.
struct SilhouettePiece {
  Curve3 xyz;
  Curve2 uv;
  double a, b;  // parameter range
};

/// The pieces of sc between the cuts; on a closed curve the piece across its start joins the
/// last one (the start is no cusp), so that every piece runs from cusp to cusp.
std::vector<SilhouettePiece> cuspPieces(const SilhouetteCurve& sc, const std::vector<double>& cuts) {
  const double ta = sc.uv.firstParam(), tb = sc.uv.lastParam();
  std::vector<SilhouettePiece> pieces;
  for (size_t k = 0; k + 1 < cuts.size(); ++k)
    pieces.push_back({restrictCurve(sc.xyz, cuts[k], cuts[k + 1]), restrictCurve(sc.uv, cuts[k], cuts[k + 1]),
                      cuts[k], cuts[k + 1]});
  if (sc.closed && pieces.size() > 2) {
    SilhouettePiece& last = pieces.back();
    SilhouettePiece first = pieces.front();
    // An unwrapped uv loop ends a period away from its start: move the first piece there.
    const glm::dvec2 shift = sc.uv.eval(tb) - sc.uv.eval(ta);
    for (auto& P : first.uv.poles) P += glm::dvec3(shift * P.z, 0.0);
    const std::vector<double> b{last.a, last.b, last.b + (first.b - first.a)};
    last.xyz = joinCurves<3>({last.xyz, first.xyz}, b);
    last.uv = joinCurves<2>({last.uv, first.uv}, b);
    last.b = b[2];
    pieces.erase(pieces.begin());
  }
  return pieces;
}

/// One piece of the silhouette sc of face f as a contour, oriented (Algorithm 2) from the point
/// of the piece where c''·n is largest relative to its scale.
Contour orientedSilhouettePiece(const Model& model, size_t f, const SilhouetteCurve& sc, SilhouettePiece& pc, const Light& light) {
  const Face& face = model.faces[f];
  const bool closedU = closedInU(face.surface), closedV = closedInV(face.surface);
  const double ta = sc.uv.firstParam(), tb = sc.uv.lastParam();
  Contour c;
  c.kind = ContourKind::Silhouette;
  c.sourceFace = static_cast<int>(f);
  c.occlusion = 2;
  c.maxResidual = sc.maxResidual;
  c.maxDistance = sc.maxDistance;
  c.xyz = std::move(pc.xyz);
  c.uv = std::move(pc.uv);
  // Only the curve's own ends lie on trim edges (cusp cuts are interior points).
  c.startEdge = !sc.closed && pc.a == ta ? sc.startEdge : -1;
  c.endEdge = !sc.closed && pc.b == tb ? sc.endEdge : -1;
  if (!sc.closed && pc.a == ta) c.startEnd = sc.startEnd;
  if (!sc.closed && pc.b == tb) c.endEnd = sc.endEnd;
  // Orientation from the point of the piece where c''·n is largest (relative to scale).
  double best = -1, bestT = 0.5 * (pc.a + pc.b);
  Curvature bestC;
  for (int j = 1; j <= kOrientSamples; ++j) {
    const double t = pc.a + (pc.b - pc.a) * j / (kOrientSamples + 1);
    const glm::dvec2 uvt = wrapIntoDomain(face.surface, closedU, closedV, c.uv->eval(t));
    const Curvature cv = curvatureAlongLight(face.surface, light, uvt.x, uvt.y);
    const double rel = cv.scale > 0 ? std::abs(cv.h) / cv.scale : 0;
    if (rel > best) best = rel, bestT = t, bestC = cv;
  }
  const glm::dvec3 shadowSide = (bestC.h > 0 ? 1.0 : -1.0) * bestC.n;
  if (orientationMeasure(c.xyz, light, bestT, shadowSide) > 0) {
    c.xyz = reverseCurve(c.xyz);
    *c.uv = reverseCurve(*c.uv);
    std::swap(c.startEdge, c.endEdge);
    std::swap(c.startEnd, c.endEnd);
  }
  // Algorithm 2's "reverse": the shadow normal ends up opposite the outward normal.
  const glm::dvec3 outward = (face.reversed ? -1.0 : 1.0) * bestC.n;
  c.againstFaceNormal = glm::dot(shadowSide, outward) > 0;
  c.length = curveLength(c.xyz);
  return c;
}

/// Contours of the shared-edge and boundary pieces (kinds, counts, orientation by the face's
/// side); `crossings` gets the indices of the shared-edge pieces oriented later, after the
/// silhouettes meeting them (alignCrossingPieces), and `unlitFolds` those of the pieces whose
/// unlit face folds back across their shadow surface within the sliver (foldHidden), which are
/// crossings unless a silhouette runs alongside (silhouetteAlongside).
void edgeContourList(const Model& model, const EdgeContours& ec, const Light& light, double diag, double tolAbs,
                     LightContours& out, std::vector<int>& crossings, std::vector<int>& unlitFolds) {
  std::map<int, std::unique_ptr<TrimRegion>> trims;
  const std::set<int> zeroCoedge(ec.zeroCoedges.begin(), ec.zeroCoedges.end());
  for (const EdgeContourPiece& p : ec.pieces) {
    try {
      const Edge& ed = model.edges[p.edge];
      // A piece shorter than the tolerance lies between two sign changes that are one point
      // at the model's accuracy (a silhouette crossing a G1 edge, seen from both faces): no
      // contour; the silhouettes on either side meet across it.
      if (curveLength(restrictCurve(*ed.curve, p.ta, p.tb), kShortPieceSamples) <= tolAbs) {
        ++out.tinyEdgePiecesDropped;
        continue;
      }
      Contour c;
      c.kind = p.shared ? ContourKind::SharedEdge : ContourKind::Boundary;
      c.occlusion = p.shared ? 2 : 1;
      c.sourceEdge = p.edge;
      c.sourceFace = model.coedges[p.coedge].face;
      c.otherFace = p.otherCoedge >= 0 ? model.coedges[p.otherCoedge].face : -1;
      c.ta = p.ta;
      c.tb = p.tb;
      c.xyz = restrictCurve(*ed.curve, p.ta, p.tb);
      auto trimOf = [&](int face) -> const TrimRegion& {
        auto& trim = trims[face];
        if (!trim) trim = std::make_unique<TrimRegion>(model.faces[face], model);
        return *trim;
      };
      // The face lies on the side of its inward direction: that side is shadowed (edgeSide).
      // Where the edge is smooth (the faces' normals agree within kSmoothEdgeSine), the piece
      // is a silhouette's crossing of the edge, oriented after the silhouettes
      // (alignCrossingPieces).
      // An edge along which both faces' fields vanish (an edge-on ring: the faces' silhouette
      // runs along the edge, between sign changes of the side just inside, oneSidedChanges) is
      // no crossing: its side is the lit face's, a finite step inside (edgeSide's second order).
      const bool alongSilhouette = p.shared && zeroCoedge.count(p.coedge) && zeroCoedge.count(p.otherCoedge);
      const EdgeSide side = edgeSide(model, p.coedge, c.xyz, p.ta, p.tb, trimOf(c.sourceFace), light);
      const double tMid = 0.5 * (p.ta + p.tb);
      if (p.shared && !alongSilhouette) {
        if (smoothAcross(model, p) ||
            foldHidden(model, p.coedge, c.xyz, tMid, trimOf(c.sourceFace), light, diag, kHiddenFoldRel * diag))
          crossings.push_back(static_cast<int>(out.contours.size()));
        else if (foldHidden(model, p.otherCoedge, c.xyz, tMid, trimOf(c.otherFace), light, diag, kHiddenFoldRel * diag))
          unlitFolds.push_back(static_cast<int>(out.contours.size()));
      }
      glm::dvec3 nrm = side.normal;
      if (side.m > 0) c.xyz = reverseCurve(c.xyz);
      if (side.m == 0 && !p.shared) {
        // A free edge of a face that runs along the light at every order (a wall along the
        // light, its edge across it): nothing on the face decides, the shadow lies behind the
        // face, on its material side, so C' × V points along the outward normal (ec_turbine-A's
        // open hub wall under +z: the rulings of its lower edge ran up inside the wall, met the
        // fillet above it from behind and ended there, leaving the shadow on the blade root open).
        const double tm = 0.5 * (p.ta + p.tb);
        const glm::dvec2 uv = model.coedges[p.coedge].pcurve.eval(tm);
        nrm = model.faces[c.sourceFace].surface.normal(uv.x, uv.y);
        const glm::dvec3 outward = (model.faces[c.sourceFace].reversed ? -1.0 : 1.0) * nrm;
        if (glm::dot(shadowNormal(c.xyz, light, tm), outward) < 0) c.xyz = reverseCurve(c.xyz);
      }
      // The shadow normal is ±(C' × V); compare it with the source face's outward normal.
      const double tm = 0.5 * (c.xyz.firstParam() + c.xyz.lastParam());
      const auto d = c.xyz.derivs(tm, 1);
      const glm::dvec3 m = glm::cross(d[1], lightDirectionAt(light, d[0]));
      const glm::dvec3 outward = (model.faces[c.sourceFace].reversed ? -1.0 : 1.0) * nrm;
      c.againstFaceNormal = glm::dot(m, outward) < 0;
      c.length = curveLength(c.xyz);
      out.contours.push_back(std::move(c));
    } catch (const std::exception& e) {
      out.problems.push_back("edge " + std::to_string(p.edge + 1) + ": its contour could not be built: " + e.what());
    }
  }
}
}  // namespace

LightContours modelContours(const Model& model, const Light& light, const ContourOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  LightContours out;
  // Validation (validation.h): a model or a light the solver does not accept is reported
  // (every face not finished, the problems listed), never solved.
  if (reportInvalid(model, light, out)) return out;
  const double diag = model.box.diagonal() > 0 ? model.box.diagonal() : 1.0;
  ModelSilhouetteOptions mo = opt.interior;
  if (mo.face.diagonal <= 0) mo.face.diagonal = diag;
  out.interior = modelSilhouettes(model, light, mo);
  // Cancelled (not a deadline, which keeps the edge contours whole): no edge contours.
  if (mo.cancel != nullptr && mo.cancel->cancelRequested()) {
    out.problems.push_back("cancelled: no edge contours");
    return out;
  }

  // Edge contours: shared-edge silhouettes (Eq. 5) and free boundaries.
  std::vector<FaceField> fields;
  fields.reserve(model.faces.size());
  for (const Face& face : model.faces) fields.push_back(faceField(face.surface, light, diag));
  const EdgeContours ec = edgeContours(model, fields, light, true, mo.cancel);
  out.edges = ec.stats;
  out.problems = ec.problems;
  // A silhouette lying along an edge of its face (F vanishes along the co-edge) is the edge's
  // contour, decided there by the sides of both faces: not repeated as an interior curve.
  std::vector<std::vector<int>> zeroOnFace(model.faces.size());
  for (int c : ec.zeroCoedges) zeroOnFace[model.coedges[c].face].push_back(c);

  // Interior silhouettes: split at sign changes of c''·n (cusps), orient each piece.
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const Face& face = model.faces[f];
    for (const SilhouetteCurve& sc : out.interior.faces[f].curves) {
      try {
        if (std::any_of(zeroOnFace[f].begin(), zeroOnFace[f].end(),
                        [&](int c) { return liesAlong(sc.uv, model.coedges[c], model.edges[model.coedges[c].edge], face.surface); })) {
          ++out.onEdgeDropped;
          continue;
        }
        const std::vector<double> cuts = cuspCuts(face, sc, light);
        out.cuspSplits += static_cast<int>(cuts.size()) - 2;
        std::vector<SilhouettePiece> pieces = cuspPieces(sc, cuts);
        for (SilhouettePiece& pc : pieces) out.contours.push_back(orientedSilhouettePiece(model, f, sc, pc, light));
      } catch (const std::exception& e) {
        // Never lost silently: reported, the rest goes on.
        out.problems.push_back("face " + std::to_string(face.sourceIndex + 1) + ": a silhouette could not be oriented: " + e.what());
      }
    }
  }

  const double tolAbs = mo.face.tol * diag;
  std::vector<int> crossings;  // shared-edge pieces whose faces straddle their shadow surface
  std::vector<int> unlitFolds;
  edgeContourList(model, ec, light, diag, tolAbs, out, crossings, unlitFolds);
  for (int k : unlitFolds)
    if (!silhouetteAlongside(out.contours, k, light)) crossings.push_back(k);

  alignCrossingPieces(out.contours, crossings, model, light, tolAbs);
  out.crossingPieces = static_cast<int>(crossings.size());

  out.loops = out.contours.empty() ? std::vector<ContourLoop>{} : chainLoops(out.contours, model, opt.loopTolRel * diag);
  out.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sv
