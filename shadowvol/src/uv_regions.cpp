/// \file uv_regions.cpp
/// The arrangement of cut curves and trimming loops in a face's (u, v) domain (issue #16).
///
/// Method: every curve (co-edge pcurves on their edge ranges, cuts wrapped into the domain and
/// split at periodic seams) is sampled into a polyline that keeps, per vertex, the source
/// curve and its parameter. Crossings of polyline segments are refined by Newton's method on
/// the exact curves; curve vertices within the (u, v) tolerance of another curve are joined
/// to it (ends stopping short or running past, stretches lying along each other). The events
/// on each curve, clustered into nodes, cut it into graph edges; cut edges duplicating another
/// edge are dropped, the faces of the planar graph are traced (region to the left), cut edges
/// with the same face on both sides (dangling, bridges) are dropped, holes are assigned to
/// their enclosing region, and each region is kept when its interior point lies in the
/// trimmed face. Stretches are restrictions of the exact source curves; areas are integrated
/// on them by Green's theorem (surface_area.h).
#include "shadowvol/uv_regions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numeric>
#include <queue>
#include <tuple>

#include "shadowvol/knots.h"
#include "shadowvol/segment_bands.h"
#include "shadowvol/trim.h"
#include "surface_area.h"

namespace sv {
namespace {

/// Polyline samples per Bézier span of curves of degree ≥ 2 (degree-1 curves: their knots).
constexpr int kSamplesPerSpan = 32;
/// Samples per knot span and direction when measuring the surface's largest speed.
constexpr int kSpeedSamples = 8;
/// The (u, v) tolerance is kept within [kMinUvTolRel, kMaxUvTolRel] × the domain extent.
constexpr double kMinUvTolRel = 1e-13;
constexpr double kMaxUvTolRel = 1e-4;
/// Segments with |d1 × d2| ≤ kParallelRel · |d1||d2| are parallel (overlaps are found by
/// the vertex joins instead).
constexpr double kParallelRel = 1e-12;
/// Chord parameters of a crossing may lie this far outside [0, 1] (crossings at vertices are
/// found on both neighbouring segments and merged as one node).
constexpr double kSegmentSlack = 1e-9;
/// Newton iterations for crossings and projections (quadratic convergence from chord starts).
constexpr int kNewtonIterations = 12;
/// A half-edge's direction at its node is taken towards its point at this arc length
/// (relative to the domain extent, at least kDirTolFactor uv tolerances, at most a third of
/// the edge).
constexpr double kDirRadiusRel = 1e-5;
constexpr double kDirTolFactor = 10;
/// Two edges between the same nodes are one when every sample of one lies within
/// kDuplicateTolFactor uv tolerances of the other.
constexpr double kDuplicateTolFactor = 4;
constexpr int kDuplicateSamples = 7;
/// A closed edge (both ends on one node) shorter than this many uv tolerances is a point.
constexpr double kMinLoopTolFactor = 4;
/// Pole-of-inaccessibility precision, relative to the region's bounding box.
constexpr double kPoleRel = 1e-3;
constexpr int kPoleMaxCells = 20000;
/// At most this many initial cells along the box's long side (a sliver region's box, 1e-9 wide
/// and 1 long, would otherwise start with 1e9 square cells).
constexpr int kPoleGridCells = 256;
/// Margin (relative to the largest squared coordinate) by which an edge's box must be farther
/// than the nearest edge so far to be skipped: far above the rounding of squared distances.
constexpr double kPruneSlackRel = 1e-12;
/// At most this many horizontal bands index the polygons of one region.
constexpr int kMaxBands = 1024;
/// Σ region areas must match the whole face to this (relative); otherwise a problem is reported.
constexpr double kAreaCheckRel = 1e-9;
/// Trim side probes lie this far (relative to the domain's extent) off the trim.
constexpr double kTrimProbeRel = 1e-3;
/// Cell side (in uv tolerances) of the hash that clusters events into nodes: below 1/√2 with
/// a margin for the rounding of the scaled coordinates, so that two events in one cell are
/// always within the tolerance; events within the tolerance are then at most kNodeCellReach
/// cells apart along each axis.
constexpr double kNodeCellTolFactor = 0.99 / 1.4142135623730951;
constexpr long long kNodeCellReach = 2;
/// A cut's end that meets nothing within the tolerance is joined to a curve within this many
/// tolerances (snapLooseEnds).
constexpr double kEndSnapFactor = 20;
/// The speed that converts an edge's tolerance into (u, v) is at least this fraction of the
/// surface's largest (near a collapsed edge the slower speed vanishes).
constexpr double kSlowSpeedFloor = 1e-2;
/// A bounded face of the graph whose box is at most this many tolerances on its longer side is
/// below the resolution of the cuts (traced runs are placed to 10 tolerances, fitted to half
/// that) and is merged into a neighbour (dropSlivers).
constexpr double kSliverTolFactor = 40;
/// …and a face of either orientation whose mean width (2·area / perimeter) is at most this many
/// tolerances, however long: two runs of one shadow boundary side by side.
constexpr double kThinTolFactor = 10;
/// Bisection steps for seam crossings (the parameter is halved each time).
constexpr int kSeamBisections = 80;

using P2 = glm::dvec2;

/// A curve of the arrangement: a co-edge's pcurve, a piece of a cut, or a side of the domain.
struct Source {
  UvStretch::Source kind = UvStretch::Source::Trim;
  int index = -1, tag = -1;
  Curve2 curve;          ///< exact (cuts: unwrapped, shift added on evaluation)
  double ta = 0, tb = 0;  ///< range used, ta < tb
  P2 shift{0.0};
  std::vector<double> ts;
  std::vector<P2> pts;       ///< polyline at ts, shifted into the domain
  std::vector<double> chord;  ///< per segment: bound on its distance to the exact curve
  P2 at(double t) const { return curve.eval(t) + shift; }
  P2 tangent(double t) const { return curve.derivs(t, 1)[1]; }
  bool isTrim() const { return kind != UvStretch::Source::Cut; }
};

struct Event {
  int src;
  double t;
  P2 p;
};

struct GraphEdge {
  int src;
  double ta, tb;
  int n0, n1;
  std::vector<P2> poly;
  bool alive = true;
  bool dangling = false;
};

double segDist(P2 p, P2 a, P2 b, double* f = nullptr) {
  const P2 ab = b - a;
  const double L2 = glm::dot(ab, ab);
  const double s = L2 > 0 ? std::clamp(glm::dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
  if (f) *f = s;
  return glm::length(p - (a + s * ab));
}

double cross2(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }

double shoelace(const std::vector<P2>& poly) {
  double a = 0;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) a += cross2(poly[j], poly[i]);
  return 0.5 * a;
}


/// Polygons' edges in horizontal bands (SegmentBands), for the even–odd rule and the signed
/// distance (inside ? 1 : −1) × (the distance from p to the nearest edge) with the same values
/// as a scan of every edge: the distance is the minimum of squared distances (the square root
/// is monotone) over the bands nearest p, stopping once a band is farther than the best by more
/// than `slack_` (squared, far above the rounding of squared distances).
class BandedPolys {
 public:
  explicit BandedPolys(const std::vector<std::vector<P2>>& polys) : bands_(polys, kMaxBands) {
    // The rounding margin of the pruning.
    double reach = 0;
    for (const auto& poly : polys)
      for (const P2& q : poly) reach = std::max({reach, std::abs(q.x), std::abs(q.y)});
    slack_ = kPruneSlackRel * reach * reach;
  }
  /// The even–odd rule over all polygons, on p's band.
  bool inside(P2 p) const { return bands_.evenOdd(p); }
  double signedDist(P2 p) const {
    // Step 1: even–odd on p's band.
    const int k = bands_.of(p.y), n = bands_.count();
    const bool in = inside(p);
    // Step 2: the nearest edge, band by band outwards from p's.
    double d2 = INFINITY;
    for (int r = 0; r < n; ++r) {
      bool any = false;
      for (int side = 0; side < (r == 0 ? 1 : 2); ++side) {
        const int b = side == 0 ? k - r : k + r;
        if (b < 0 || b >= n) continue;
        const double gap = std::max({bands_.bottom(b) - p.y, p.y - bands_.top(b), 0.0});
        if (gap * gap > d2 + slack_ && r > 0) continue;
        any = true;
        for (const auto& [a, c] : bands_.at(b)) d2 = std::min(d2, sqSegDist(p, a, c));
      }
      if (!any && r > 0) break;
    }
    return (in ? 1.0 : -1.0) * std::sqrt(d2);
  }

