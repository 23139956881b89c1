/// \file ray_caster.cpp
/// Exact ray casting against trimmed rational Bézier patches (see ray_caster.h).
///
/// Method. A bounding-volume hierarchy (median split, pbrt-v3 §4.3 "BVH construction" with
/// the flattened node layout of §4.3.4) over the Bézier patches of every face; each leaf's box
/// is the box of the patch's Cartesian poles (convex hull property for positive weights). The
/// ray o + t·d is the intersection of two planes a_k·x = c_k with a_1, a_2 ⟂ d orthonormal
/// (Kajiya 1982; Nishita, Sederberg & Kakimoto 1990, "Ray tracing trimmed rational surface
/// patches"); on a patch Sw = (wP, w) each plane distance f_k = a_k·(wP − w·o) is a polynomial
/// in Bernstein form. Their common zeros are isolated by subdivision with sign pruning (the
/// convex hull property: a sub-patch whose coefficients of f_1 or f_2 all have one sign holds no
/// root), stopped as soon as a cone test proves the map (f_1, f_2) injective on the sub-patch
/// (the cones of its u- and v-difference vectors are separated, so det J keeps one sign and
/// f(p) − f(q) = Δu·A + Δv·B with det(A, B) ≠ 0: at most one root), then Newton in (s, t) on
/// the Cartesian 2×2 system a_k·(S(s, t) − o) = 0 to full precision. Roots found on both sides
/// of a sub-patch or patch border are merged per face in 3D. Near-tangent rays (accessibility's
/// rulings start within 1e-9..1e-5·diag of a face, tangent to it) are cut short by two sound
/// prunings: the hull of the (f_1, f_2) coefficients kept off the origin in some direction (found
/// by Gilbert's iteration; near tangency it is the surface normal) by a margin that covers every
/// kept touch, and the ray parameter's range of a sub-patch against (tmin, tmax).
#include "shadowvol/ray_caster.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "shadowvol/bezier_extraction.h"
#include "shadowvol/knots.h"
#include "shadowvol/tolerances.h"
#include "shadowvol/trim.h"

namespace sv {

using namespace tol::rays;  // the ray caster's tolerances (tolerances.h)

namespace {

// ---- Work bounds (the tolerances are in tolerances.h, sv::tol::rays) --------------------
/// Most sub-patches visited per ray and patch (a guard against pathological input).
constexpr int kMaxSubPatches = 1 << 16;
/// Patches bent beyond kFlatRel are split at construction at most this many times.
constexpr int kMaxPreSplit = 4;
/// Steps of Gilbert's iteration in the hull test of the plane distances (hullClearOfOrigin).
constexpr int kHullIterations = 8;
/// BVH leaves hold at most this many patches.
constexpr int kLeafSize = 2;

constexpr int kMaxOrder = tol::kMaxDegree + 1;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Patches and faces ---------------------------------------------------------------------
struct Patch {
  int face = -1;
  int du = 0, dv = 0;
  size_t offset = 0;  ///< first homogeneous pole in Impl::poles
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  Box box;
  double wmax = 1;
  /// hullClearOfOrigin's margin (homogeneous units): a sub-patch whose distances' hull stays this
  /// far from the origin holds no point within kTouchRel of the ray, nor within kSubMargin of one.
  double touchMargin = kInf;
  /// Bound on |∂S/∂s| + |∂S/∂t| (local parameters) of the rational patch: how far a root kept
  /// kSubMargin outside a sub-patch may lie from it.
  double lipschitz = kInf;
  double wmin = 0;  ///< smallest weight (≤ 0: the bounds above are not used)
  bool planar = false;
  glm::dvec3 planeN{0.0};
  double planeC = 0;
};

/// The trim of a face, classified like TrimRegion::inside (even–odd rule over its loops; points
/// within eps of a loop count as inside) but fast and exact near the loops:
/// - the loops are TrimRegion's polygons, each vertex keeping its co-edge and pcurve parameter;
/// - the polygon edges are sorted into horizontal bands of v (each edge in every band its v-range
///   ± (eps + chord) meets), so a query reads one band only;
/// - the polygon answer is exact farther than `chord` (the largest distance between a pcurve
///   span and its chord, measured at construction, with a safety factor) from every edge; nearer,
///   the point is projected onto the nearest co-edge's pcurve by Newton, and its side is the side
///   of the pcurve's normal whose offset point (beyond `chord`) the polygon classifies as inside.
struct TrimIndex {
  struct Seg {
    glm::dvec2 a, b;
    int coedge = -1;    ///< both ends on this co-edge's pcurve (−1: a chord across a vertex)
    double ta = 0, tb = 0;
  };
  const Model* model = nullptr;
  bool whole = true;
  bool closedU = false, closedV = false;
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1, eps = 0, extent = 1, chord = 0;
  double bandLo = 0, bandH = 1;
  int bands = 1;
  std::vector<Seg> segs;
  std::vector<int> bandStart, bandEdges;  ///< CSR: band b holds bandEdges[bandStart[b] .. bandStart[b+1])

  glm::dvec2 wrap(glm::dvec2 uv) const {
    if (closedU) {
      const double P = u1 - u0;
      uv.x = u0 + std::fmod(std::fmod(uv.x - u0, P) + P, P);
    }
    if (closedV) {
      const double P = v1 - v0;
      uv.y = v0 + std::fmod(std::fmod(uv.y - v0, P) + P, P);
    }
    return uv;
  }
  int band(double y) const {
    const double f = std::floor((y - bandLo) / bandH);
    return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(bands - 1)));
  }
  static double segDist(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, double* f = nullptr) {
    const glm::dvec2 ab = b - a;
    const double L2 = glm::dot(ab, ab);
    const double t = L2 > 0 ? std::clamp(glm::dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
    if (f) *f = t;
    return glm::length(p - (a + t * ab));
  }
  /// The polygon's even–odd parity at uv (wrapped), the nearest edge of its band and its distance.
  bool parity(glm::dvec2 uv, int& nearest, double& dist, double& along) const {
    const int b = band(uv.y);
    bool in = false;
    nearest = -1, dist = kInf;
    for (int k = bandStart[b]; k < bandStart[b + 1]; ++k) {
      const Seg& s = segs[bandEdges[k]];
      double f;
      const double d = segDist(uv, s.a, s.b, &f);
      if (d < dist) dist = d, nearest = bandEdges[k], along = f;
      if ((s.a.y > uv.y) != (s.b.y > uv.y)) {
        const double x = s.a.x + (uv.y - s.a.y) * (s.b.x - s.a.x) / (s.b.y - s.a.y);
        if (uv.x < x) in = !in;
      }
    }
    return in;
  }
  /// The foot of uv on the pcurve of segment k (Newton from the chord's parameter, kept in the
  /// segment's parameter range widened by one segment each side) and the pcurve's unit normal.
  void foot(int k, double along, glm::dvec2 uv, glm::dvec2& q, glm::dvec2& n) const {
    const Seg& s = segs[k];
    const Curve2& c = model->coedges[s.coedge].pcurve;
    const double lo = std::min(s.ta, s.tb), hi = std::max(s.ta, s.tb), w = hi - lo;
    double t = s.ta + along * (s.tb - s.ta);
    for (int it = 0; it < 20; ++it) {
      const auto D = c.derivs(t, 2);
      const glm::dvec2 r = D[0] - uv;
      const double g = glm::dot(r, D[1]), h = glm::dot(D[1], D[1]) + glm::dot(r, D[2]);
      if (!(h > 0)) break;
      const double tn = std::clamp(t - g / h, lo - w, hi + w);
      const bool done = std::abs(tn - t) <= 1e-15 * std::max(1.0, std::abs(t));
      t = tn;
      if (done) break;
    }
    const auto D = c.derivs(t, 1);
    q = D[0];
    const double L = glm::length(D[1]);
    n = L > 0 ? glm::dvec2(-D[1].y, D[1].x) / L : glm::dvec2(0.0);
  }
  /// The exact classification near a loop: returns 1 inside, 0 outside, −1 undecided (use the
  /// polygon's answer); dist receives the distance to the pcurve.
  int refine(glm::dvec2 uv, int k, double along, double& dist) const {
    if (segs[k].coedge < 0) return -1;
    glm::dvec2 q, n;
    foot(k, along, uv, q, n);
    dist = glm::length(uv - q);
    if (dist <= eps) return 1;
    if (n == glm::dvec2(0.0)) return -1;
    const double side = glm::dot(uv - q, n) >= 0 ? 1.0 : -1.0;
    const glm::dvec2 probe = q + side * (3 * chord + 2 * eps) * n;
    int pk;
    double pd, pa;
    const bool in = parity(probe, pk, pd, pa);
    if (pd <= chord + eps) return -1;  // another loop near as well: no reliable probe
    return in ? 1 : 0;
  }
  bool inside(glm::dvec2 uv) const {
    if (whole) return true;
    uv = wrap(uv);
    int k;
    double d, along;
    const bool in = parity(uv, k, d, along);
    if (k < 0 || d > chord + eps) return in;
    if (d <= eps && chord == 0) return true;
    double exact;
    const int r = refine(uv, k, along, exact);
    return r < 0 ? (in || d <= eps) : r == 1;
  }
  /// Within r of a loop (r in parameter units), by the pcurve where the polygon is near.
  bool nearBoundary(glm::dvec2 uv, double r) const {
    if (whole) return false;
    uv = wrap(uv);
    for (int b = band(uv.y - r - chord), e = band(uv.y + r + chord); b <= e; ++b)
      for (int k = bandStart[b]; k < bandStart[b + 1]; ++k) {
        const Seg& s = segs[bandEdges[k]];
        double f;
        const double d = segDist(uv, s.a, s.b, &f);
        if (d > r + chord) continue;
        if (d <= r || s.coedge < 0) return true;
        glm::dvec2 q, n;
        foot(bandEdges[k], f, uv, q, n);
        if (glm::length(uv - q) <= r) return true;
      }
    return false;
  }
};

TrimIndex buildTrimIndex(const Face& face, const Model& model) {
  TrimIndex T;
  T.model = &model;
  const TrimRegion region(face, model);
  const BSplineSurface& s = face.surface;
  T.u0 = s.u0(), T.u1 = s.u1(), T.v0 = s.v0(), T.v1 = s.v1();
  T.closedU = closedInU(s), T.closedV = closedInV(s);
  T.extent = std::max(T.u1 - T.u0, T.v1 - T.v0);
  T.eps = 1e-9 * T.extent;  // TrimRegion's kInsideMarginRel
  T.whole = region.wholeDomain();
  if (T.whole) return T;
  // Step 1: each loop as TrimRegion samples it, with the origin of every vertex.
  double lo = kInf, hi = -kInf;
  for (size_t l = 0; l < region.polygons().size(); ++l) {
    const std::vector<glm::dvec2>& poly = region.polygons()[l];
    const std::vector<std::pair<int, double>>& origin = region.origins()[l];
    // Step 2: the edges (closing edge included) and the chord error of each pcurve span.
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      TrimIndex::Seg sg;
      sg.a = poly[j], sg.b = poly[i];
      if (i > 0 && origin[j].first == origin[i].first) {  // not the closing edge (a loop of one co-edge)
        sg.coedge = origin[j].first, sg.ta = origin[j].second, sg.tb = origin[i].second;
        const Curve2& c = model.coedges[sg.coedge].pcurve;
        for (double f : {0.25, 0.5, 0.75}) {
          double g;
          const double d = TrimIndex::segDist(c.eval(sg.ta + f * (sg.tb - sg.ta)), sg.a, sg.b, &g);
          T.chord = std::max(T.chord, kChordSafety * d);
        }
      }
      T.segs.push_back(sg);
      lo = std::min(lo, poly[i].y), hi = std::max(hi, poly[i].y);
    }
  }
  if (T.segs.empty()) {
    T.whole = true;
    return T;
  }
  // Step 3: bands of equal height over the polygons' v-range; each edge goes into every band
  // its v-range widened by eps + chord meets (so a query reads one band only).
  T.bands = std::clamp(static_cast<int>(T.segs.size() / 4), 1, 1 << 16);
  T.bandLo = lo;
  T.bandH = std::max((hi - lo) / T.bands, 1e-300);
  const double widen = T.eps + T.chord;
  auto range = [&](const TrimIndex::Seg& e) {
    return std::pair{T.band(std::min(e.a.y, e.b.y) - widen), T.band(std::max(e.a.y, e.b.y) + widen)};
  };
  std::vector<int> count(T.bands + 1, 0);
  for (const auto& e : T.segs) {
    const auto [b0, b1] = range(e);
    for (int b = b0; b <= b1; ++b) ++count[b + 1];
  }
  T.bandStart.assign(T.bands + 1, 0);
  for (int b = 0; b < T.bands; ++b) T.bandStart[b + 1] = T.bandStart[b] + count[b + 1];
  T.bandEdges.resize(T.bandStart[T.bands]);
  std::vector<int> fill(T.bandStart.begin(), T.bandStart.end() - 1);
  for (size_t k = 0; k < T.segs.size(); ++k) {
    const auto [b0, b1] = range(T.segs[k]);
    for (int b = b0; b <= b1; ++b) T.bandEdges[fill[b]++] = static_cast<int>(k);
  }
  return T;
}

/// The direction (0: u, 1: v) in which a patch's control net bends most — the largest distance
/// of a pole from the chord of its row (u) or column (v), relative to the pole box — or −1 when
/// both are below kFlatRel.
int bendDirection(const BezierPatch<glm::dvec4>& bp) {
  auto X = [&](int i, int j) { return glm::dvec3(bp.at(i, j)) / bp.at(i, j).w; };
  Box b;
  for (const auto& pw : bp.c) b.add(glm::dvec3(pw) / pw.w);
  const double size = b.diagonal();
  if (!(size > 0)) return -1;
  auto chordDev = [&](glm::dvec3 a, glm::dvec3 c, glm::dvec3 p) {
    const glm::dvec3 ac = c - a;
    const double L2 = glm::dot(ac, ac);
    const double t = L2 > 0 ? std::clamp(glm::dot(p - a, ac) / L2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ac));
  };
  double bu = 0, bv = 0;
  for (int j = 0; j <= bp.dv; ++j)
    for (int i = 1; i < bp.du; ++i) bu = std::max(bu, chordDev(X(0, j), X(bp.du, j), X(i, j)));
  for (int i = 0; i <= bp.du; ++i)
    for (int j = 1; j < bp.dv; ++j) bv = std::max(bv, chordDev(X(i, 0), X(i, bp.dv), X(i, j)));
  if (std::max(bu, bv) <= kFlatRel * size) return -1;
  return bu >= bv ? 0 : 1;
}