 private:
  /// segDist(p, a, b)², in the same operations.
  static double sqSegDist(P2 p, P2 a, P2 b) {
    const P2 ab = b - a;
    const double L2 = glm::dot(ab, ab);
    const double s = L2 > 0 ? std::clamp(glm::dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
    const P2 e = p - (a + s * ab);
    return glm::dot(e, e);
  }
  SegmentBands bands_;
  double slack_ = 0;
};

Curve2 translated(Curve2 c, P2 s) {
  if (s == P2(0.0)) return c;
  for (auto& P : c.poles) {
    P.x += P.z * s.x;
    P.y += P.z * s.y;
  }
  return c;
}

/// Sample a source on [ta, tb]: degree-1 curves at their knots (the polyline is the curve),
/// others kSamplesPerSpan times per span; chord error bounds from the chord midpoints.
void sample(Source& s) {
  s.ts = {s.ta};
  const int n = s.curve.degree <= 1 ? 1 : kSamplesPerSpan;
  const auto ks = distinctKnots(s.curve.knots);
  for (size_t k = 0; k + 1 < ks.size(); ++k)
    for (int i = 0; i < n; ++i) {
      const double t = ks[k] + (ks[k + 1] - ks[k]) * i / n;
      if (t > s.ta && t < s.tb) s.ts.push_back(t);
    }
  s.ts.push_back(s.tb);
  s.pts.clear();
  for (double t : s.ts) s.pts.push_back(s.at(t));
  s.chord.assign(s.ts.size() - 1, 0.0);
  if (s.curve.degree > 1)
    for (size_t k = 0; k + 1 < s.ts.size(); ++k) {
      const P2 m = s.at(0.5 * (s.ts[k] + s.ts[k + 1]));
      // The midpoint deviation of a smooth arc, doubled as a margin for where it peaks.
      s.chord[k] = 2 * segDist(m, s.pts[k], s.pts[k + 1]);
    }
}

/// The largest speed max(|Su|, |Sv|) over the domain, sampled per knot span.
/// Length of an open polyline.
double polylineLength(const std::vector<P2>& poly) {
  double len = 0;
  for (size_t i = 0; i + 1 < poly.size(); ++i) len += glm::length(poly[i + 1] - poly[i]);
  return len;
}

double maxSpeed(const BSplineSurface& S) {
  auto grid = [](const std::vector<double>& U) {
    std::vector<double> out;
    const auto ks = distinctKnots(U);
    for (size_t k = 0; k + 1 < ks.size(); ++k)
      for (int i = 0; i <= kSpeedSamples; ++i) out.push_back(ks[k] + (ks[k + 1] - ks[k]) * i / kSpeedSamples);
    return out;
  };
  double m = 0;
  for (double u : grid(S.knotsU))
    for (double v : grid(S.knotsV)) {
      const SurfaceDerivs d = S.derivs(u, v);
      m = std::max({m, glm::length(d.Su), glm::length(d.Sv)});
    }
  return m;
}

/// Union–find over event indices.
struct Dsu {
  std::vector<int> p;
  explicit Dsu(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

/// A uniform grid of polyline segments (their boxes grown by the tolerance and chord error).
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<Source>& srcs, double tol) {
    lo_ = P2(INFINITY), hi_ = P2(-INFINITY);
    size_t n = 0;
    for (const Source& s : srcs)
      for (const P2& p : s.pts) lo_ = glm::min(lo_, p), hi_ = glm::max(hi_, p), ++n;
    lo_ -= P2(2 * tol + 1e-300), hi_ += P2(2 * tol + 1e-300);
    g_ = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(n) / 2)), 1, 256);
    cells_.resize(static_cast<size_t>(g_) * g_);
    first_.resize(srcs.size());
    for (size_t si = 0; si < srcs.size(); ++si) first_[si].resize(srcs[si].pts.size());
    for (int si = 0; si < static_cast<int>(srcs.size()); ++si)
      for (int k = 0; k + 1 < static_cast<int>(srcs[si].pts.size()); ++k) {
        const double grow = tol + srcs[si].chord[k];
        const P2 a = glm::min(srcs[si].pts[k], srcs[si].pts[k + 1]) - P2(grow);
        const P2 b = glm::max(srcs[si].pts[k], srcs[si].pts[k + 1]) + P2(grow);
        const auto [i0, j0] = cell(a);
        const auto [i1, j1] = cell(b);
        first_[si][k] = {i0, j0};
        for (int i = i0; i <= i1; ++i)
          for (int j = j0; j <= j1; ++j) cells_[static_cast<size_t>(i) * g_ + j].push_back({si, k});
      }
  }
  std::pair<int, int> cell(P2 p) const {
    const P2 f = (p - lo_) / (hi_ - lo_) * static_cast<double>(g_);
    return {std::clamp(static_cast<int>(f.x), 0, g_ - 1), std::clamp(static_cast<int>(f.y), 0, g_ - 1)};
  }
  const std::vector<std::pair<int, int>>& at(P2 p) const {
    const auto [i, j] = cell(p);
    return cells_[static_cast<size_t>(i) * g_ + j];
  }
  const std::vector<std::vector<std::pair<int, int>>>& cells() const { return cells_; }
  /// The cell of the corner of segment (source, k)'s box nearest the origin of the grid.
  std::pair<int, int> firstCell(std::pair<int, int> seg) const { return first_[seg.first][seg.second]; }
  int size() const { return g_; }

 private:
  std::vector<std::vector<std::pair<int, int>>> first_;  ///< per source and segment
  P2 lo_, hi_;
  int g_ = 1;
  std::vector<std::vector<std::pair<int, int>>> cells_;
};

/// The arrangement of one face: all state of one splitFaceUv call.
class Arrangement {
 public:
  Arrangement(const Model& m, int face, const std::vector<UvCut>& cuts, const UvRegionOptions& opt)
      : model_(m), F_(m.faces[face]), S_(F_.surface), cuts_(cuts), opt_(opt) {}
  UvRegions run();

 private:
  void addTrims();
  void addCuts();
  void findCrossings();
  void joinNearVertices();
  void snapLooseEnds(const std::vector<bool>& joinedEnd);
  void clusterEvents(Dsu& dsu) const;
  void buildEdges();
  void dropOutsideAndDuplicates();
  bool traceFaces(std::vector<int>& cycleOf, std::vector<std::vector<int>>& cycles);
  void buildRegions(const std::vector<std::vector<int>>& cycles, UvRegions& out);
  UvLoop makeLoop(const std::vector<int>& cycle) const;
  /// +1 when the loop runs along a trim with the face on its left, −1 with the face on its
  /// right (the cycle is outside the face), 0 when no trim stretch decides.
  int trimSide(const UvLoop& loop) const;
  std::pair<double, double> project(const Source& s, int seg, P2 p) const;
  int addEvent(int src, double t) {
    events_.push_back({src, t, srcs_[src].at(t)});
    return static_cast<int>(events_.size()) - 1;
  }
  bool dropSlivers(const std::vector<int>& cycleOf, const std::vector<std::vector<int>>& cycles);
  P2 tailDirection(int h) const;
  std::vector<P2> halfPoly(int h) const {
    std::vector<P2> p = edges_[h / 2].poly;
    if (h % 2) std::reverse(p.begin(), p.end());
    return p;
  }

  const Model& model_;
  const Face& F_;
  const BSplineSurface& S_;
  const std::vector<UvCut>& cuts_;
  const UvRegionOptions& opt_;
  double tol_ = 0, extent_ = 1;
  std::vector<Source> srcs_;
  std::vector<std::vector<P2>> trimPolys_;
  std::unique_ptr<BandedPolys> trimIndex_;  ///< trimPolys_ banded (after addTrims)
  std::vector<std::vector<std::pair<int, bool>>> loopSrcs_;  ///< per loop: (source, reversed)
  bool closedU_ = false, closedV_ = false;
  std::vector<Event> events_;
  std::vector<std::pair<int, int>> unions_;  ///< events that are one point by construction
  std::vector<int> nodeOf_;                  ///< per event
  std::vector<P2> nodePos_;
  std::vector<GraphEdge> edges_;
  std::vector<std::vector<int>> edgesOfSrc_;
};

void Arrangement::addTrims() {
  // Step 1: co-edges in loop order, on their edges' ranges; consecutive ends are one vertex.
  for (const Loop& loop : F_.loops) {
    std::vector<std::pair<int, bool>> ids;
    std::vector<P2> poly;
    for (int ci : loop.coedges) {
      const CoEdge& ce = model_.coedges[ci];
      const Edge& ed = model_.edges[ce.edge];
      Source s;
      s.kind = UvStretch::Source::Trim;
      s.index = ci;
      s.curve = ce.pcurve;
      s.ta = std::max(std::min(ed.t0, ed.t1), ce.pcurve.firstParam());
      s.tb = std::min(std::max(ed.t0, ed.t1), ce.pcurve.lastParam());
      if (!(s.ta < s.tb)) continue;
      sample(s);
      if (ce.reversed) poly.insert(poly.end(), s.pts.rbegin(), s.pts.rend());
      else poly.insert(poly.end(), s.pts.begin(), s.pts.end());
      ids.push_back({static_cast<int>(srcs_.size()), ce.reversed});
      srcs_.push_back(std::move(s));
    }
    if (poly.size() >= 3) trimPolys_.push_back(std::move(poly));
    loopSrcs_.push_back(std::move(ids));
  }
  if (!trimPolys_.empty()) return;
  // Step 2: no loops: the sides of the domain rectangle, counter-clockwise.
  loopSrcs_.clear();
  const P2 c[4] = {{S_.u0(), S_.v0()}, {S_.u1(), S_.v0()}, {S_.u1(), S_.v1()}, {S_.u0(), S_.v1()}};
  std::vector<std::pair<int, bool>> ids;
  for (int k = 0; k < 4; ++k) {
    Source s;
    s.kind = UvStretch::Source::Domain;
    s.index = k;
    s.curve = Curve2::fromPoles(1, {0, 0, 1, 1}, {c[k], c[(k + 1) % 4]});
    s.ta = 0, s.tb = 1;
    sample(s);
    ids.push_back({static_cast<int>(srcs_.size()), false});
    srcs_.push_back(std::move(s));
  }
  loopSrcs_.push_back(ids);
  trimPolys_.push_back({c[0], c[1], c[2], c[3]});
}

void Arrangement::addCuts() {
  // Step 1: the cell of the periodic tiling a point lies in (0 along directions that do not close).
  const double P = S_.u1() - S_.u0(), Q = S_.v1() - S_.v0();
  auto cellOf = [&](const Curve2& c, double t) {
    const P2 p = c.eval(t);
    return std::pair<double, double>(closedU_ ? std::floor((p.x - S_.u0()) / P) : 0.0,
                                     closedV_ ? std::floor((p.y - S_.v0()) / Q) : 0.0);
  };
  for (int ci = 0; ci < static_cast<int>(cuts_.size()); ++ci) {
    const Curve2& c = cuts_[ci].curve;
    if (!c.isValid()) continue;
    // Step 2: split at seam crossings: sample, then bisect each change of cell.
    Source probe;
    probe.curve = c, probe.ta = c.firstParam(), probe.tb = c.lastParam();
    sample(probe);
    std::vector<double> cutsAt{probe.ta};
    for (size_t k = 0; k + 1 < probe.ts.size(); ++k) {
      double lo = probe.ts[k];
      const double hi0 = probe.ts[k + 1];
      while (cellOf(c, lo) != cellOf(c, hi0)) {
        double a = lo, b = hi0;
        for (int it = 0; it < kSeamBisections && b - a > 0; ++it) {
          const double m = 0.5 * (a + b);
          (cellOf(c, m) == cellOf(c, lo) ? a : b) = m;
        }
        if (!(b > lo)) break;
        // The crossing may be the next sample itself (a fitted curve through a point on the
        // seam): split there.
        if (b >= hi0) {
          cutsAt.push_back(hi0);
          break;
        }
        cutsAt.push_back(0.5 * (a + b));
        lo = b;
      }
    }
    cutsAt.push_back(probe.tb);
    // Step 3: one source per piece, shifted by whole periods into the domain.
    for (size_t k = 0; k + 1 < cutsAt.size(); ++k) {
      Source s;
      s.kind = UvStretch::Source::Cut;
      s.index = ci, s.tag = cuts_[ci].tag, s.curve = c;
      s.ta = cutsAt[k], s.tb = cutsAt[k + 1];
      if (!(s.ta < s.tb)) continue;
      const auto [ku, kv] = cellOf(c, 0.5 * (s.ta + s.tb));
      s.shift = P2(-ku * P, -kv * Q);
      sample(s);
      double len = 0;
      for (size_t i = 0; i + 1 < s.pts.size(); ++i) len += glm::length(s.pts[i + 1] - s.pts[i]);
      if (len > tol_) srcs_.push_back(std::move(s));
    }
  }
}

/// The parameter of the point of `s` nearest to p, started on segment `seg`, and the distance.
std::pair<double, double> Arrangement::project(const Source& s, int seg, P2 p) const {
  double f = 0;
  segDist(p, s.pts[seg], s.pts[seg + 1], &f);
  const double lo = s.ts[std::max(seg - 1, 0)], hi = s.ts[std::min<size_t>(seg + 2, s.ts.size() - 1)];
  double t = s.ts[seg] + f * (s.ts[seg + 1] - s.ts[seg]);
  for (int it = 0; it < kNewtonIterations; ++it) {
    const auto d = s.curve.derivs(t, 1);
    const double L2 = glm::dot(d[1], d[1]);
    if (!(L2 > 0)) break;
    const double step = glm::dot(d[0] + s.shift - p, d[1]) / L2;
    const double tn = std::clamp(t - step, lo, hi);
    if (tn == t) break;
    t = tn;
  }
  return {t, glm::length(s.at(t) - p)};
}

/// True iff chord ka of A and chord kb of B cross properly (within kSegmentSlack of their
/// ends, not parallel); fa, fb: the crossing's chord parameters.
bool chordsCross(const Source& A, int ka, const Source& B, int kb, double* fa = nullptr, double* fb = nullptr) {
  const P2 p = A.pts[ka], r = A.pts[ka + 1] - p, q = B.pts[kb], s = B.pts[kb + 1] - q;
  const double den = cross2(r, s);
  if (std::abs(den) <= kParallelRel * glm::length(r) * glm::length(s)) return false;
  const double a = cross2(q - p, s) / den, b = cross2(q - p, r) / den;
  if (fa) *fa = a;
  if (fb) *fb = b;
  return !(a < -kSegmentSlack || a > 1 + kSegmentSlack || b < -kSegmentSlack || b > 1 + kSegmentSlack);
}

void Arrangement::findCrossings() {
  // Step 1: candidate pairs of segments sharing a grid cell whose chords cross (not neighbours on one source).
  const SegmentGrid grid(srcs_, tol_);
  // A pair is taken in one cell only, the first both boxes cover (no duplicates to sort out);
  // it is keyed by the global indices of its segments (source-major), in the order of the
  // tuples (source, segment, source, segment).
  std::vector<uint64_t> offset(srcs_.size() + 1, 0);
  for (size_t s = 0; s < srcs_.size(); ++s) offset[s + 1] = offset[s] + srcs_[s].pts.size();
  const uint64_t total = offset.back();
  std::vector<uint64_t> pairs;
  std::vector<std::pair<int, int>> firsts;
  for (int c = 0; c < static_cast<int>(grid.cells().size()); ++c) {
    const auto& cell = grid.cells()[c];
    firsts.clear();
    for (const auto& seg : cell) firsts.push_back(grid.firstCell(seg));
    for (size_t i = 0; i < cell.size(); ++i)
      for (size_t j = i + 1; j < cell.size(); ++j) {
        if (std::max(firsts[i].first, firsts[j].first) * grid.size() + std::max(firsts[i].second, firsts[j].second) != c) continue;
        auto a = cell[i], b = cell[j];
        if (b < a) std::swap(a, b);
        if (a.first == b.first && std::abs(a.second - b.second) <= 1) continue;
        // Trims meet only where the loops are given to (consecutive co-edges, shared
        // vertices): two loops tangent at a vertex (a hole touching the outer boundary,
        // ec_turbine-A face 2) have chords that cross within the tolerance on either side of
        // the touch, and nodes there order their edges by angles the tangency leaves undefined.
        if (srcs_[a.first].isTrim() && srcs_[b.first].isTrim()) continue;
        if (!chordsCross(srcs_[a.first], a.second, srcs_[b.first], b.second)) continue;
        pairs.push_back((offset[a.first] + a.second) * total + offset[b.first] + b.second);
      }
  }
  std::sort(pairs.begin(), pairs.end());
  auto segOf = [&](uint64_t g) {
    const int s = static_cast<int>(std::upper_bound(offset.begin(), offset.end(), g) - offset.begin()) - 1;
    return std::pair<int, int>(s, static_cast<int>(g - offset[s]));
  };
  // Step 2: proper crossings of the chords, refined by Newton on the exact curves.
  for (const uint64_t key : pairs) {
    const auto [sa, ka] = segOf(key / total);
    const auto [sb, kb] = segOf(key % total);
    const Source &A = srcs_[sa], &B = srcs_[sb];
    double fa = 0, fb = 0;
    chordsCross(A, ka, B, kb, &fa, &fb);
    double ta = A.ts[ka] + std::clamp(fa, 0.0, 1.0) * (A.ts[ka + 1] - A.ts[ka]);
    double tb = B.ts[kb] + std::clamp(fb, 0.0, 1.0) * (B.ts[kb + 1] - B.ts[kb]);
    const double aLo = A.ts[std::max(ka - 1, 0)], aHi = A.ts[std::min<size_t>(ka + 2, A.ts.size() - 1)];
    const double bLo = B.ts[std::max(kb - 1, 0)], bHi = B.ts[std::min<size_t>(kb + 2, B.ts.size() - 1)];
    double best = glm::length(A.at(ta) - B.at(tb));
    double bestA = ta, bestB = tb;
    for (int it = 0; it < kNewtonIterations && best > 0; ++it) {
      const P2 F = A.at(ta) - B.at(tb), da = A.tangent(ta), db = -B.tangent(tb);
      const double det = cross2(da, db);
      if (!(std::abs(det) > 0)) break;
      ta = std::clamp(ta - cross2(F, db) / det, aLo, aHi);
      tb = std::clamp(tb - cross2(da, F) / det, bLo, bHi);
      const double e = glm::length(A.at(ta) - B.at(tb));
      if (e < best) best = e, bestA = ta, bestB = tb;
    }
    if (best > tol_ + A.chord[ka] + B.chord[kb]) continue;
    unions_.emplace_back(addEvent(sa, bestA), addEvent(sb, bestB));
  }
}