// ---- Hierarchy -----------------------------------------------------------------------------
struct Node {
  Box box;
  int offset = 0;  ///< leaf: first entry of Impl::order; interior: index of the second child
  int count = 0;   ///< patches in a leaf; 0 for an interior node
  int axis = 0;
};

/// Slab test (pbrt-v3 §3.9.2: tMax scaled by 1 + 2·gamma(3) so rounding never misses a box).
bool boxEntry(const Box& b, const glm::dvec3& o, const glm::dvec3& inv, double t0, double t1, double& tEnter) {
  for (int a = 0; a < 3; ++a) {
    double tn = (b.lo[a] - o[a]) * inv[a], tf = (b.hi[a] - o[a]) * inv[a];
    if (tn > tf) std::swap(tn, tf);
    if (std::isnan(tn)) tn = -kInf;  // 0·inf: the ray lies in the slab's plane
    if (std::isnan(tf)) tf = kInf;
    // Widen by the rounding of the two products whatever their signs (a flat box — a plane's
    // patch — met by a ray starting on it has tn = tf ≈ 0, and scaling a negative tf would
    // shrink the interval to nothing).
    tn -= std::abs(tn) * 2 * tol::gamma(3);
    tf += std::abs(tf) * 2 * tol::gamma(3);
    t0 = std::max(t0, tn);
    t1 = std::min(t1, tf);
    if (t0 > t1) return false;
  }
  tEnter = t0;
  return true;
}

// ---- Patch evaluation ----------------------------------------------------------------------
/// Homogeneous value and local first derivatives of a Bézier patch at (s, t) by de Casteljau
/// (the last two points of each reduction give the derivative).
void evalHomogeneous(const glm::dvec4* c, int du, int dv, double s, double t, glm::dvec4& P, glm::dvec4& Ps,
                     glm::dvec4& Pt) {
  std::array<glm::dvec4, kMaxOrder> val, der, tmp;
  for (int i = 0; i <= du; ++i) {
    const glm::dvec4* row = c + static_cast<size_t>(i) * (dv + 1);
    for (int j = 0; j <= dv; ++j) tmp[j] = row[j];
    for (int r = 1; r < dv; ++r)
      for (int j = 0; j <= dv - r; ++j) tmp[j] = (1 - t) * tmp[j] + t * tmp[j + 1];
    if (dv == 0) {
      val[i] = tmp[0];
      der[i] = glm::dvec4(0.0);
    } else {
      val[i] = (1 - t) * tmp[0] + t * tmp[1];
      der[i] = double(dv) * (tmp[1] - tmp[0]);
    }
  }
  for (int r = 1; r < du; ++r)
    for (int i = 0; i <= du - r; ++i) val[i] = (1 - s) * val[i] + s * val[i + 1];
  for (int r = 1; r <= du; ++r)
    for (int i = 0; i <= du - r; ++i) der[i] = (1 - s) * der[i] + s * der[i + 1];
  if (du == 0) {
    P = val[0];
    Ps = glm::dvec4(0.0);
  } else {
    P = (1 - s) * val[0] + s * val[1];
    Ps = double(du) * (val[1] - val[0]);
  }
  Pt = der[0];
}

struct CartesianEval {
  glm::dvec3 S, Ss, St;
};
CartesianEval evalCartesian(const glm::dvec4* c, int du, int dv, double s, double t) {
  glm::dvec4 P, Ps, Pt;
  evalHomogeneous(c, du, dv, s, t, P, Ps, Pt);
  CartesianEval e;
  e.S = glm::dvec3(P) / P.w;
  e.Ss = (glm::dvec3(Ps) - e.S * Ps.w) / P.w;
  e.St = (glm::dvec3(Pt) - e.S * Pt.w) / P.w;
  return e;
}

// ---- Ray frame -----------------------------------------------------------------------------
struct RayFrame {
  glm::dvec3 o, d, dn, inv, a1, a2;
  double d2 = 1;
};
RayFrame makeFrame(const glm::dvec3& o, const glm::dvec3& d) {
  RayFrame f;
  f.o = o, f.d = d, f.d2 = glm::dot(d, d), f.dn = d / std::sqrt(f.d2);
  f.inv = 1.0 / d;
  // Two orthonormal vectors ⟂ d (Duff et al. 2017, "Building an orthonormal basis, revisited").
  const glm::dvec3 n = f.dn;
  const double sign = std::copysign(1.0, n.z), a = -1.0 / (sign + n.z), b = n.x * n.y * a;
  f.a1 = glm::dvec3(1 + sign * n.x * n.x * a, sign * b, -sign * n.x);
  f.a2 = glm::dvec3(b, sign + n.y * n.y * a, -n.y);
  return f;
}

/// A root of one patch in local parameters.
struct Root {
  double s, t;
};

/// Per-call scratch of the patch intersector (no state shared between calls).
struct Scratch {
  struct Sub {
    double s0, s1, t0, t1;
    bool injective;  ///< proved on an ancestor (injectivity holds on every part)
  };
  std::vector<Sub> subs;
  std::vector<double> pool;  ///< coefficients of f_1 then f_2 per stacked sub-patch
  std::vector<Root> roots;
};

}  // namespace

struct RayCaster::Impl {
  const Model& model;
  double diag = 1;
  std::vector<Patch> patches;
  std::vector<glm::dvec4> poles;
  std::vector<TrimIndex> trims;
  std::vector<Node> nodes;
  std::vector<int> order;  ///< patch indices in leaf order
  RayCasterStats stats;

  explicit Impl(const Model& m);
  void addPatch(int face, const BezierPatch<glm::dvec4>& bp);
  int build(int begin, int end, std::vector<glm::dvec3>& centroids);
  void patchRoots(const Patch& P, const RayFrame& R, double tmin, double tmax, Scratch& sc) const;
  bool outOfReach(const Patch& P, const RayFrame& R, double tmin, double tmax, double& lo, double& hi) const;
  bool newton(const Patch& P, const RayFrame& R, double& s, double& t, bool damped, const double* box) const;
  template <class Visit>
  void traverse(const RayFrame& R, double tmin, const double& tmax, Visit&& visit) const;
  void patchHits(int pi, const RayFrame& R, double tmin, double tmax, Scratch& sc, std::vector<RayHit>& out) const;
};