void Arrangement::joinNearVertices() {
  // Every polyline vertex within the tolerance of another curve is joined to it (ends that stop
  // short or run past, stretches lying along another curve). Not between two trims: the loops
  // meet only where they are given to.
  const SegmentGrid grid(srcs_, tol_);
  std::vector<bool> joinedEnd(2 * srcs_.size(), false);  // per source: its first, last vertex joined
  for (int sa = 0; sa < static_cast<int>(srcs_.size()); ++sa) {
    const Source& A = srcs_[sa];
    for (size_t k = 0; k < A.pts.size(); ++k) {
      int lastB = -1;
      double lastT = NAN;
      for (const auto& [sb, kb] : grid.at(A.pts[k])) {
        const Source& B = srcs_[sb];
        if (sb == sa || (A.isTrim() && B.isTrim())) continue;
        if (segDist(A.pts[k], B.pts[kb], B.pts[kb + 1]) > tol_ + B.chord[kb]) continue;
        const auto [t, d] = project(B, kb, A.pts[k]);
        if (d > tol_ || (sb == lastB && t == lastT)) continue;
        lastB = sb, lastT = t;
        unions_.emplace_back(addEvent(sa, A.ts[k]), addEvent(sb, t));
        if (!A.isTrim() && (k == 0 || k + 1 == A.pts.size())) joinedEnd[2 * sa + (k == 0 ? 0 : 1)] = true;
      }
    }
  }
  snapLooseEnds(joinedEnd);
}

void Arrangement::snapLooseEnds(const std::vector<bool>& joinedEnd) {
  // A cut's end that met nothing within the tolerance is joined, within kEndSnapFactor
  // tolerances, to the other loose ends there (all of them: one node), else to the nearest
  // point of another curve: silhouette branches end short of the singular point where they
  // cross (a torus across its axis: four iso-lines meeting in fours, their ends up to about
  // the solver's tolerance apart), and such an end must still be a node.
  const double reach = kEndSnapFactor * tol_;
  struct End {
    int src;
    double t;
    P2 p;
  };
  // An end whose own cut meets another curve within the reach of it (a crossing found
  // already) runs past that crossing: a spur, dropped later as dangling. Snapped, it closed a
  // triangle of the reach's size with the crossing (the pawn's shadow on its slab under
  // (0.3, 0.5, −0.8): traced runs overshoot each other's ends by their fit tolerance).
  auto overshoots = [&](int src, double t, const P2& p) {
    return std::any_of(events_.begin(), events_.end(),
                       [&](const Event& e) { return e.src == src && e.t != t && glm::length(e.p - p) <= reach; });
  };
  std::vector<End> loose;
  for (int sa = 0; sa < static_cast<int>(srcs_.size()); ++sa) {
    const Source& A = srcs_[sa];
    if (A.isTrim()) continue;
    if (!joinedEnd[2 * sa] && !overshoots(sa, A.ta, A.pts.front())) loose.push_back({sa, A.ta, A.pts.front()});
    if (!joinedEnd[2 * sa + 1] && !overshoots(sa, A.tb, A.pts.back())) loose.push_back({sa, A.tb, A.pts.back()});
  }
  std::vector<bool> paired(loose.size(), false);
  // Cut ends in one junction box (grown by the reach) are one node: silhouettes crossing at a
  // singular point end on the solver's box around it, up to its size apart, and those that
  // met each other within the tolerance made a node of their own a little way from the
  // others' (the teapot mug's handle under −z: its four arms in two nodes 4e-5 apart in (u, v),
  // and the regions on either side of the broken arm one).
  for (const glm::dvec4& box : opt_.junctions) {
    auto inBox = [&](const P2& p) {
      const P2 w = wrapIntoDomain(S_, closedU_, closedV_, p);
      return w.x >= box.x - reach && w.x <= box.z + reach && w.y >= box.y - reach && w.y <= box.w + reach;
    };
    // Ends in the same periodic copy of the box only: a box on a seam is met at u0 and at u1
    // by different ends, and one node at both places joined the two sides of the domain (the
    // ec_turbine-A torus fillet, face 9, under ±y: its silhouette meridian on the seam ends at
    // the box where the top circle meets it, and the face was one region).
    std::map<std::pair<long long, long long>, std::pair<int, double>> firstInCopy;
    for (int sa = 0; sa < static_cast<int>(srcs_.size()); ++sa) {
      const Source& A = srcs_[sa];
      if (A.isTrim()) continue;
      for (const auto& [t, p] : {std::pair<double, P2>(A.ta, A.pts.front()), std::pair<double, P2>(A.tb, A.pts.back())}) {
        if (!inBox(p)) continue;
        const P2 shift = p - wrapIntoDomain(S_, closedU_, closedV_, p);
        const std::pair<long long, long long> copy{std::llround(shift.x / std::max(S_.u1() - S_.u0(), 1e-300)),
                                                   std::llround(shift.y / std::max(S_.v1() - S_.v0(), 1e-300))};
        const auto [at, isNew] = firstInCopy.insert({copy, {sa, t}});
        if (!isNew) unions_.emplace_back(addEvent(at->second.first, at->second.second), addEvent(sa, t));
      }
    }
    if (firstInCopy.empty()) continue;
    for (size_t a = 0; a < loose.size(); ++a)
      if (inBox(loose[a].p)) paired[a] = true;
  }
  for (size_t a = 0; a < loose.size(); ++a)
    for (size_t b = a + 1; b < loose.size(); ++b)
      if (loose[a].src != loose[b].src && glm::length(loose[a].p - loose[b].p) <= reach) {
        unions_.emplace_back(addEvent(loose[a].src, loose[a].t), addEvent(loose[b].src, loose[b].t));
        paired[a] = paired[b] = true;
      }
  // A trim is met within its edge's own tolerance too: a file's pcurve may stray from its face
  // by that much (wrenchnut.stp: a side's pcurve 3e-3 outside the surface's domain, where the
  // silhouette ends), so the reach onto it grows by the tolerance in (u, v).
  // (The tolerance in (u, v) by the slower of the surface's two speeds at the end: along the
  // other the step is shorter still.)
  double slow = 0;
  auto reachOf = [&](const Source& B) {
    if (B.kind != UvStretch::Source::Trim || !(slow > 0)) return reach;
    return reach + model_.edges[model_.coedges[B.index].edge].tolerance / slow;
  };
  const double fastest = maxSpeed(S_);
  for (size_t a = 0; a < loose.size(); ++a) {
    if (paired[a]) continue;
    {
      const SurfaceDerivs D = S_.derivs(std::clamp(loose[a].p.x, S_.u0(), S_.u1()), std::clamp(loose[a].p.y, S_.v0(), S_.v1()));
      slow = std::max(std::min(glm::length(D.Su), glm::length(D.Sv)), kSlowSpeedFloor * fastest);
    }
    int bestSrc = -1, bestSeg = -1;
    double best = INFINITY;  // distance beyond the curve's reach
    for (int sb = 0; sb < static_cast<int>(srcs_.size()); ++sb) {
      if (sb == loose[a].src) continue;
      const Source& B = srcs_[sb];
      const double r = reachOf(B);
      for (int k = 0; k + 1 < static_cast<int>(B.pts.size()); ++k) {
        const double d = segDist(loose[a].p, B.pts[k], B.pts[k + 1]) - B.chord[k] - r;
        if (d < best) best = d, bestSrc = sb, bestSeg = k;
      }
    }
    if (bestSrc < 0 || best > 0) continue;
    const auto [t, d] = project(srcs_[bestSrc], bestSeg, loose[a].p);
    if (d <= reachOf(srcs_[bestSrc])) unions_.emplace_back(addEvent(loose[a].src, loose[a].t), addEvent(bestSrc, t));
  }
}

/// Unite the events within tol_ of each other. They are hashed into square cells of side
/// kNodeCellTolFactor·tol_, whose diagonal is below tol_: the events of one cell are one node
/// (each checked against the cell's first), and two cells are joined when any of their events are within tol_ (only cells up
/// to kNodeCellReach apart can be). The same components as testing every pair; the union–find's
/// roots are the smallest indices, so the numbering does not depend on the order of unions.
void Arrangement::clusterEvents(Dsu& dsu) const {
  // Step 1: events sorted by cell.
  P2 origin(INFINITY);
  for (const Event& e : events_) origin = glm::min(origin, e.p);
  using Key = std::tuple<long long, long long, int>;
  std::vector<Key> keys(events_.size());
  for (size_t e = 0; e < events_.size(); ++e) {
    const P2 c = (events_[e].p - origin) / (kNodeCellTolFactor * tol_);
    keys[e] = {static_cast<long long>(std::floor(c.x)), static_cast<long long>(std::floor(c.y)), static_cast<int>(e)};
  }
  std::sort(keys.begin(), keys.end());
  // Step 2: runs of one cell, each united.
  std::vector<std::pair<size_t, size_t>> runs;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i + 1;
    while (j < keys.size() && std::get<0>(keys[j]) == std::get<0>(keys[i]) && std::get<1>(keys[j]) == std::get<1>(keys[i])) ++j;
    // (Checked against the first event: rounding of far-off coordinates may break the bound.)
    auto near = [&](size_t a, size_t b) { return glm::length(events_[std::get<2>(keys[a])].p - events_[std::get<2>(keys[b])].p) <= tol_; };
    for (size_t k = i + 1; k < j; ++k)
      if (near(i, k)) dsu.unite(std::get<2>(keys[i]), std::get<2>(keys[k]));
      else
        for (size_t l = i + 1; l < j; ++l)
          if (l != k && near(k, l)) dsu.unite(std::get<2>(keys[k]), std::get<2>(keys[l]));
    runs.push_back({i, j});
    i = j;
  }
  // Step 3: each cell against the later cells within reach, until one pair is within tol_.
  for (const auto& [i0, i1] : runs) {
    const long long cx = std::get<0>(keys[i0]), cy = std::get<1>(keys[i0]);
    for (long long dx = 0; dx <= kNodeCellReach; ++dx) {
      auto it = std::lower_bound(keys.begin(), keys.end(), Key{cx + dx, dx ? cy - kNodeCellReach : cy + 1, -1});
      while (it != keys.end() && std::get<0>(*it) == cx + dx && std::get<1>(*it) <= cy + kNodeCellReach) {
        auto end = it;
        while (end != keys.end() && std::get<0>(*end) == std::get<0>(*it) && std::get<1>(*end) == std::get<1>(*it)) ++end;
        bool joined = dsu.find(std::get<2>(*it)) == dsu.find(std::get<2>(keys[i0]));
        for (size_t a = i0; a < i1 && !joined; ++a)
          for (auto b = it; b != end && !joined; ++b)
            if (glm::length(events_[std::get<2>(*b)].p - events_[std::get<2>(keys[a])].p) <= tol_) {
              dsu.unite(std::get<2>(keys[a]), std::get<2>(*b));
              joined = true;
            }
        it = end;
      }
    }
  }
}

void Arrangement::buildEdges() {
  // Step 1: every source's ends are events; consecutive co-edges of a loop meet.
  std::vector<int> startEv(srcs_.size()), endEv(srcs_.size());
  for (int s = 0; s < static_cast<int>(srcs_.size()); ++s) {
    startEv[s] = addEvent(s, srcs_[s].ta);
    endEv[s] = addEvent(s, srcs_[s].tb);
  }
  for (const auto& loop : loopSrcs_)
    for (size_t k = 0; k < loop.size(); ++k) {
      const auto [a, ra] = loop[k];
      const auto [b, rb] = loop[(k + 1) % loop.size()];
      unions_.emplace_back(ra ? startEv[a] : endEv[a], rb ? endEv[b] : startEv[b]);
    }
  // Step 2: nodes: the unions above plus events within the tolerance (sweep along u).
  Dsu dsu(events_.size());
  for (const auto& [a, b] : unions_) dsu.unite(a, b);
  clusterEvents(dsu);
  std::map<int, int> id;
  nodeOf_.assign(events_.size(), -1);
  std::vector<int> count;
  for (size_t e = 0; e < events_.size(); ++e) {
    const int r = dsu.find(static_cast<int>(e));
    auto it = id.find(r);
    if (it == id.end()) {
      it = id.emplace(r, static_cast<int>(nodePos_.size())).first;
      nodePos_.push_back(P2(0.0));
      count.push_back(0);
    }
    nodeOf_[e] = it->second;
    nodePos_[it->second] += events_[e].p;
    ++count[it->second];
  }
  for (size_t n = 0; n < nodePos_.size(); ++n) nodePos_[n] /= static_cast<double>(count[n]);
  // Step 3: each source cut at its events into edges between consecutive nodes.
  std::vector<std::vector<int>> evOf(srcs_.size());
  for (size_t e = 0; e < events_.size(); ++e) evOf[events_[e].src].push_back(static_cast<int>(e));
  edgesOfSrc_.assign(srcs_.size(), {});
  for (int s = 0; s < static_cast<int>(srcs_.size()); ++s) {
    auto& ev = evOf[s];
    std::sort(ev.begin(), ev.end(), [&](int a, int b) { return events_[a].t < events_[b].t; });
    // Consecutive events bound one edge; an edge from a node back to it is kept only when it
    // has some length (a closed curve), not when it is a cluster of events at one point.
    for (size_t k = 0; k + 1 < ev.size(); ++k) {
      const size_t j = k + 1;
      const double ta = events_[ev[k]].t, tb = events_[ev[j]].t;
      GraphEdge g{s, ta, tb, nodeOf_[ev[k]], nodeOf_[ev[j]], {}, true, false};
      const Source& S = srcs_[s];
      g.poly.push_back(S.at(ta));
      // The samples strictly inside (ta, tb) (S.ts ascending).
      for (size_t i = std::upper_bound(S.ts.begin(), S.ts.end(), ta) - S.ts.begin(); i < S.ts.size() && S.ts[i] < tb; ++i)
        g.poly.push_back(S.pts[i]);
      g.poly.push_back(S.at(tb));
      double len = 0;
      for (size_t i = 0; i + 1 < g.poly.size(); ++i) len += glm::length(g.poly[i + 1] - g.poly[i]);
      if (ta < tb && (g.n0 != g.n1 || len > kMinLoopTolFactor * tol_)) {
        edgesOfSrc_[s].push_back(static_cast<int>(edges_.size()));
        edges_.push_back(std::move(g));
      }
    }
  }
}