// ---- Construction --------------------------------------------------------------------------
RayCaster::Impl::Impl(const Model& m) : model(m) {
  const auto start = std::chrono::steady_clock::now();
  // Step 1: the model's scale.
  Box all = m.box;
  for (const Face& f : m.faces) all.add(f.surface.poleBox());
  diag = std::max(all.diagonal(), 1e-300);
  // Step 2: the Bézier patches of every face, their pole boxes and planarity.
  for (size_t fi = 0; fi < m.faces.size(); ++fi) {
    const PatchGrid<glm::dvec4> grid = bezierPatches(m.faces[fi].surface);
    std::vector<std::pair<BezierPatch<glm::dvec4>, int>> work;
    for (const auto& bp : grid.patches) work.emplace_back(bp, 0);
    stats.spans += static_cast<long>(grid.patches.size());
    while (!work.empty()) {
      auto [bp, depth] = std::move(work.back());
      work.pop_back();
      // Curved patches are split (at most kMaxPreSplit times) so that the leaves' pole boxes
      // hug them: fewer boxes entered per ray, fewer clipping steps per patch.
      int dir = depth < kMaxPreSplit ? bendDirection(bp) : -1;
      if (dir >= 0) {
        auto halves = dir == 0 ? splitU(bp, 0.5) : splitV(bp, 0.5);
        work.emplace_back(std::move(halves.first), depth + 1);
        work.emplace_back(std::move(halves.second), depth + 1);
        continue;
      }
      addPatch(static_cast<int>(fi), bp);
    }
  }
  // Step 3: the trims.
  trims.reserve(m.faces.size());
  for (const Face& f : m.faces) trims.push_back(buildTrimIndex(f, m));
  // Step 4: the hierarchy.
  std::vector<glm::dvec3> centroids(patches.size());
  order.resize(patches.size());
  for (size_t i = 0; i < patches.size(); ++i) centroids[i] = patches[i].box.center(), order[i] = static_cast<int>(i);
  if (!patches.empty()) build(0, static_cast<int>(patches.size()), centroids);
  stats.nodes = static_cast<long>(nodes.size());
  stats.patches = static_cast<long>(patches.size());
  stats.buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// One leaf patch: its poles, pole box, largest weight and planarity.
void RayCaster::Impl::addPatch(int face, const BezierPatch<glm::dvec4>& bp) {
  Patch P;
  P.face = face;
  P.du = bp.du, P.dv = bp.dv;
  P.u0 = bp.u0, P.u1 = bp.u1, P.v0 = bp.v0, P.v1 = bp.v1;
  P.offset = poles.size();
  P.wmax = 0;
  glm::dvec3 centroid(0.0);
  for (const auto& pw : bp.c) {
    poles.push_back(pw);
    const glm::dvec3 x = glm::dvec3(pw) / pw.w;
    P.box.add(x);
    centroid += x;
    P.wmax = std::max(P.wmax, std::abs(pw.w));
  }
  centroid /= double(bp.c.size());
  // The hull test's margin: |F|∞ ≥ |u·F_hom| / (√2·wmax) on the sub-patch, and a root kept up to
  // kSubMargin (local) outside it moves F by at most kSubMargin times the derivative bound
  // (du + dv)·(box diagonal)·(wmax/wmin)² of the rational patch; kHullSafety on top.
  double wmin = kInf;
  for (const auto& pw : bp.c) wmin = std::min(wmin, pw.w);
  P.wmin = wmin;
  if (wmin > 0) {
    const double ratio = P.wmax / wmin;
    const double lipschitz = (bp.du + bp.dv) * P.box.diagonal() * ratio * ratio;
    P.lipschitz = lipschitz;
    P.touchMargin = kHullSafety * std::sqrt(2.0) * P.wmax * (kTouchRel * diag + kSubMargin * lipschitz);
  }
  // Plane normal from the corner diagonals; planar when every pole lies on it.
  auto X = [&](int i, int j) { return glm::dvec3(bp.at(i, j)) / bp.at(i, j).w; };
  const glm::dvec3 n = glm::cross(X(bp.du, bp.dv) - X(0, 0), X(0, bp.dv) - X(bp.du, 0));
  if (glm::length(n) > 0) {
    P.planeN = glm::normalize(n);
    P.planeC = glm::dot(P.planeN, centroid);
    P.planar = true;
    for (const auto& pw : bp.c)
      if (std::abs(glm::dot(P.planeN, glm::dvec3(pw) / pw.w) - P.planeC) > kPlanarRel * diag) P.planar = false;
  }
  patches.push_back(P);
}

/// Median split on the widest centroid axis (ties by patch index: deterministic); returns the node.
int RayCaster::Impl::build(int begin, int end, std::vector<glm::dvec3>& centroids) {
  const int id = static_cast<int>(nodes.size());
  nodes.emplace_back();
  Box b, cb;
  for (int i = begin; i < end; ++i) b.add(patches[order[i]].box), cb.add(centroids[order[i]]);
  nodes[id].box = b;
  if (end - begin <= kLeafSize) {
    nodes[id].offset = begin, nodes[id].count = end - begin;
    return id;
  }
  const glm::dvec3 ext = cb.hi - cb.lo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const int mid = (begin + end) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int a, int c) {
    return centroids[a][axis] < centroids[c][axis] || (centroids[a][axis] == centroids[c][axis] && a < c);
  });
  nodes[id].axis = axis;
  build(begin, mid, centroids);
  const int second = build(mid, end, centroids);
  nodes[id].offset = second;
  return id;
}

// ---- Newton ------------------------------------------------------------------------------
/// Newton on a_k·(S(s, t) − o) = 0 in local (s, t); damped (grazing, at the smallest width):
/// Levenberg–Marquardt steps that converge to the point of least distance |F| (the touch).
/// Gives up when the iterate leaves box = {s0, s1, t0, t1} (the sub-patch) by more than its
/// width: a root there belongs to another sub-patch. Returns whether it converged with a small residual.
bool RayCaster::Impl::newton(const Patch& P, const RayFrame& R, double& s, double& t, bool damped, const double* box) const {
  const glm::dvec4* c = poles.data() + P.offset;
  const int iters = damped ? 80 : 30;
  double res = kInf;
  bool converged = false;
  for (int it = 0; it < iters; ++it) {
    const CartesianEval e = evalCartesian(c, P.du, P.dv, s, t);
    const glm::dvec3 q = e.S - R.o;
    const double f1 = glm::dot(R.a1, q), f2 = glm::dot(R.a2, q);
    res = std::max(std::abs(f1), std::abs(f2));
    const double j11 = glm::dot(R.a1, e.Ss), j12 = glm::dot(R.a1, e.St), j21 = glm::dot(R.a2, e.Ss), j22 = glm::dot(R.a2, e.St);
    const double det = j11 * j22 - j12 * j21, jn = j11 * j11 + j12 * j12 + j21 * j21 + j22 * j22;
    double ds, dt;
    if (!damped && std::abs(det) > 1e-12 * jn) {
      ds = (j22 * f1 - j12 * f2) / det;
      dt = (j11 * f2 - j21 * f1) / det;
    } else if (jn > 0) {  // Gauss–Newton with a small Levenberg–Marquardt damping on |F|²
      const double lambda = (damped ? 1e-12 : 1e-6) * jn;
      const double a = j11 * j11 + j21 * j21 + lambda, b = j11 * j12 + j21 * j22, d = j12 * j12 + j22 * j22 + lambda;
      const double g1 = j11 * f1 + j21 * f2, g2 = j12 * f1 + j22 * f2, dd = a * d - b * b;
      ds = (d * g1 - b * g2) / dd;
      dt = (a * g2 - b * g1) / dd;
    } else {
      break;
    }
    s -= ds, t -= dt;
    // Off the patch (past kNewtonReach, where weights may vanish) or far off the sub-patch.
    if (!(std::abs(s - 0.5) <= 0.5 + kNewtonReach && std::abs(t - 0.5) <= 0.5 + kNewtonReach)) return false;
    const double ws = box[1] - box[0], wt = box[3] - box[2];
    if (s < box[0] - ws || s > box[1] + ws || t < box[2] - wt || t > box[3] + wt) return false;
    // Converged: a step below kNewtonStep, or a residual at the rounding level of S − o.
    const double noise = kNoiseUlps * tol::kMachineEpsilon * (glm::length(e.S) + glm::length(R.o));
    if ((std::abs(ds) < kNewtonStep && std::abs(dt) < kNewtonStep) || res <= noise) {
      const CartesianEval e2 = evalCartesian(c, P.du, P.dv, s, t);
      const glm::dvec3 q2 = e2.S - R.o;
      res = std::max(std::abs(glm::dot(R.a1, q2)), std::abs(glm::dot(R.a2, q2)));
      converged = true;
      break;
    }
  }
  return converged && res <= (damped ? kTouchRel : kResidualRel) * diag;
}