void Arrangement::dropOutsideAndDuplicates() {
  // Step 1: cut edges outside the trimmed face (beyond the tolerance and the loops' chords).
  double chord = 0;
  for (const Source& s : srcs_)
    if (s.isTrim())
      for (double c : s.chord) chord = std::max(chord, c);
  // (BandedPolys: the same even–odd test and distance to the trim polygons as a scan of all, in
  // time proportional to the edges near m rather than all of them.)
  for (GraphEdge& g : edges_) {
    const Source& s = srcs_[g.src];
    if (s.isTrim()) continue;
    const P2 m = s.at(0.5 * (g.ta + g.tb));
    if (trimIndex_->signedDist(m) < -(tol_ + chord)) g.alive = false;
  }
  // Step 1b: a cut edge from a node back to it that encloses no area (thin: as dropSlivers
  // judges faces) and lies along a trim (within the tolerance and the loops' chords) is a spur
  // folded onto its node — a cut's overshoot past a trim it runs nearly along, both ends
  // joined to that trim's one node. Left in, it sat among the node's
  // half-edges and face tracing went round it: the cuts through that node were dropped as
  // dangling (ec_turbine-A face 2 under (−0.6, 0.2, −0.75)).
  for (GraphEdge& g : edges_) {
    if (!g.alive || g.n0 != g.n1 || srcs_[g.src].isTrim() || g.poly.size() < 2) continue;
    const P2 m = srcs_[g.src].at(0.5 * (g.ta + g.tb));
    if (std::abs(trimIndex_->signedDist(m)) > tol_ + chord) continue;  // along a trim only
    double area2 = 0;
    for (size_t i = 0; i < g.poly.size(); ++i) area2 += cross2(g.poly[i] - g.poly[0], g.poly[(i + 1) % g.poly.size()] - g.poly[0]);
    const double perimeter = polylineLength(g.poly) + glm::length(g.poly.back() - g.poly.front());
    if (std::abs(area2) <= kThinTolFactor * tol_ * perimeter) g.alive = false;
  }
  // Step 2: edges between the same two nodes that lie within the tolerance of each other are
  // one: the trim (or the earlier cut) is kept.
  auto distToEdge = [&](const GraphEdge& f, P2 p) {
    const Source& s = srcs_[f.src];
    double best = INFINITY;
    int bestSeg = -1;
    // The segments of [f.ta, f.tb] only (ts ascends): the first whose end passes f.ta, up to
    // the last that starts before f.tb.
    const int k0 = std::max(0, static_cast<int>(std::upper_bound(s.ts.begin(), s.ts.end(), f.ta) - s.ts.begin()) - 1);
    for (int k = k0; k + 1 < static_cast<int>(s.ts.size()) && s.ts[k] < f.tb; ++k)
      if (s.ts[k + 1] > f.ta) {
        const double d = segDist(p, s.pts[k], s.pts[k + 1]);
        if (d < best) best = d, bestSeg = k;
      }
    if (bestSeg < 0) return double(INFINITY);
    const double t = std::clamp(project(s, bestSeg, p).first, f.ta, f.tb);
    return glm::length(s.at(t) - p);
  };
  std::map<std::pair<int, int>, std::vector<int>> byNodes;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
    if (edges_[e].alive) byNodes[{std::min(edges_[e].n0, edges_[e].n1), std::max(edges_[e].n0, edges_[e].n1)}].push_back(e);
  for (auto& [key, group] : byNodes) {
    if (group.size() < 2) continue;
    std::stable_sort(group.begin(), group.end(), [&](int a, int b) {
      return srcs_[edges_[a].src].isTrim() > srcs_[edges_[b].src].isTrim();
    });
    for (size_t i = 0; i < group.size(); ++i) {
      GraphEdge& e = edges_[group[i]];
      if (srcs_[e.src].isTrim()) continue;
      for (size_t j = 0; j < i && e.alive; ++j) {
        const GraphEdge& f = edges_[group[j]];
        if (!f.alive) continue;
        bool same = true;
        for (int k = 1; k <= kDuplicateSamples && same; ++k) {
          const P2 p = srcs_[e.src].at(e.ta + (e.tb - e.ta) * k / (kDuplicateSamples + 1));
          same = distToEdge(f, p) <= kDuplicateTolFactor * tol_;
        }
        if (same) e.alive = false;
      }
    }
  }
  // Step 3: a cut edge lying along other curves between nodes they do not share (two copies of
  // one curve along a trim, each joined to it at its own vertices: the trim is cut at the
  // vertices of both, so no single trim edge has the cut edge's two nodes) is one with them
  // too: dropped when every sample lies within the tolerance of a trim edge or of an earlier
  // cut edge still alive. Left in, it bounded a zero-width sliver that no writer can orient.
  std::vector<glm::dvec4> box(edges_.size());
  for (size_t e = 0; e < edges_.size(); ++e) {
    P2 lo(INFINITY), hi(-INFINITY);
    for (const P2& q : edges_[e].poly) lo = glm::min(lo, q), hi = glm::max(hi, q);
    box[e] = glm::dvec4(lo, hi);
  }
  const double reach = kDuplicateTolFactor * tol_;
  std::vector<int> degree(nodePos_.size(), 0);  // alive edges at each node
  for (const GraphEdge& g : edges_)
    if (g.alive) ++degree[g.n0], ++degree[g.n1];
  for (size_t e = 0; e < edges_.size(); ++e) {
    GraphEdge& g = edges_[e];
    if (!g.alive || srcs_[g.src].isTrim()) continue;
    std::vector<size_t> near;
    for (size_t f = 0; f < edges_.size(); ++f) {
      const GraphEdge& h = edges_[f];
      if (f == e || !h.alive || h.src == g.src || (!srcs_[h.src].isTrim() && f > e)) continue;
      if (box[f].x > box[e].z + reach || box[f].z < box[e].x - reach || box[f].y > box[e].w + reach || box[f].w < box[e].y - reach)
        continue;
      near.push_back(f);
    }
    if (near.empty()) continue;
    bool along = true;
    for (int k = 1; k <= kDuplicateSamples && along; ++k) {
      const P2 p = srcs_[g.src].at(g.ta + (g.tb - g.ta) * k / (kDuplicateSamples + 1));
      along = std::any_of(near.begin(), near.end(), [&](size_t f) { return distToEdge(edges_[f], p) <= reach; });
    }
    // Not an edge joining the rest of the graph to the curves it lies near at a node that is
    // none of theirs: a connector shorter than the reach (from a crossing of two cuts just off
    // the trim to the trim), not a copy of a curve. Dropped, the cuts through that node were
    // cut off from the trim and the face was one region (ec_turbine-A face 29 under
    // (0.45, −0.7, 0.55): two nearly coincident traces crossing 3 tolerances off the trim,
    // 0.93 accessible where the oracle says 0.50; face 19 under +z, 1.1 tolerances off it).
    if (along)
      for (const int n : {g.n0, g.n1}) {
        const bool theirs = std::any_of(near.begin(), near.end(), [&](size_t f) { return edges_[f].n0 == n || edges_[f].n1 == n; });
        if (!theirs && degree[n] > 1) along = false;
      }
    if (along) g.alive = false, --degree[g.n0], --degree[g.n1];
  }
}

/// The direction of half-edge h at its tail: from the node towards the curve's point at arc
/// length r. That point is taken on the exact curve: curves tangent at a node (a hole touching
/// the outer loop, ec_turbine-A face 2) part there only at second order, below the chord error
/// of their independently sampled polylines, which ordered them the wrong way round. On the
/// polyline where the curve does not move there (a singular end).
P2 Arrangement::tailDirection(int h) const {
  const GraphEdge& g = edges_[h / 2];
  const Source& S = srcs_[g.src];
  const P2 node = nodePos_[h % 2 ? g.n1 : g.n0];
  const std::vector<P2> poly = halfPoly(h);
  const double len = polylineLength(poly);
  const double r = std::min(len / 3, std::max(kDirRadiusRel * extent_, kDirTolFactor * tol_));
  const double from = h % 2 ? g.tb : g.ta, to = h % 2 ? g.ta : g.tb;
  const double speed = glm::length(S.tangent(from));
  if (speed > 0) {
    const double dt = std::min(r / speed, std::abs(to - from) / 3);
    return S.at(from + (to > from ? dt : -dt)) - node;
  }
  P2 q = poly.back();
  double acc = 0;
  for (size_t i = 0; i + 1 < poly.size(); ++i) {
    const double l = glm::length(poly[i + 1] - poly[i]);
    if (acc + l >= r && l > 0) {
      q = poly[i] + (poly[i + 1] - poly[i]) * ((r - acc) / l);
      break;
    }
    acc += l;
  }
  return q - node;
}

/// Faces of the planar graph: at each node the outgoing half-edges sorted counter-clockwise;
/// the face to the left of h continues with the half-edge preceding twin(h). Cut edges with one
/// face on both sides (dangling trees, bridges between loops) are dropped; true if any was.
bool Arrangement::traceFaces(std::vector<int>& cycleOf, std::vector<std::vector<int>>& cycles) {
  const int H = 2 * static_cast<int>(edges_.size());
  auto tail = [&](int h) { return h % 2 ? edges_[h / 2].n1 : edges_[h / 2].n0; };
  std::vector<std::vector<std::pair<double, int>>> out(nodePos_.size());
  for (int h = 0; h < H; ++h) {
    if (!edges_[h / 2].alive) continue;
    const P2 d = tailDirection(h);
    out[tail(h)].push_back({std::atan2(d.y, d.x), h});
  }
  std::vector<int> pos(H, -1);
  for (auto& o : out) {
    std::sort(o.begin(), o.end());
    for (size_t i = 0; i < o.size(); ++i) pos[o[i].second] = static_cast<int>(i);
  }
  cycleOf.assign(H, -1);
  cycles.clear();
  for (int h0 = 0; h0 < H; ++h0) {
    if (!edges_[h0 / 2].alive || cycleOf[h0] >= 0) continue;
    std::vector<int> cyc;
    int h = h0;
    for (int steps = 0; steps <= H && cycleOf[h] < 0; ++steps) {
      cycleOf[h] = static_cast<int>(cycles.size());
      cyc.push_back(h);
      const int twin = h ^ 1;
      const auto& o = out[tail(twin)];
      h = o[(pos[twin] + o.size() - 1) % o.size()].second;
    }
    cycles.push_back(std::move(cyc));
  }
  bool any = false;
  for (size_t e = 0; e < edges_.size(); ++e)
    if (edges_[e].alive && !srcs_[edges_[e].src].isTrim() && cycleOf[2 * e] == cycleOf[2 * e + 1]) {
      edges_[e].alive = false;
      edges_[e].dangling = true;
      any = true;
    }
  return any || dropSlivers(cycleOf, cycles);
}