// ---- Ray–patch roots -----------------------------------------------------------------------
namespace {

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

/// The cone spanned by the u- (alongU) or v-difference vectors (Δf_1, Δf_2) of the net, as its
/// clockwise and counter-clockwise bounding vectors; false when the vectors do not lie in an open
/// half-plane (or one of them is 0).
bool coneOf(const double* f1, const double* f2, int du, int dv, bool alongU, glm::dvec2& cw, glm::dvec2& ccw) {
  bool first = true;
  const int ni = alongU ? du : du + 1, nj = alongU ? dv + 1 : dv;
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j) {
      const int a = i * (dv + 1) + j, b = alongU ? a + dv + 1 : a + 1;
      const glm::dvec2 v(f1[b] - f1[a], f2[b] - f2[a]);
      if (v.x == 0 && v.y == 0) return false;
      if (first) {
        cw = ccw = v, first = false;
        continue;
      }
      const bool pastCcw = cross2(ccw, v) > 0, beforeCw = cross2(v, cw) > 0;
      if (pastCcw && beforeCw) return false;  // in the opposite sector: the cone would reach 180°
      if (pastCcw) {
        if (cross2(cw, v) <= 0) return false;
        ccw = v;
      } else if (beforeCw) {
        if (cross2(v, ccw) <= 0) return false;
        cw = v;
      } else if (glm::dot(v, cw) < 0 && glm::dot(v, ccw) < 0) {
        return false;  // antiparallel to a cone bound
      }
    }
  return !first && cross2(cw, ccw) >= 0;
}

/// The cone test: det(A, B) keeps one strict sign for A in the u-cone and B in the v-cone (det is
/// bilinear and the cones convex: their four bounding pairs decide).
bool injective(const double* f1, const double* f2, int du, int dv) {
  glm::dvec2 ucw(0.0), uccw(0.0), vcw(0.0), vccw(0.0);
  if (!coneOf(f1, f2, du, dv, true, ucw, uccw) || !coneOf(f1, f2, du, dv, false, vcw, vccw)) return false;
  const double d[4] = {cross2(ucw, vcw), cross2(ucw, vccw), cross2(uccw, vcw), cross2(uccw, vccw)};
  const double scale = 1e-12 * (glm::length(ucw) + glm::length(uccw)) * (glm::length(vcw) + glm::length(vccw));
  return (d[0] > scale && d[1] > scale && d[2] > scale && d[3] > scale) ||
         (d[0] < -scale && d[1] < -scale && d[2] < -scale && d[3] < -scale);
}

/// Whether the convex hull of the points (f1_k, f2_k), k < n, keeps a distance above `margin` from
/// the origin along some direction: a unit u with u·(f1_k, f2_k) > margin for every k, found by
/// Gilbert's iteration towards the hull's point nearest the origin (each step moves the estimate
/// v to the point of the segment [v, p_k] nearest the origin, p_k the point of least v·p_k). Only a
/// direction that separates every point proves anything, so the answer is exact whatever the
/// iteration count (false: not proved).
bool hullClearOfOrigin(const double* f1, const double* f2, int n, double margin) {
  glm::dvec2 v(f1[0], f2[0]);
  for (int k = 1; k < n; ++k) {
    const glm::dvec2 p(f1[k], f2[k]);
    if (glm::dot(p, p) < glm::dot(v, v)) v = p;
  }
  for (int it = 0; it < kHullIterations; ++it) {
    const double len = glm::length(v);
    if (!(len > margin)) return false;
    int kmin = 0;
    double lo = kInf;
    for (int k = 0; k < n; ++k) {
      const double x = v.x * f1[k] + v.y * f2[k];
      if (x < lo) lo = x, kmin = k;
    }
    if (lo > margin * len) return true;
    const glm::dvec2 p(f1[kmin], f2[kmin]), e = p - v;
    const double e2 = glm::dot(e, e);
    if (!(e2 > 0)) return false;
    const double a = std::clamp(-glm::dot(v, e) / e2, 0.0, 1.0);
    if (a == 0) return false;  // no progress: v is (within rounding) the nearest point
    v += a * e;
  }
  return false;
}

/// Split a coefficient set at local x along u (alongU) or v: the part before x into L (may be
/// null), the part after into R (may be null); L or R may alias f.
void splitAt(const double* f, int du, int dv, bool alongU, double x, double* L, double* R) {
  std::array<double, kMaxOrder> tmp, left;
  const int n = alongU ? du : dv, lines = alongU ? dv + 1 : du + 1;
  for (int l = 0; l < lines; ++l) {
    auto idx = [&](int k) { return alongU ? k * (dv + 1) + l : l * (dv + 1) + k; };
    for (int k = 0; k <= n; ++k) tmp[k] = f[idx(k)];
    left[0] = tmp[0];
    for (int r = 1; r <= n; ++r) {
      for (int k = 0; k <= n - r; ++k) tmp[k] = (1 - x) * tmp[k] + x * tmp[k + 1];
      left[r] = tmp[0];
    }
    // tmp[k] now holds the right part's coefficient k (de Casteljau's last diagonal).
    if (R)
      for (int k = 0; k <= n; ++k) R[idx(k)] = tmp[k];
    if (L)
      for (int k = 0; k <= n; ++k) L[idx(k)] = left[k];
  }
}

/// Bézier clipping (Nishita, Sederberg & Kakimoto 1990): the range of local x along u (or v)
/// where the convex hull of the points (i/n, f_ij) meets the axis — the hull's crossings are
/// those of segments between points of opposite sign. Coefficients within tol of 0 count as 0.
/// Returns false when the hull misses the axis (no root).
bool clipRange(const double* f, int du, int dv, bool alongU, double tol, double& a, double& b) {
  const int n = alongU ? du : dv, lines = alongU ? dv + 1 : du + 1;
  std::array<double, kMaxOrder> lo, hi;
  for (int k = 0; k <= n; ++k) {
    lo[k] = kInf, hi[k] = -kInf;
    for (int l = 0; l < lines; ++l) {
      const double v = alongU ? f[k * (dv + 1) + l] : f[l * (dv + 1) + k];
      lo[k] = std::min(lo[k], v), hi[k] = std::max(hi[k], v);
    }
    lo[k] -= tol, hi[k] += tol;
  }
  a = kInf, b = -kInf;
  for (int i = 0; i <= n; ++i) {
    const double xi = double(i) / n;
    if (lo[i] <= 0 && hi[i] >= 0) a = std::min(a, xi), b = std::max(b, xi);
    for (int k = i + 1; k <= n; ++k) {
      const double xk = double(k) / n;
      // Segments between points of opposite sign (every pair of the two columns' ends).
      for (const auto& [yi, yk] : {std::pair{lo[i], lo[k]}, std::pair{lo[i], hi[k]}, std::pair{hi[i], lo[k]}, std::pair{hi[i], hi[k]}}) {
        if ((yi < 0) == (yk < 0)) continue;
        const double x = xi + (xk - xi) * yi / (yi - yk);
        a = std::min(a, x), b = std::max(b, x);
      }
    }
  }
  if (a > b) return false;
  a = std::max(0.0, a), b = std::min(1.0, b);
  return true;
}

}  // namespace