bool Arrangement::dropSlivers(const std::vector<int>& cycleOf, const std::vector<std::vector<int>>& cycles) {
  // A bounded face (counter-clockwise) smaller than kSliverTolFactor tolerances across, or a
  // face thinner than kThinTolFactor tolerances on average (either orientation: the runs of a
  // thin wedge may cross, turning its ring), with a cut edge shared with another face: that
  // edge goes (the shortest such), the two faces are one, and what it leaves dangling goes in
  // the next pass. Such faces are where traced runs
  // nearly coincide or overshoot each other by their own accuracy (the pawn's body under
  // (−0.6, 0.2, −0.75): two runs crossing twice within 3e-4); their fitted curves cross each
  // other, and the piece is not a valid face.
  bool any = false;
  for (const std::vector<int>& cyc : cycles) {
    std::vector<P2> ring;
    for (int h : cyc) {
      const std::vector<P2> poly = halfPoly(h);
      ring.insert(ring.end(), poly.begin(), poly.end());
    }
    P2 lo(INFINITY), hi(-INFINITY);
    for (const P2& q : ring) lo = glm::min(lo, q), hi = glm::max(hi, q);
    double area2 = 0;  // shoelace of the closed ring, about its box corner (rounding)
    for (size_t i = 0; i < ring.size(); ++i) area2 += cross2(ring[i] - lo, ring[(i + 1) % ring.size()] - lo);
    const double perimeter = polylineLength(ring) + glm::length(ring.front() - ring.back());
    const bool small = area2 > 0 && std::max(hi.x - lo.x, hi.y - lo.y) <= kSliverTolFactor * tol_;
    const bool thin = std::abs(area2) <= kThinTolFactor * tol_ * perimeter;
    if (!small && !thin) continue;
    int drop = -1;
    double shortest = INFINITY;
    for (int h : cyc) {
      const GraphEdge& g = edges_[h / 2];
      if (!g.alive || srcs_[g.src].isTrim() || cycleOf[h ^ 1] == cycleOf[h]) continue;
      const std::vector<P2> poly = halfPoly(h);
      const double len = polylineLength(poly);
      if (len < shortest) shortest = len, drop = h / 2;
    }
    if (drop < 0) continue;
    edges_[drop].alive = false;
    any = true;
  }
  return any;
}

/// Pole of inaccessibility of polygons (outer + holes, even–odd) by the quadtree search of
/// polylabel (Agafonkin 2016): the point farthest from the boundary to kPoleRel of the box.
std::pair<P2, double> poleOfInaccessibility(const std::vector<std::vector<P2>>& polys) {
  P2 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : polys)
    for (const P2& q : p) lo = glm::min(lo, q), hi = glm::max(hi, q);
  const P2 size = hi - lo;
  const double precision = kPoleRel * std::max(size.x, size.y);
  const BandedPolys banded(polys);
  auto sdist = [&](P2 p) { return banded.signedDist(p); };
  struct Cell {
    P2 c;
    double h, d, max;
    bool operator<(const Cell& o) const { return max < o.max; }
  };
  auto make = [&](P2 c, double h) {
    const double d = sdist(c);
    return Cell{c, h, d, d + h * std::sqrt(2.0)};
  };
  // Step 1: cover the box with square cells; the best so far starts at the box centre.
  std::priority_queue<Cell> queue;
  const double longSide = std::max(size.x, size.y);
  if (!(longSide > 0)) return {0.5 * (lo + hi), 0.0};  // a point: no interior
  const double cs = std::max(std::min(size.x, size.y), longSide / kPoleGridCells);
  const double h = 0.5 * cs;
  for (double x = lo.x; x < hi.x; x += cs)
    for (double y = lo.y; y < hi.y; y += cs) queue.push(make(P2(x + h, y + h), h));
  Cell best = make(0.5 * (lo + hi), 0);
  // Step 2: refine the most promising cells until none can beat the best by the precision.
  int cells = 0;
  while (!queue.empty() && cells < kPoleMaxCells) {
    const Cell c = queue.top();
    queue.pop();
    if (c.d > best.d) best = c;
    if (c.max - best.d <= precision) continue;
    const double q = 0.5 * c.h;
    for (const P2 o : {P2(-q, -q), P2(q, -q), P2(-q, q), P2(q, q)}) queue.push(make(c.c + o, q)), ++cells;
  }
  return {best.c, best.d};
}

int Arrangement::trimSide(const UvLoop& loop) const {
  // Probes on both sides of a trim stretch's middle, kTrimProbeRel of the domain away (beyond
  // the trim polygons' chord error): the face lies on the side whose probe is inside.
  for (const UvStretch& st : loop.stretches) {
    if (st.source == UvStretch::Source::Cut) continue;
    const Curve2& c = st.curve;
    const std::vector<P2> d = c.derivs(0.5 * (c.firstParam() + c.lastParam()), 1);
    const double l = glm::length(d[1]);
    if (!(l > 0)) continue;
    const P2 left = P2(-d[1].y, d[1].x) * (kTrimProbeRel * extent_ / l);
    const bool inL = trimIndex_->inside(d[0] + left), inR = trimIndex_->inside(d[0] - left);
    if (inL != inR) return inL ? 1 : -1;
  }
  return 0;
}

UvLoop Arrangement::makeLoop(const std::vector<int>& cycle) const {
  // Step 1: the half-edges as stretches of their sources (traversal order).
  struct Piece {
    int src;
    double t0, t1;
    int endNode;
  };
  std::vector<int> degree(nodePos_.size(), 0);
  for (const GraphEdge& g : edges_)
    if (g.alive) ++degree[g.n0], ++degree[g.n1];
  std::vector<Piece> ps;
  for (int h : cycle) {
    const GraphEdge& g = edges_[h / 2];
    ps.push_back(h % 2 ? Piece{g.src, g.tb, g.ta, g.n0} : Piece{g.src, g.ta, g.tb, g.n1});
  }
  // Step 2: merge consecutive pieces of one source through nodes nothing else touches (their
  // parameters there may differ within the tolerance: the node clusters events of several
  // joins, e.g. of a dropped cut lying along a trim).
  auto joins = [&](const Piece& a, const Piece& b) {
    return a.src == b.src && degree[a.endNode] == 2 && (a.t1 - a.t0) * (b.t1 - b.t0) > 0 && (b.t0 - a.t0) * (a.t1 - a.t0) > 0;
  };
  const size_t n = ps.size();
  size_t start = 0;
  while (start < n && joins(ps[(start + n - 1) % n], ps[start])) ++start;
  if (start == n) start = 0;
  std::vector<Piece> merged;
  for (size_t k = 0; k < n; ++k) {
    const Piece& p = ps[(start + k) % n];
    if (!merged.empty() && k > 0 && joins(merged.back(), p)) merged.back().t1 = p.t1, merged.back().endNode = p.endNode;
    else merged.push_back(p);
  }
  // Step 3: exact stretches; the loop starts at its smallest (u, v) start point.
  UvLoop loop;
  for (const Piece& p : merged) {
    const Source& s = srcs_[p.src];
    UvStretch st;
    st.source = s.kind, st.index = s.index, st.tag = s.tag, st.t0 = p.t0, st.t1 = p.t1;
    st.curve = translated(restrictCurve(s.curve, std::min(p.t0, p.t1), std::max(p.t0, p.t1)), s.shift);
    if (p.t0 > p.t1) st.curve = reverseCurve(st.curve);
    loop.stretches.push_back(std::move(st));
  }
  auto startOf = [](const UvStretch& s) { return s.curve.eval(s.curve.firstParam()); };
  const auto it = std::min_element(loop.stretches.begin(), loop.stretches.end(), [&](const UvStretch& a, const UvStretch& b) {
    const P2 pa = startOf(a), pb = startOf(b);
    return std::tie(pa.x, pa.y) < std::tie(pb.x, pb.y);
  });
  std::rotate(loop.stretches.begin(), it, loop.stretches.end());
  return loop;
}

void Arrangement::buildRegions(const std::vector<std::vector<int>>& cycles, UvRegions& out) {
  // Step 1: each cycle's polygon and signed (u, v) area; components of the graph.
  std::vector<std::vector<P2>> polys;
  std::vector<double> area;
  for (const auto& cyc : cycles) {
    std::vector<P2> poly;
    for (int h : cyc) {
      const std::vector<P2> p = halfPoly(h);
      poly.insert(poly.end(), p.begin(), p.end() - 1);
    }
    area.push_back(shoelace(poly));
    polys.push_back(std::move(poly));
  }
  Dsu comp(nodePos_.size());
  for (const GraphEdge& g : edges_)
    if (g.alive) comp.unite(g.n0, g.n1);
  auto compOf = [&](size_t c) { return comp.find(edges_[cycles[c][0] / 2].n0); };
  // Step 2: counter-clockwise cycles bound regions; a clockwise one is a hole of the smallest
  // region of another component that contains it (none: the unbounded face).
  std::vector<std::vector<size_t>> holes(cycles.size());
  for (size_t c = 0; c < cycles.size(); ++c) {
    if (area[c] > 0) continue;
    size_t best = cycles.size();
    for (size_t r = 0; r < cycles.size(); ++r)
      if (area[r] > 0 && compOf(r) != compOf(c) && insidePolygon(polys[r], polys[c]) &&
          (best == cycles.size() || area[r] < area[best]))
        best = r;
    if (best < cycles.size()) holes[best].push_back(c);
  }
  // Step 3: regions whose interior point lies in the trimmed face; exact loops and areas.
  const detail::GreenArea green(S_, opt_.areaRel);
  std::map<std::tuple<int, int, double, double>, double> stretchArea;  // (source, index, t0, t1) → ∫ P dv
  double chord = 0;
  for (const Source& s : srcs_)
    for (double c : s.chord) chord = std::max(chord, c);
  for (size_t c = 0; c < cycles.size(); ++c) {
    if (!(area[c] > 0)) continue;
    std::vector<std::vector<P2>> rp{polys[c]};
    for (size_t hc : holes[c]) rp.push_back(polys[hc]);
    const auto [interior, dist] = poleOfInaccessibility(rp);
    UvLoop outer = makeLoop(cycles[c]);
    // In the face or not: decided by a trim stretch of the cycle where it has one (the side of
    // the trim it runs on), else by the interior point. A sliver between a cut and a trim
    // (a shadow meeting the trim at a shallow angle) is thinner than the trim polygons' chord
    // error, so its interior point cannot decide it; dropping it would lose its area.
    const int side = trimSide(outer);
    if (side < 0 || (side == 0 && !trimIndex_->inside(interior))) continue;
    UvRegion reg;
    reg.interior = interior;
    reg.clearance = std::max(0.0, dist - chord);
    reg.loops.push_back(std::move(outer));
    reg.loops.back().outer = true;
    for (size_t hc : holes[c]) reg.loops.push_back(makeLoop(cycles[hc]));
    out.regions.push_back(std::move(reg));
  }
  // Step 4: the areas (a single region is the whole face: run() gives it the face's area).
  for (UvRegion& reg : out.regions)
    for (const UvLoop& l : reg.loops)
      for (size_t k = 0; k < l.stretches.size(); ++k) {
        const UvStretch& st = l.stretches[k];
        const Curve2& a = st.curve;
        const Curve2& b = l.stretches[(k + 1) % l.stretches.size()].curve;
        const P2 end = a.eval(a.lastParam()), next = b.eval(b.firstParam());
        // A cut stretch bounds the regions on both its sides, traversed once each way: its
        // integral is computed once and negated for the other side.
        const auto key = std::make_tuple(static_cast<int>(st.source), st.index, st.t0, st.t1);
        const auto back = stretchArea.find(std::make_tuple(static_cast<int>(st.source), st.index, st.t1, st.t0));
        if (out.regions.size() == 1) continue;
        double g = 0;
        if (back != stretchArea.end()) g = -back->second;
        else stretchArea[key] = g = green.curve(a);
        reg.area += g + green.segment(end, next);
      }
  for (UvRegion& reg : out.regions)
    for (const UvLoop& l : reg.loops)
      for (size_t k = 0; k < l.stretches.size(); ++k) {
        const Curve2& a = l.stretches[k].curve;
        const Curve2& b = l.stretches[(k + 1) % l.stretches.size()].curve;
        reg.uvArea += detail::GreenArea::uvCurve(a) + detail::GreenArea::uvSegment(a.eval(a.lastParam()), b.eval(b.firstParam()));
      }
}

UvRegions Arrangement::run() {
  UvRegions out;
  // Step 1: the (u, v) tolerance from the model one and the surface's largest speed.
  extent_ = std::max(S_.u1() - S_.u0(), S_.v1() - S_.v0());
  const double speed = maxSpeed(S_);
  tol_ = speed > 0 ? opt_.tol / speed : kMaxUvTolRel * extent_;
  tol_ = std::clamp(tol_, kMinUvTolRel * extent_, kMaxUvTolRel * extent_);
  closedU_ = closedInU(S_), closedV_ = closedInV(S_);
  // Step 2: the curves, their crossings and joins, the graph.
  addTrims();
  trimIndex_ = std::make_unique<BandedPolys>(trimPolys_);
  addCuts();
  findCrossings();
  joinNearVertices();
  buildEdges();
  dropOutsideAndDuplicates();
  // Step 3: faces, dropping what splits nothing until nothing more is dropped.
  std::vector<int> cycleOf;
  std::vector<std::vector<int>> cycles;
  for (int pass = 0; pass < 64 && traceFaces(cycleOf, cycles); ++pass) {
  }
  // Step 4: regions, in a deterministic order (by their smallest (u, v) boundary point).
  buildRegions(cycles, out);
  auto key = [](const UvRegion& r) {
    P2 m(INFINITY);
    for (const UvStretch& s : r.loops[0].stretches)
      for (double t : {s.curve.firstParam(), 0.5 * (s.curve.firstParam() + s.curve.lastParam())}) {
        const P2 p = s.curve.eval(t);
        if (std::tie(p.x, p.y) < std::tie(m.x, m.y)) m = p;
      }
    return m;
  };
  std::vector<std::pair<P2, size_t>> keys;
  for (size_t i = 0; i < out.regions.size(); ++i) keys.push_back({key(out.regions[i]), i});
  std::sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.x, a.first.y, a.second) < std::tie(b.first.x, b.first.y, b.second);
  });
  std::vector<UvRegion> sorted;
  for (const auto& k : keys) sorted.push_back(std::move(out.regions[k.second]));
  out.regions = std::move(sorted);
  // Step 5: counts and the check of Σ region areas against the whole face.
  std::vector<bool> used(cuts_.size(), false);
  for (const UvRegion& r : out.regions)
    for (const UvLoop& l : r.loops)
      for (const UvStretch& s : l.stretches)
        if (s.source == UvStretch::Source::Cut) used[s.index] = true;
  out.cutsUsed = static_cast<int>(std::count(used.begin(), used.end(), true));
  for (size_t s = 0; s < srcs_.size(); ++s) {
    bool prev = false;
    double prevEnd = NAN;
    for (int e : edgesOfSrc_[s]) {
      const bool d = edges_[e].dangling;
      if (d && !(prev && edges_[e].ta == prevEnd)) ++out.cutsDangling;
      prev = d, prevEnd = edges_[e].tb;
    }
  }
  out.faceArea = trimmedFaceArea(model_, static_cast<int>(&F_ - model_.faces.data()), opt_.areaRel);
  // One region: the whole face (the same integral over the same loops, up to rounding).
  if (out.regions.size() == 1) out.regions[0].area = out.faceArea;
  double sum = 0;
  for (const UvRegion& r : out.regions) sum += r.area;
  if (std::abs(sum - out.faceArea) > kAreaCheckRel * std::abs(out.faceArea))
    out.problems.push_back("regions' areas sum to " + std::to_string(sum) + ", the face's is " + std::to_string(out.faceArea) +
                           " (relative difference " + std::to_string((sum - out.faceArea) / out.faceArea) + ")");
  return out;
}

}  // namespace

UvRegions splitFaceUv(const Model& model, int face, const std::vector<UvCut>& cuts, const UvRegionOptions& opt) {
  return Arrangement(model, face, cuts, opt).run();
}

}  // namespace sv