namespace {
/// Step 3 of patchRoots: the two plane distances f_k = a_k·(wP − w·o) of the n homogeneous
/// poles c, then where the bounds are kept (hasLo, hasHi) the ray parameter's offsets
/// h = d·(wP − w·o) − t_bound·|d|²·w, as consecutive arrays of n coefficients in pool.
void planeDistances(const glm::dvec4* c, int n, const RayFrame& R, bool hasLo, bool hasHi, double tmin, double tmax,
                    double* pool) {
  const double c1 = glm::dot(R.a1, R.o), c2 = glm::dot(R.a2, R.o), cd = glm::dot(R.d, R.o);
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 x(c[k]);
    pool[k] = glm::dot(R.a1, x) - c1 * c[k].w;
    pool[n + k] = glm::dot(R.a2, x) - c2 * c[k].w;
    const double g = glm::dot(R.d, x) - cd * c[k].w;
    if (hasLo) pool[2 * n + k] = g - tmin * R.d2 * c[k].w;
    if (hasHi) pool[(2 + hasLo) * n + k] = g - tmax * R.d2 * c[k].w;
  }
}

/// Step 4b of patchRoots: the zero of the net's linear part (corner differences) as patch
/// parameters (s, t) in the sub-patch; false when it lies well outside the sub-patch.
bool linearZero(const double* f1, const double* f2, int du, int dv, const Scratch::Sub& sub, double& s, double& t) {
  const int n = (du + 1) * (dv + 1);
  const int i10 = du * (dv + 1), i01 = dv, i11 = n - 1;
  const double au1 = 0.5 * (f1[i10] - f1[0] + f1[i11] - f1[i01]), av1 = 0.5 * (f1[i01] - f1[0] + f1[i11] - f1[i10]);
  const double au2 = 0.5 * (f2[i10] - f2[0] + f2[i11] - f2[i01]), av2 = 0.5 * (f2[i01] - f2[0] + f2[i11] - f2[i10]);
  const double m1 = 0.25 * (f1[0] + f1[i10] + f1[i01] + f1[i11]), m2 = 0.25 * (f2[0] + f2[i10] + f2[i01] + f2[i11]);
  const double det = au1 * av2 - av1 * au2;
  double x = 0.5, y = 0.5;  // local to the sub-patch
  if (det != 0) x = 0.5 - (av2 * m1 - av1 * m2) / det, y = 0.5 - (au1 * m2 - au2 * m1) / det;
  if (!(std::abs(x - 0.5) <= 1.0 && std::abs(y - 0.5) <= 1.0)) return false;
  s = sub.s0 + std::clamp(x, 0.0, 1.0) * (sub.s1 - sub.s0), t = sub.t0 + std::clamp(y, 0.0, 1.0) * (sub.t1 - sub.t0);
  return true;
}

/// Step 4c of patchRoots: the largest change of either plane distance between neighbouring
/// coefficients along u (varU) and along v (varV).
void netVariation(const double* f1, const double* f2, int du, int dv, double& varU, double& varV) {
  for (int i = 0; i <= du; ++i)
    for (int j = 0; j <= dv; ++j) {
      const int a = i * (dv + 1) + j;
      if (i < du) varU = std::max({varU, std::abs(f1[a + dv + 1] - f1[a]), std::abs(f2[a + dv + 1] - f2[a])});
      if (j < dv) varV = std::max({varV, std::abs(f1[a + 1] - f1[a]), std::abs(f2[a + 1] - f2[a])});
    }
}

/// Step 4d of patchRoots: Bézier clipping of both plane distances along u and v, the range
/// [ua, ub] × [va, vb] of the sub-patch that can hold a root; false when none can.
bool clipBoth(const double* f1, const double* f2, int du, int dv, double prune, double& ua, double& ub, double& va,
              double& vb) {
  double a1, b1, a2, b2;
  if (!clipRange(f1, du, dv, true, prune, a1, b1) || !clipRange(f2, du, dv, true, prune, a2, b2)) return false;
  ua = std::max(a1, a2), ub = std::min(b1, b2);
  if (!clipRange(f1, du, dv, false, prune, a1, b1) || !clipRange(f2, du, dv, false, prune, a2, b2)) return false;
  va = std::max(a1, a2), vb = std::min(b1, b2);
  return !(ua > ub || va > vb);
}
}  // namespace

/// Steps 1 and 2 of patchRoots. A ray lying in a planar patch has no isolated crossing; nor has
/// a ray parallel to it within the hull test's reach (a grazing contact along a whole segment,
/// |cosine| below kParallelCos: the subdivision would resolve it down to kMinWidth everywhere
/// along the segment, up to kMaxSubPatches); farther, the hull test rejects the whole patch at
/// once. Then the patch's range [lo, hi] of ray parameters (projections of its Cartesian poles
/// on d): nothing to find when it lies outside (tmin, tmax). True when there is nothing to find.
bool RayCaster::Impl::outOfReach(const Patch& P, const RayFrame& R, double tmin, double tmax, double& lo,
                                 double& hi) const {
  if (P.planar && std::abs(glm::dot(P.planeN, R.dn)) <= kParallelCos) {
    const double h = std::abs(glm::dot(P.planeN, R.o) - P.planeC);
    if (h <= kPlanarRel * diag) return true;
    if (P.wmin > 0 && h * P.wmin <= kPlanarGrazeSafety * P.touchMargin) return true;
  }
  const int n = (P.du + 1) * (P.dv + 1);
  const glm::dvec4* c = poles.data() + P.offset;
  lo = kInf, hi = -kInf;
  for (int k = 0; k < n; ++k) {
    const double tk = glm::dot(R.d, glm::dvec3(c[k]) / c[k].w - R.o) / R.d2;
    lo = std::min(lo, tk), hi = std::max(hi, tk);
  }
  const double slack = kPruneRel * diag / std::sqrt(R.d2);
  return lo > tmax + slack || hi < tmin - slack;
}

/// Every root of the ray with patch P (local parameters, in sc.roots; may hold border duplicates);
/// none when the patch lies wholly outside the ray's (tmin, tmax).
void RayCaster::Impl::patchRoots(const Patch& P, const RayFrame& R, double tmin, double tmax, Scratch& sc) const {
  sc.roots.clear();
  const int n = (P.du + 1) * (P.dv + 1);
  const glm::dvec4* c = poles.data() + P.offset;
  // Steps 1 and 2: a planar patch the ray lies in or grazes, or one outside (tmin, tmax).
  double lo = kInf, hi = -kInf;
  if (outOfReach(P, R, tmin, tmax, lo, hi)) return;
  // Step 3: the two plane distances f_k = a_k·(wP − w·o) in Bernstein form, and where the
  // bounds are finite the ray parameter's offsets h = d·(wP − w·o) − t_bound·|d|²·w (h/(w|d|²) is
  // t − t_bound): a sub-patch whose h coefficients all lie beyond the bound (by the slack of a
  // root kept kSubMargin outside it) holds no root in (tmin, tmax).
  // (Only for a bound inside the patch's range: elsewhere no sub-patch can lie beyond it.)
  const bool hasLo = lo < tmin && P.lipschitz < kInf, hasHi = hi > tmax && std::isfinite(tmax) && P.lipschitz < kInf;
  const int arrays = 2 + hasLo + hasHi;  // coefficient arrays per sub-patch: f_1, f_2[, h_lo][, h_hi]
  const double tSlack = kRangeSafety * P.wmax * std::sqrt(R.d2) * (kSubMargin * P.lipschitz + kPruneRel * diag);
  sc.subs.clear();
  sc.pool.resize(static_cast<size_t>(arrays) * n);
  planeDistances(c, n, R, hasLo, hasHi, tmin, tmax, sc.pool.data());
  sc.subs.push_back({0, 1, 0, 1, false});
  const double prune = kPruneRel * diag * P.wmax, pointLike = kPointLikeRel * diag * P.wmax;
  std::array<double, 4 * kMaxOrder * kMaxOrder> cur;
  auto addRoot = [&](double s, double t) {
    if (s < -kPatchMargin || s > 1 + kPatchMargin || t < -kPatchMargin || t > 1 + kPatchMargin) return;
    sc.roots.push_back({std::clamp(s, 0.0, 1.0), std::clamp(t, 0.0, 1.0)});
  };
  // Step 4: depth-first subdivision with sign pruning.
  int visited = 0;
  while (!sc.subs.empty() && ++visited <= kMaxSubPatches) {
    const Scratch::Sub sub = sc.subs.back();
    sc.subs.pop_back();
    std::copy(sc.pool.end() - arrays * n, sc.pool.end(), cur.begin());
    sc.pool.resize(sc.pool.size() - arrays * n);
    const double* f1 = cur.data();
    const double* f2 = cur.data() + n;
    // Before tmin or beyond tmax on the whole sub-patch.
    if (hasLo && *std::max_element(cur.data() + 2 * n, cur.data() + 3 * n) < -tSlack) continue;
    if (hasHi && *std::min_element(cur.data() + (2 + hasLo) * n, cur.data() + (3 + hasLo) * n) > tSlack) continue;
    const auto [l1, h1] = std::minmax_element(f1, f1 + n);
    const auto [l2, h2] = std::minmax_element(f2, f2 + n);
    if (*l1 > prune || *h1 < -prune || *l2 > prune || *h2 < -prune) continue;
    // The same test along the diagonals (a_1 ± a_2)/√2: the octagon around the control points.
    double lp = kInf, hp = -kInf, lm = kInf, hm = -kInf;
    for (int k = 0; k < n; ++k) {
      const double p = f1[k] + f2[k], m = f1[k] - f2[k];
      lp = std::min(lp, p), hp = std::max(hp, p), lm = std::min(lm, m), hm = std::max(hm, m);
    }
    if (lp > 2 * prune || hp < -2 * prune || lm > 2 * prune || hm < -2 * prune) continue;
    // The hull of (f_1, f_2) in every direction, far enough from the origin that no root and no
    // touch (kTouchRel) can be kept here: near tangency the direction that proves it is the
    // surface normal, which the four fixed ones above miss.
    if (hullClearOfOrigin(f1, f2, n, P.touchMargin)) continue;
    const double sm = 0.5 * (sub.s0 + sub.s1), tm = 0.5 * (sub.t0 + sub.t1);
    auto inSub = [&](double s, double t) {
      return s >= sub.s0 - kSubMargin && s <= sub.s1 + kSubMargin && t >= sub.t0 - kSubMargin && t <= sub.t1 + kSubMargin;
    };
    // Step 4a: a sub-patch within rounding of the ray line (pole, collapsed edge): one root.
    const bool small = sub.s1 - sub.s0 < kMinWidth && sub.t1 - sub.t0 < kMinWidth;
    if ((*h1 - *l1 <= pointLike && *h2 - *l2 <= pointLike) || small) {
      double s = sm, t = tm;
      if (newton(P, R, s, t, true, &sub.s0) && inSub(s, t)) addRoot(s, t);
      else if (*h1 - *l1 <= pointLike && *h2 - *l2 <= pointLike) addRoot(sm, tm);
      continue;
    }
    // Step 4b: at most one root (cone test, or proved on an ancestor): Newton from the zero of
    // the net's linear part (corner differences), unless that lies well outside the sub-patch.
    const bool inj = sub.injective || injective(f1, f2, P.du, P.dv);
    double s = 0, t = 0;
    if (inj && linearZero(f1, f2, P.du, P.dv, sub, s, t) && newton(P, R, s, t, false, &sub.s0) && inSub(s, t)) {
      addRoot(s, t);
      continue;
    }
    // Step 4c: split across the direction in which the image of the sub-patch is longer.
    double varU = 0, varV = 0;
    netVariation(f1, f2, P.du, P.dv, varU, varV);
    // Step 4d: Bézier clipping of both plane distances along u and v; when it shrinks the
    // sub-patch by at least kClipGain in some direction, the clipped sub-patch is kept instead of
    // halving.
    double ua = 0, ub = 1, va = 0, vb = 1;
    if (!clipBoth(f1, f2, P.du, P.dv, prune, ua, ub, va, vb)) continue;
    const size_t base = sc.pool.size();
    if (ub - ua <= kClipGain || vb - va <= kClipGain) {
      // Widen by a margin so rounding of the hull never cuts a root at the clipped border.
      ua = std::max(0.0, ua - kClipMargin), ub = std::min(1.0, ub + kClipMargin);
      va = std::max(0.0, va - kClipMargin), vb = std::min(1.0, vb + kClipMargin);
      sc.pool.resize(base + arrays * n);
      double* C = sc.pool.data() + base;
      std::copy(cur.begin(), cur.begin() + arrays * n, C);
      for (int a = 0; a < arrays; ++a) {
        double* F = C + a * n;
        if (ua > 0) splitAt(F, P.du, P.dv, true, ua, nullptr, F);
        if (ub < 1) splitAt(F, P.du, P.dv, true, (ub - ua) / (1 - ua), F, nullptr);
        if (va > 0) splitAt(F, P.du, P.dv, false, va, nullptr, F);
        if (vb < 1) splitAt(F, P.du, P.dv, false, (vb - va) / (1 - va), F, nullptr);
      }
      const double ws = sub.s1 - sub.s0, wt = sub.t1 - sub.t0;
      sc.subs.push_back({sub.s0 + ua * ws, sub.s0 + ub * ws, sub.t0 + va * wt, sub.t0 + vb * wt, inj});
      continue;
    }
    bool alongU = varU >= varV;
    if (alongU && sub.s1 - sub.s0 < kMinWidth) alongU = false;
    if (!alongU && sub.t1 - sub.t0 < kMinWidth) alongU = true;
    sc.pool.resize(base + 2 * arrays * n);
    double* L = sc.pool.data() + base;  // left child: its m arrays at L, the right child's at Rr
    double* Rr = sc.pool.data() + base + arrays * n;
    for (int a = 0; a < arrays; ++a) splitAt(cur.data() + a * n, P.du, P.dv, alongU, 0.5, L + a * n, Rr + a * n);
    if (alongU) {
      sc.subs.push_back({sub.s0, sm, sub.t0, sub.t1, inj});
      sc.subs.push_back({sm, sub.s1, sub.t0, sub.t1, inj});
    } else {
      sc.subs.push_back({sub.s0, sub.s1, sub.t0, tm, inj});
      sc.subs.push_back({sub.s0, sub.s1, tm, sub.t1, inj});
    }
  }
}

/// The trimmed hits of patch pi with t in (tmin, tmax), appended to out.
void RayCaster::Impl::patchHits(int pi, const RayFrame& R, double tmin, double tmax, Scratch& sc,
                                std::vector<RayHit>& out) const {
  const Patch& P = patches[pi];
  patchRoots(P, R, tmin, tmax, sc);
  const glm::dvec4* c = poles.data() + P.offset;
  const Face& face = model.faces[P.face];
  for (const Root& r : sc.roots) {
    const CartesianEval e = evalCartesian(c, P.du, P.dv, r.s, r.t);
    const double t = glm::dot(R.d, e.S - R.o) / R.d2;
    if (!(t > tmin && t < tmax)) continue;
    RayHit h;
    h.face = P.face;
    h.t = t;
    h.uv = glm::dvec2(P.u0 + r.s * (P.u1 - P.u0), P.v0 + r.t * (P.v1 - P.v0));
    if (!trims[P.face].inside(h.uv)) continue;
    h.p = e.S;
    // The outward normal (its limit a hair inside the patch where Su × Sv vanishes).
    glm::dvec3 n = glm::cross(e.Ss, e.St);
    const double small = kPoleDerivRel * P.box.diagonal();
    if (!(glm::length(n) > kPoleSin * glm::length(e.Ss) * glm::length(e.St)) || glm::length(e.Ss) < small ||
        glm::length(e.St) < small) {
      const double s2 = r.s + (r.s < 0.5 ? kPoleNudge : -kPoleNudge), t2 = r.t + (r.t < 0.5 ? kPoleNudge : -kPoleNudge);
      const CartesianEval e2 = evalCartesian(c, P.du, P.dv, s2, t2);
      n = glm::cross(e2.Ss, e2.St);
    }
    const double nl = glm::length(n);
    h.cosine = nl > 0 ? (face.reversed ? -1.0 : 1.0) * glm::dot(n, R.dn) / nl : 0.0;
    out.push_back(h);
  }
}

/// Front-to-back traversal: visit(patch index) for every leaf patch whose box the ray enters
/// before tmax (tmax is read by reference: firstHit shrinks it while traversing).
template <class Visit>
void RayCaster::Impl::traverse(const RayFrame& R, double tmin, const double& tmax, Visit&& visit) const {
  if (nodes.empty()) return;
  std::array<std::pair<int, double>, 128> stack;
  int top = 0;
  double te;
  if (!boxEntry(nodes[0].box, R.o, R.inv, tmin, tmax, te)) return;
  stack[top++] = {0, te};
  while (top > 0) {
    const auto [ni, enter] = stack[--top];
    if (enter > tmax) continue;
    const Node& nd = nodes[ni];
    if (nd.count > 0) {
      for (int k = 0; k < nd.count; ++k) visit(order[nd.offset + k]);
      continue;
    }
    const int a = ni + 1, b = nd.offset;
    double ta, tb;
    const bool ha = boxEntry(nodes[a].box, R.o, R.inv, tmin, tmax, ta);
    const bool hb = boxEntry(nodes[b].box, R.o, R.inv, tmin, tmax, tb);
    // Push the farther child first so the nearer one is visited next.
    if (ha && hb) {
      if (ta <= tb) stack[top++] = {b, tb}, stack[top++] = {a, ta};
      else stack[top++] = {a, ta}, stack[top++] = {b, tb};
    } else if (ha) {
      stack[top++] = {a, ta};
    } else if (hb) {
      stack[top++] = {b, tb};
    }
  }
}

// ---- Public interface ----------------------------------------------------------------------
RayCaster::RayCaster(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;
const RayCasterStats& RayCaster::stats() const { return impl_->stats; }

namespace {
/// Merge hits of one face closer than tol in 3D (border duplicates), keeping the first.
void mergeDuplicates(std::vector<RayHit>& hs, double tol) {
  std::sort(hs.begin(), hs.end(), [](const RayHit& a, const RayHit& b) {
    return a.face != b.face ? a.face < b.face : a.t < b.t;
  });
  std::vector<RayHit> out;
  for (const RayHit& h : hs) {
    bool dup = false;
    for (auto it = out.rbegin(); it != out.rend() && it->face == h.face; ++it)
      if (glm::length(it->p - h.p) <= tol) {
        dup = true;
        break;
      }
    if (!dup) out.push_back(h);
  }
  hs.swap(out);
}
}  // namespace

std::vector<RayHit> RayCaster::hits(const glm::dvec3& o, const glm::dvec3& d, double tmin, double tmax) const {
  const Impl& I = *impl_;
  const RayFrame R = makeFrame(o, d);
  Scratch sc;
  std::vector<RayHit> out;
  I.traverse(R, tmin, tmax, [&](int pi) { I.patchHits(pi, R, tmin, tmax, sc, out); });
  mergeDuplicates(out, kMergeRel * I.diag);
  std::sort(out.begin(), out.end(), [](const RayHit& a, const RayHit& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.face != b.face) return a.face < b.face;
    if (a.uv.x != b.uv.x) return a.uv.x < b.uv.x;
    return a.uv.y < b.uv.y;
  });
  return out;
}

std::optional<RayHit> RayCaster::firstHit(const glm::dvec3& o, const glm::dvec3& d, double tmin, double tmax,
                                          const std::function<bool(const RayHit&)>& accept) const {
  const Impl& I = *impl_;
  const RayFrame R = makeFrame(o, d);
  Scratch sc;
  std::vector<RayHit> found;
  std::optional<RayHit> best;
  double bestT = tmax;
  I.traverse(R, tmin, bestT, [&](int pi) {
    found.clear();
    I.patchHits(pi, R, tmin, bestT, sc, found);
    for (const RayHit& h : found) {
      if (accept && !accept(h)) continue;
      if (!best || h.t < best->t || (h.t == best->t && h.face < best->face)) best = h, bestT = h.t;
    }
  });
  return best;
}

bool RayCaster::insideSolid(const glm::dvec3& p) const {
  const Impl& I = *impl_;
  // Fixed, generic directions (no axis, no simple ratio): deterministic retries.
  static constexpr std::array<std::array<double, 3>, 8> kDirs = {{{0.5773502691896258, 0.5773502691896258, 0.5773502691896258},
                                                                   {0.2672612419124244, -0.5345224838248488, 0.8017837257372732},
                                                                   {-0.8164965809277261, 0.4082482904638631, 0.4082482904638631},
                                                                   {0.1301889109808735, 0.9113223768661147, -0.3905667329426206},
                                                                   {-0.4242640687119285, -0.5656854249492380, -0.7071067811865476},
                                                                   {0.9284766908852593, 0.1856953381770519, 0.3713906763541037},
                                                                   {-0.2357022603955158, 0.9428090415820634, -0.2357022603955158},
                                                                   {0.6963106238227914, -0.6963106238227914, 0.1740776559556979}}};
  const int groups = std::max(I.model.solidCount, 1);
  for (const auto& dir : kDirs) {
    const glm::dvec3 d(dir[0], dir[1], dir[2]);
    const std::vector<RayHit> hs = hits(p, d, -kOnSurfaceRel * I.diag, kInf);
    std::vector<int> parity(groups, 0);
    bool retry = false, onSurface = false;
    for (const RayHit& h : hs) {
      if (std::abs(h.t) <= kOnSurfaceRel * I.diag) onSurface = true;
      const TrimIndex& T = I.trims[h.face];
      if (std::abs(h.cosine) < kGrazingCos || T.nearBoundary(h.uv, kTrimNearRel * T.extent)) retry = true;
      const int s = I.model.solidCount > 0 ? I.model.faces[h.face].solid : 0;
      if (s >= 0 && s < groups) parity[s] ^= 1;
    }
    if (onSurface) return false;
    if (retry) continue;
    return std::any_of(parity.begin(), parity.end(), [](int x) { return x != 0; });
  }
  return false;  // every direction grazed or met the trim: p is on (or within rounding of) the boundary
}

}  // namespace sv
