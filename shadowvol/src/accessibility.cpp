/// \file accessibility.cpp
/// Accessibility regions in each face's (u, v) (accessibility.h): contours of each direction,
/// their rulings traced to the first surface they meet (the shadow boundaries), the faces split
/// by those traces and their own silhouettes, every region classified by the definition.
#include "shadowvol/accessibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "shadowvol/curve_fit.h"
#include "shadowvol/parallel_for.h"
#include "shadowvol/silhouette.h"
#include "shadowvol/ray_caster.h"
#include "shadowvol/trim.h"

namespace sv {
namespace {

// Lengths below are relative to the model's bounding-box diagonal.
/// A ruling starts this far on the lit side of its shadow surface (along C' × d): the limit
/// from the lit side is the shadow boundary, and a ray there no longer runs exactly through
/// the edges and walls it starts on (an edge-on wall under an axis pull is met at no point).
constexpr double kOffsetRel = 1e-9;
/// ... and at least kSilhouetteOffset contour tolerances for an interior silhouette: the
/// fitted curve lies up to the tolerance off the true silhouette, so a ruling from it can run
/// just inside its own surface and touch it again ~sqrt(2·R·tol) further on (and the root
/// finder spends long resolving such near-tangent touches).
constexpr double kSilhouetteOffset = 10;
/// A hit on an interior silhouette's own face with |n̂·d̂| below kSelfGraze within
/// kSelfGrazeReachRel of the origin is the ruling touching the surface it left, not a shadow
/// boundary. (An edge's rulings meeting its own curved face at a grazing angle are real: the
/// rim of a hole shadowing the hole's wall next to its silhouette.)
constexpr double kSelfGraze = 1e-2, kSelfGrazeReachRel = 1e-2;
/// A hit this close behind a ruling's origin still counts: a contour lying on another face
/// (a part standing on a slab) cuts that face.
constexpr double kTouchRel = 1e-9;
/// Hits on a contour's own faces nearer than this are the contour itself ...
constexpr double kSelfRel = 1e-7;
/// ... and so are those within kOwnTolFactor of the contour's edge tolerance over the sine of
/// the ray's angle with the face (at least kSliverMinSine): a file's edge lies up to its
/// tolerance off the faces, so a ray from it can cross a sliver of its own face.
constexpr double kOwnTolFactor = 2, kSliverMinSine = 0.25;
/// A first hit leaving its face (n̂·d̂ ≥ 0) below this is retried from kOwnTolFactor times the
/// face's largest edge tolerance off the shadow surface (ContourTracer::at).
constexpr double kGrazeExit = 1e-2;
using tol::kFacing;
using tol::kGraze;
/// Initial samples along a contour: one per this length, within [kMinSamples, kMaxSamples].
constexpr double kSampleStepRel = 4e-3;
constexpr int kMinSamples = 16, kMaxSamples = 4096;
/// The traced polyline is refined until its chords' midpoints are within this of the true
/// trace (or the tolerance, if larger).
constexpr double kPolylineRel = 1e-5;
/// Ends of traced runs on one face within kJoinFactor polyline tolerances of each other are
/// one point (two runs of neighbouring contours meet within their polyline tolerance of each
/// other, not of the true corner): both move to their midpoint.
constexpr double kJoinFactor = 2;
/// ... and ends that are shadows of one contour end point, from kBridgeMinFactor join
/// tolerances up to kContourEndReachRel (relative) apart, are bridged by a segment (closer ones
/// are the trace's own scatter: bridged, the teapot's face 28 under (−0.6, 0.2, −0.75) went
/// from 0.0678 to 0.0643 against the oracle's 0.0673).
constexpr double kContourEndReachRel = 1e-2, kBridgeMinFactor = 10;
/// A run's end within kConvergeFactor polyline tolerances of a silhouette of its face ends on it
/// (endOnSilhouettes).
constexpr double kConvergeFactor = 2;
/// ... when at least this many of its points besides the end lie that near it.
constexpr size_t kConvergeMinPoints = 3;
/// ... and at most 1/kConvergeMaxShare of them (more: the run lies along the silhouette).
constexpr size_t kConvergeMaxShare = 5;
/// A run's end at a first hit with |n̂·d̂| at most this is grazing (endGrazingOnSilhouettes).
constexpr double kGrazeEnd = 1e-2;
/// Longest chord of a traced polyline.
constexpr double kMaxChordRel = 2e-2;
/// A chord shorter than kChordDone polyline tolerances is not refined further.
constexpr double kChordDone = 2;
/// Halvings of a sample interval before a change of the first hit is taken as a jump (the
/// interval is then ~2^-kMaxDepth of the contour's range: the bisection's answer).
constexpr int kMaxDepth = 44;
/// The pieces of a face must sum to its area within this (relative; issue #16's bar).
constexpr double kPiecesSumRel = 1e-6;
using tol::kLiftRel;
/// A traced run whose points all lie within this of its first is a point (the bisection
/// settling on one place from both sides of a jump), not a cut.
constexpr double kPointRunRel = 1e-7;
/// Points of a traced run closer than this (uv, relative to the face's domain) are one.
constexpr double kSamePointUvRel = 1e-14;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Distance from p to the segment [a, b].
double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double l2 = glm::dot(ab, ab);
  const double s = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + s * ab));
}

glm::dvec3 outwardNormal(const Face& f, const glm::dvec2& uv) { return outwardUnitNormal(f, uv.x, uv.y); }

/// The foot of X on S by Gauss–Newton from uv (updated); true when it lies within `tol` of X.
bool footOnSurface(const BSplineSurface& S, const glm::dvec3& X, glm::dvec2& uv, double tol) {
  constexpr int kFootIterations = 30;
  const bool cu = closedInU(S), cv = closedInV(S);
  glm::dvec2 q = uv;
  for (int it = 0; it < kFootIterations; ++it) {
    const glm::dvec2 w = wrapIntoDomain(S, cu, cv, q);
    const SurfaceDerivs D = S.derivs(w.x, w.y);
    const glm::dvec3 r = D.S - X;
    const double a = glm::dot(D.Su, D.Su), b = glm::dot(D.Su, D.Sv), c = glm::dot(D.Sv, D.Sv);
    const double det = a * c - b * b;
    if (!(det > 0)) break;
    const double gu = glm::dot(D.Su, r), gv = glm::dot(D.Sv, r);
    const glm::dvec2 step((c * gu - b * gv) / det, (a * gv - b * gu) / det);
    q -= step;
    if (!cu) q.x = std::clamp(q.x, S.u0(), S.u1());
    if (!cv) q.y = std::clamp(q.y, S.v0(), S.v1());
    if (glm::length(step) <= 1e-15 * std::max(S.u1() - S.u0(), S.v1() - S.v0())) break;
  }
  const glm::dvec2 w = wrapIntoDomain(S, cu, cv, q);
  if (!(glm::length(S.eval(w.x, w.y) - X) <= tol)) return false;
  uv = q;
  return true;
}

/// One traced shadow-boundary run on one face.
struct Run {
  int face = -1;
  std::vector<glm::dvec2> uv;
  bool fromStart = false, toEnd = false;  ///< its first point is the contour's first sample, its last the last
  double extent = 0;  ///< largest distance (model units) of a point from the first
  glm::dvec3 first{0.0};
  /// The contour's end point in the face's (u, v), where it lies on the face, before the first
  /// point (start) and after the last (end): put there by applyExtensions unless the step to it
  /// crosses another run.
  std::optional<glm::dvec2> extendStart, extendEnd;
  /// The contour's end points C(t0) (fromStart) and C(t1) (toEnd): the runs of contours that
  /// meet there are shadows of one point and meet too (joinRunEnds).
  glm::dvec3 startX{0.0}, endX{0.0};
  /// |n̂·d̂| of the first hit at its first and last point (1 where the point is no hit: an
  /// extension to the contour, a bridge): a grazing end stops short of the face's silhouette.
  double firstCos = 1, lastCos = 1;
};

/// Traces the first front-facing hits of one contour's rulings (the shadow boundary it casts).
class ContourTracer {
 public:
  ContourTracer(const Model& m, const RayCaster& rc, const Contour& c, const glm::dvec3& d, double diag, double tolRel)
      : m_(m), rc_(rc), c_(c), d_(glm::normalize(d)), diag_(diag),
        polyTol_(std::max(tolRel, kPolylineRel) * diag), maxChord_(kMaxChordRel * diag) {
    own_[0] = c.sourceFace;
    own_[1] = c.otherFace;
    if (c.sourceEdge >= 0) ownTol_ = m.edges[c.sourceEdge].tolerance;
    offset_ = kOffsetRel * diag;
    if (c.kind == ContourKind::Silhouette) offset_ = std::max(offset_, kSilhouetteOffset * tolRel * diag);
  }

  long rays = 0;

  std::vector<Run> trace() {
    // A silhouette of a solid's face whose shadow side is outside the face (against the face's
    // normal: the surface bends over its ruling, Eq. 10) sends its rulings into the material:
    // both sides of them are in shadow next to it, so it bounds no lit region. A sheet (a shell
    // outside any solid, a loose face) has no material behind it: the ruling runs through air
    // and bounds what it shadows (the Utah teapot's lip and body rings under a pull straight
    // down: the teapot's shadow on the slab was not traced).
    const bool inSolid = c_.sourceFace >= 0 && m_.faces[c_.sourceFace].solid >= 0 &&
                         m_.faces[c_.sourceFace].solid < m_.solidCount;
    if (c_.kind == ContourKind::Silhouette && c_.againstFaceNormal && inSolid) return {};
    // Initial samples along the contour's parameter.
    const double t0 = c_.xyz.firstParam(), t1 = c_.xyz.lastParam();
    const int n = std::clamp(static_cast<int>(std::ceil(c_.length / (kSampleStepRel * diag_))), kMinSamples, kMaxSamples);
    Sample prev = at(t0);
    append(prev);
    cur_.fromStart = prev.face >= 0;
    for (int k = 1; k <= n; ++k) {
      const Sample next = at(k == n ? t1 : t0 + (t1 - t0) * k / n);
      interval(prev, next, 0);
      prev = next;
    }
    cur_.toEnd = prev.face >= 0;
    close();
    // A run that reaches an end of the contour where the contour lies on the run's face (a
    // rim's rulings meeting its own curved face, tangentially at the end) ends on the contour:
    // the hit runs into the origin there, where rays graze and roots are ill-conditioned.
    for (Run& r : runs_) {
      if (r.fromStart) extendToContour(r, t0, true), r.startX = c_.xyz.eval(t0);
      if (r.toEnd) extendToContour(r, t1, false), r.endX = c_.xyz.eval(t1);
    }
    return std::move(runs_);
  }

 private:
  struct Sample {
    double t = 0;
    int face = -1;  ///< the face of a front-facing first hit, −1 if none
    glm::dvec2 uv{0.0};
    glm::dvec3 p{0.0};
    double cosine = 0;
  };

  bool own(int f) const { return f >= 0 && (f == own_[0] || f == own_[1]); }

  /// The first hit of the ruling at t, if it faces the tool.
  Sample at(double t) {
    Sample s;
    s.t = t;
    const std::vector<glm::dvec3> D = c_.xyz.derivs(t, 1);
    // Start on the lit side of the shadow surface (its normal C' × d points out of the shadow).
    glm::dvec3 side = glm::cross(D[1], d_);
    const double ls = glm::length(side);
    if (!(ls > 1e-300)) return s;  // the contour runs along d here: no ruling leaves it
    side /= ls;
    const glm::dvec3 o = D[0] + offset_ * side;
    ++rays;
    const double selfAbs = kSelfRel * diag_;
    const bool silhouette = c_.kind == ContourKind::Silhouette;
    auto accept = [&](const RayHit& h) {
      const double a = std::abs(h.cosine);
      if (a < kGraze) return false;
      if (own(h.face)) {
        const double sliver = kOwnTolFactor * ownTol_ / std::max(a, kSliverMinSine);
        if (h.t < std::max(selfAbs, sliver)) return false;
        if (silhouette && a < kSelfGraze && h.t < kSelfGrazeReachRel * diag_) return false;
      }
      return true;
    };
    // Behind the origin by up to the contour's own tolerance too: a file's edge on another face
    // lies within it of that face, on either side.
    const double touch = kTouchRel * diag_ + kOwnTolFactor * ownTol_ / kSliverMinSine;
    std::optional<RayHit> h = rc_.firstHit(o, d_, -touch, INFINITY, accept);
    // A first hit leaving a face at a grazing angle, from a ray that started outside: the ray
    // ran within the file's tolerance of a wall into a face that continues it (a fillet
    // tangent to the wall, standing out of it by up to their edge's tolerance: ec_turbine-A's
    // hub wall under +z, whose rulings ended on the fillet above it). The same ruling moved
    // off by that tolerance decides; a sheet met from behind is met by it too.
    if (h && h->cosine >= -kFacing && h->cosine < kGrazeExit) {
      const double lift = kOwnTolFactor * maxEdgeTolerance(h->face);
      if (lift > offset_) {
        const std::optional<RayHit> h2 = rc_.firstHit(D[0] + lift * side, d_, -touch, INFINITY, accept);
        if (h2 && h2->cosine < -kFacing) h = h2;
      }
    }
    if (!h || !(h->cosine < -kFacing)) return s;
    s.face = h->face;
    s.uv = h->uv;
    s.p = h->p;
    s.cosine = h->cosine;
    return s;
  }

  /// The largest tolerance of face f's edges (model units).
  double maxEdgeTolerance(int f) const {
    double t = 0;
    for (const Loop& L : m_.faces[f].loops)
      for (int c : L.coedges) t = std::max(t, m_.edges[m_.coedges[c].edge].tolerance);
    return t;
  }

  /// Refine between two samples: points where the trace is smooth, a run's end where the first
  /// hit changes (located by bisection).
  void interval(const Sample& a, const Sample& b, int depth) {
    const bool same = a.face == b.face;
    if (same && a.face < 0) return;
    const double chord = same ? glm::length(b.p - a.p) : INFINITY;
    if (same && chord <= kChordDone * polyTol_) {
      append(b);
      return;
    }
    if (depth >= kMaxDepth) {
      // A jump: the run ends at a and another starts at b.
      close();
      append(b);
      return;
    }
    const Sample mid = at(0.5 * (a.t + b.t));
    if (same && mid.face == a.face && chord <= maxChord_ && distanceToSegment(mid.p, a.p, b.p) <= polyTol_) {
      append(mid);
      append(b);
      return;
    }
    interval(a, mid, depth + 1);
    interval(mid, b, depth + 1);
  }

  /// Note the contour's point C(t) for the start (or end) of run r when it lies on r's face,
  /// within the polyline tolerance, near r's first (last) point (applyExtensions).
  void extendToContour(Run& r, double t, bool atStart) {
    const glm::dvec3 X = c_.xyz.eval(t);
    glm::dvec2 uv = atStart ? r.uv.front() : r.uv.back();
    if (!footOnSurface(m_.faces[r.face].surface, X, uv, polyTol_)) return;
    const glm::dvec2 near = atStart ? r.uv.front() : r.uv.back();
    const BSplineSurface& S = m_.faces[r.face].surface;
    if (closed(r.face, 0)) uv.x += (S.u1() - S.u0()) * std::round((near.x - uv.x) / (S.u1() - S.u0()));
    if (closed(r.face, 1)) uv.y += (S.v1() - S.v0()) * std::round((near.y - uv.y) / (S.v1() - S.v0()));
    if (glm::length(uv - near) <= kSamePointUvRel * std::max(S.u1() - S.u0(), S.v1() - S.v0())) return;
    (atStart ? r.extendStart : r.extendEnd) = uv;
  }

  /// Add a sample to the current run (a new run when the face changes); none ends the run.
  void append(const Sample& s) {
    if (s.face < 0) {
      close();
      return;
    }
    if (cur_.face != s.face) {
      close();
      cur_.face = s.face;
    }
    glm::dvec2 uv = s.uv;
    const Face& f = m_.faces[s.face];
    const BSplineSurface& S = f.surface;
    if (!cur_.uv.empty()) {
      // Unwrap across a periodic seam: the copy of (u, v) nearest the previous point.
      const glm::dvec2 prev = cur_.uv.back();
      const double pu = S.u1() - S.u0(), pv = S.v1() - S.v0();
      if (closed(s.face, 0)) uv.x += pu * std::round((prev.x - uv.x) / pu);
      if (closed(s.face, 1)) uv.y += pv * std::round((prev.y - uv.y) / pv);
      const double ext = std::max(pu, pv);
      if (glm::length(uv - prev) <= kSamePointUvRel * ext) return;
    }
    if (cur_.uv.empty()) cur_.first = s.p, cur_.firstCos = std::abs(s.cosine);
    cur_.lastCos = std::abs(s.cosine);
    cur_.extent = std::max(cur_.extent, glm::length(s.p - cur_.first));
    cur_.uv.push_back(uv);
  }

  void close() {
    if (cur_.face >= 0 && cur_.uv.size() >= 2 && cur_.extent > kPointRunRel * diag_) runs_.push_back(std::move(cur_));
    cur_ = Run{};
  }

  /// Whether face f closes along u (dir 0) or v (dir 1), cached.
  bool closed(int f, int dir) {
    if (closedFace_ != f) {
      closedFace_ = f;
      closedU_ = closedInU(m_.faces[f].surface);
      closedV_ = closedInV(m_.faces[f].surface);
    }
    return dir == 0 ? closedU_ : closedV_;
  }

  const Model& m_;
  const RayCaster& rc_;
  const Contour& c_;
  glm::dvec3 d_;
  double diag_, polyTol_, maxChord_, offset_ = 0;
  int own_[2] = {-1, -1};
  double ownTol_ = 0;
  Run cur_;
  std::vector<Run> runs_;
  int closedFace_ = -1;
  bool closedU_ = false, closedV_ = false;
};

/// The traced runs are fitted by least-squares cubics (NURBS Book §9.4.1, averaged knots)
/// within kFitFraction of the polyline tolerance of their points on the surface (a run of
/// hundreds of points becomes a few spans: the arrangement, the areas and the written faces
/// work per span), at most kMaxFitRounds times growing the poles by kFitGrowth; a run that
/// does not fit stays the polyline through its exact points.
constexpr double kFitFraction = 0.5;
constexpr int kFitDegree = 3, kMaxFitRounds = 12;
constexpr double kFitGrowth = 1.6;

/// A degree-1 curve through points (chord-length parameters on [0, 1]).
Curve2 polyline(const std::vector<glm::dvec2>& pts) {
  std::vector<double> s(pts.size(), 0.0);
  for (size_t k = 1; k < pts.size(); ++k) s[k] = s[k - 1] + glm::length(pts[k] - pts[k - 1]);
  std::vector<double> knots{0.0};
  for (size_t k = 0; k < pts.size(); ++k) knots.push_back(s.back() > 0 ? s[k] / s.back() : double(k) / (pts.size() - 1));
  knots.back() = 1.0;
  knots.push_back(1.0);
  return Curve2::fromPoles(1, knots, pts);
}

/// The run as a smooth curve within `tol` (model units) of its exact points, checked on the
/// surface at every datum and between them (against the chord's midpoint, which lies within
/// the polyline tolerance `polyTol` of the true trace); the polyline if no fit meets it.
Curve2 fitRun(const BSplineSurface& S, const std::vector<glm::dvec2>& uv, double tol, double polyTol) {
  const int m = static_cast<int>(uv.size());
  if (m <= kFitDegree + 2) return polyline(uv);
  std::vector<glm::dvec3> X(m);
  for (int i = 0; i < m; ++i) X[i] = evalWrapped(S, uv[i].x, uv[i].y);
  std::vector<double> t = chordParams<2>(uv);
  for (int i = 1; i < m; ++i)
    if (!(t[i] > t[i - 1])) return polyline(uv);  // repeated parameters: no fit
  int n = kFitDegree + 1;
  for (int round = 0; round < kMaxFitRounds && n < m; ++round, n = std::min(m, static_cast<int>(std::ceil(n * kFitGrowth)))) {
    const std::vector<double> knots = averagedKnots(t, kFitDegree, n);
    const Curve2 c = fitLeastSquares<2>(uv, t, kFitDegree, knots);
    bool ok = c.isValid();
    for (int i = 0; i < m && ok; ++i) {
      const glm::dvec2 q = c.eval(t[i]);
      ok = glm::length(evalWrapped(S, q.x, q.y) - X[i]) <= tol;
      if (ok && i + 1 < m) {
        const glm::dvec2 h = c.eval(0.5 * (t[i] + t[i + 1]));
        ok = glm::length(evalWrapped(S, h.x, h.y) - 0.5 * (X[i] + X[i + 1])) <= tol + polyTol;
      }
    }
    if (ok) return c;
  }
  return polyline(uv);
}

bool segmentsCross(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
  auto side = [](const glm::dvec2& p, const glm::dvec2& q, const glm::dvec2& r) {
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  };
  const double d1 = side(c, d, a), d2 = side(c, d, b), d3 = side(a, b, c), d4 = side(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

/// A run reaching an end of its contour where the contour lies on the run's face (a rim's
/// rulings meeting its own curved face, tangentially at the end) ends on the contour: the hit
/// runs into the origin there, where rays graze and roots are ill-conditioned. Not when the
/// step from the run's last point to the contour crosses another run on the face: the ruling
/// crossed the air before it landed, and the contour's point is off the trace (teapot_mug along
/// +z: the extension crossed another trace and pinched a region no writer can orient).
/// Whether the segment [a, b] crosses a run other than `self` and `also`.
bool crossesOtherRun(const std::vector<std::pair<Run*, int>>& runs, const Run* self, const Run* also, const glm::dvec2& a,
                     const glm::dvec2& b) {
  for (const auto& [o, dir] : runs) {
    if (o == self || o == also) continue;
    for (size_t i = 0; i + 1 < o->uv.size(); ++i)
      if (segmentsCross(a, b, o->uv[i], o->uv[i + 1])) return true;
  }
  return false;
}

void applyExtensions(std::vector<std::pair<Run*, int>>& runs) {
  std::vector<std::pair<Run*, glm::dvec2>> starts, ends;
  for (const auto& [r, dir] : runs) {
    if (r->extendStart && !crossesOtherRun(runs, r, r, *r->extendStart, r->uv.front())) starts.push_back({r, *r->extendStart});
    if (r->extendEnd && !crossesOtherRun(runs, r, r, r->uv.back(), *r->extendEnd)) ends.push_back({r, *r->extendEnd});
  }
  for (auto& [r, uv] : starts) r->uv.insert(r->uv.begin(), uv), r->firstCos = 1;
  for (auto& [r, uv] : ends) r->uv.push_back(uv), r->lastCos = 1;
}

/// Ends of different runs of one face and one direction within `tol` (model units) of each
/// other moved to their midpoint in (u, v) (on the periodic copy nearest the first); ends that
/// are shadows of one contour end point (within `tol` of each other in space), from
/// kBridgeMinFactor·tol up to `reach` apart on the face, joined by a segment. Rulings of two
/// contours meeting at a point leave it on different sides (each offset along its own C' × d),
/// and where they graze the face they land on, the hits part by the offset over the grazing sine (ec_turbine-A face 33 along −z: a silhouette's
/// run and the next edge's 0.03 apart in u, so the shadow's outline on the face was open).
void joinRunEnds(const BSplineSurface& S, std::vector<std::pair<Run*, int>>& runs, double tol, double reach) {
  struct End {
    Run* r;
    int dir;
    bool front;
    glm::dvec2& uv() const { return front ? r->uv.front() : r->uv.back(); }
    const glm::dvec3* contourPoint() const {
      if (front) return r->fromStart ? &r->startX : nullptr;
      return r->toEnd ? &r->endX : nullptr;
    }
  };
  std::vector<End> ends;
  for (auto& [r, dir] : runs) {
    ends.push_back({r, dir, true});
    ends.push_back({r, dir, false});
  }
  const bool cu = closedInU(S), cv = closedInV(S);
  for (size_t a = 0; a < ends.size(); ++a)
    for (size_t b = a + 1; b < ends.size(); ++b) {
      if (ends[a].r == ends[b].r || ends[a].dir != ends[b].dir) continue;
      glm::dvec2 pa = ends[a].uv(), pb = ends[b].uv();
      if (cu) pb.x += (S.u1() - S.u0()) * std::round((pa.x - pb.x) / (S.u1() - S.u0()));
      if (cv) pb.y += (S.v1() - S.v0()) * std::round((pa.y - pb.y) / (S.v1() - S.v0()));
      const glm::dvec2 wa = wrapIntoDomain(S, cu, cv, pa), wb = wrapIntoDomain(S, cu, cv, pb);
      const double gap = glm::length(S.eval(wa.x, wa.y) - S.eval(wb.x, wb.y));
      const glm::dvec3 *xa = ends[a].contourPoint(), *xb = ends[b].contourPoint();
      // (Not when either end is that point itself, the contour lying on the face: the other
      // ruling crossed the air before it landed — the teapot's spout under +z.)
      const bool onePoint = xa && xb && glm::length(*xa - *xb) <= tol &&
                            glm::length(S.eval(wa.x, wa.y) - *xa) > tol && glm::length(S.eval(wb.x, wb.y) - *xa) > tol;
      if (!(gap > 0 && (gap <= tol || (onePoint && gap > kBridgeMinFactor * tol && gap <= reach)))) continue;
      if (gap > tol) {
        // Bridged, neither end moved (an end may lie on another curve it met, a trim or a
        // silhouette), unless the bridge would cross another run.
        Run& ra = *ends[a].r;
        if (crossesOtherRun(runs, ends[a].r, ends[b].r, pa, pb)) continue;
        if (ends[a].front) ra.uv.insert(ra.uv.begin(), pb);
        else ra.uv.push_back(pb);
        continue;
      }
      const glm::dvec2 mid = 0.5 * (pa + pb);
      ends[a].uv() = mid;
      ends[b].uv() = mid + (ends[b].uv() - pb);  // back on b's own periodic copy
    }
}

/// Whether a run other than `self` begins or ends at `at` (after joinRunEnds: the same point).
bool sharedEnd(const std::vector<std::pair<Run*, int>>& runs, const Run* self, const glm::dvec2& at) {
  for (const auto& [o, dir] : runs)
    if (o != self && !o->uv.empty() && (o->uv.front() == at || o->uv.back() == at)) return true;
  return false;
}

/// A face's silhouettes, sampled densely in space, for the run ends that meet them.
class SampledSilhouettes {
 public:
  /// A silhouette near a point: the curve, the sample starting the nearest segment, distance.
  struct Near {
    int curve = -1;
    int sample = -1;
    double distance = INFINITY;
  };

  SampledSilhouettes(const BSplineSurface& S, const std::vector<UvCut>& silhouettes) : S_(S) {
    constexpr int kSamples = 512;
    for (const UvCut& c : silhouettes) {
      Sampled s{c.tag, &c.curve, {}, {}};
      const double a = c.curve.firstParam(), b = c.curve.lastParam();
      for (int k = 0; k <= kSamples; ++k) {
        s.t.push_back(a + (b - a) * k / kSamples);
        const glm::dvec2 q = c.curve.eval(s.t.back());
        s.xyz.push_back(evalWrapped(S, q.x, q.y));
      }
      sil_.push_back(std::move(s));
    }
  }

  /// The silhouette of direction `dir` nearest X within `reach` (curve −1 if none).
  Near nearest(const glm::dvec3& X, int dir, double reach) const {
    Near best;
    best.distance = reach;
    for (size_t i = 0; i < sil_.size(); ++i) {
      if (sil_[i].dir != dir) continue;
      for (size_t k = 0; k + 1 < sil_[i].xyz.size(); ++k) {
        const double d = distanceToSegment(X, sil_[i].xyz[k], sil_[i].xyz[k + 1]);
        if (d <= best.distance) best = {static_cast<int>(i), static_cast<int>(k), d};
      }
    }
    return best;
  }

  /// Whether X lies within `reach` of an end of the silhouette n found.
  bool nearItsEnd(const Near& n, const glm::dvec3& X, double reach) const {
    const Sampled& s = sil_[n.curve];
    return glm::length(s.xyz.front() - X) <= reach || glm::length(s.xyz.back() - X) <= reach;
  }

  /// The point of silhouette n nearest K (golden sections between the neighbouring samples),
  /// on the periodic copy of (u, v) nearest `ref`.
  glm::dvec2 closest(const Near& n, const glm::dvec3& K, const glm::dvec2& ref) const {
    const Sampled& sc = sil_[n.curve];
    double lo = sc.t[std::max(n.sample - 1, 0)], hi = sc.t[std::min<size_t>(n.sample + 2, sc.t.size() - 1)];
    auto dist = [&](double t) {
      const glm::dvec2 q = sc.curve->eval(t);
      return glm::length(evalWrapped(S_, q.x, q.y) - K);
    };
    for (int it = 0; it < 100 && hi - lo > 1e-15 * (1 + std::abs(hi)); ++it) {
      const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
      (dist(m1) < dist(m2) ? hi : lo) = dist(m1) < dist(m2) ? m2 : m1;
    }
    glm::dvec2 p = sc.curve->eval(0.5 * (lo + hi));
    if (closedInU(S_)) p.x += (S_.u1() - S_.u0()) * std::round((ref.x - p.x) / (S_.u1() - S_.u0()));
    if (closedInV(S_)) p.y += (S_.v1() - S_.v0()) * std::round((ref.y - p.y) / (S_.v1() - S_.v0()));
    return p;
  }

 private:
  struct Sampled {
    int dir;
    const Curve2* curve;
    std::vector<double> t;
    std::vector<glm::dvec3> xyz;
  };
  const BSplineSurface& S_;
  std::vector<Sampled> sil_;
};

/// Runs converging on a silhouette of their own face and direction (a self-shadow's trace,
/// whose rulings re-hit the face ever nearer their origin) end on it: when a run's last
/// kConvergeMinPoints + 1 points or more lie within `reach` (model units) of the silhouette,
/// they are replaced by the silhouette's point nearest the last one kept. Left alone, the
/// trace's fit ran alongside the silhouette within its tolerance and crossed it and back
/// (wrenchnut face 12 along −x: two nodes 3e-3 apart joined by tiny pieces, around which face
/// tracing went the wrong way, and the face was one region).
void endOnSilhouettes(const BSplineSurface& S, const SampledSilhouettes& sil, std::vector<std::pair<Run*, int>>& runs,
                      double reach) {
  for (auto& [r, dir] : runs)
    for (bool front : {true, false}) {
      std::vector<glm::dvec2>& uv = r->uv;
      if (uv.size() < 3) continue;
      const glm::dvec2 end = front ? uv.front() : uv.back();
      const glm::dvec3 E = evalWrapped(S, end.x, end.y);
      const SampledSilhouettes::Near at = sil.nearest(E, dir, reach);
      if (at.curve < 0) continue;
      // Drop the end's points within reach (keeping at least two), then end on the sample.
      size_t drop = 0;
      while (drop + 2 < uv.size()) {
        const glm::dvec2 q = front ? uv[drop + 1] : uv[uv.size() - 2 - drop];
        if (sil.nearest(evalWrapped(S, q.x, q.y), dir, reach).curve < 0) break;
        ++drop;
      }
      // A few points near the silhouette: a run ending on it (or on a trim where it ends: the
      // drafted part's face 13 from the side), not converging on it. Most of the run near it:
      // a shadow boundary lying along the silhouette (the teapot mug's handle under −z), kept.
      if (drop < kConvergeMinPoints || drop * kConvergeMaxShare > uv.size()) continue;
      // Nor where the silhouette itself ends (on a trim: the run ends there too, on the trim —
      // the teapot mug's handle under −z, whose traces meet its silhouettes at the bottom trim).
      if (sil.nearItsEnd(at, E, reach)) continue;
      // Nor an end another run shares (joinRunEnds met them there: moving one splits the node —
      // ec_turbine-A face 11 along −z, two runs met 3e-4 off its silhouette).
      if (sharedEnd(runs, r, end)) continue;
      const glm::dvec2 keep = front ? uv[drop] : uv[uv.size() - 1 - drop];
      const glm::dvec2 p = sil.closest(at, evalWrapped(S, keep.x, keep.y), end);
      if (crossesOtherRun(runs, r, r, keep, p)) continue;  // the new last segment crosses no run
      if (front) {
        uv.erase(uv.begin(), uv.begin() + static_cast<long>(drop));
        uv.front() = p;
      } else {
        uv.resize(uv.size() - drop);
        uv.back() = p;
      }
    }
}

/// A run whose end is a grazing first hit (|n̂·d̂| ≤ kGrazeEnd) stops where the rulings leave
/// the face tangentially, that is on its silhouette (n̂·d̂ = 0): the end is joined to the
/// nearest point of the face's silhouette of its direction within `cap` and within `tol` over
/// the sine — the hit slides along the face by the ruling's offset over the sine, so a
/// grazing trace stops short of the tangency by that much (ec_turbine-A face 19 under +z: a
/// free edge's shadow, |n̂·d̂| = 2.6e-3 at its last hit, stopped 0.02 mm short of the corner
/// where the face's silhouette ends, and the shadowed wedge was one region with the lit face).
void endGrazingOnSilhouettes(const BSplineSurface& S, const SampledSilhouettes& sil, std::vector<std::pair<Run*, int>>& runs,
                             double tol, double cap) {
  for (auto& [r, dir] : runs)
    for (bool front : {true, false}) {
      std::vector<glm::dvec2>& uv = r->uv;
      const double cosine = front ? r->firstCos : r->lastCos;
      if (uv.size() < 2 || cosine > kGrazeEnd) continue;
      const glm::dvec2 end = front ? uv.front() : uv.back();
      if (sharedEnd(runs, r, end)) continue;
      const glm::dvec3 E = evalWrapped(S, end.x, end.y);
      const SampledSilhouettes::Near at = sil.nearest(E, dir, std::min(cap, tol / std::max(cosine, 1e-300)));
      if (at.curve < 0 || at.distance <= kJoinFactor * tol) continue;  // met there already
      const glm::dvec2 p = sil.closest(at, E, end);
      if (crossesOtherRun(runs, r, r, end, p)) continue;
      if (front) uv.insert(uv.begin(), p);
      else uv.push_back(p);
    }
}

/// Σ tolerance × length over the face's edges (model units²).
double areaUncertainty(const Model& m, int face) {
  constexpr int kLengthSamples = 64;
  double u = 0;
  for (const Loop& L : m.faces[face].loops)
    for (int ci : L.coedges) {
      const Edge& e = m.edges[m.coedges[ci].edge];
      if (!e.curve || !(e.tolerance > 0)) continue;
      double len = 0;
      glm::dvec3 prev = e.curve->eval(e.t0);
      for (int k = 1; k <= kLengthSamples; ++k) {
        const glm::dvec3 p = e.curve->eval(e.t0 + (e.t1 - e.t0) * k / kLengthSamples);
        len += glm::length(p - prev);
        prev = p;
      }
      u += e.tolerance * len;
    }
  return u;
}

/// The region moved by `shift` in (u, v) (whole periods of a closed surface): every stretch's
/// curve translated (homogeneous poles: P + w·shift), the interior point too.
void shiftRegion(UvRegion& r, const glm::dvec2& shift) {
  for (UvLoop& l : r.loops)
    for (UvStretch& st : l.stretches)
      for (auto& P : st.curve.poles) {
        P.x += P.z * shift.x;
        P.y += P.z * shift.y;
      }
  r.interior += shift;
}

/// The class of a point of face f for direction d (unit), by the definition.
AccessClass classify(const Model& m, const RayCaster& rc, int f, const glm::dvec2& uv, const glm::dvec3& d, double diag) {
  const Face& face = m.faces[f];
  const glm::dvec3 n = outwardNormal(face, uv);
  const double c = glm::dot(n, d);
  if (glm::length(n) == 0 || std::abs(c) <= kFacing) return AccessClass::EdgeOn;
  if (c > 0) return AccessClass::BackFacing;
  const glm::dvec3 p = face.surface.eval(uv.x, uv.y) + (kLiftRel * diag) * n;
  auto accept = [](const RayHit& h) { return std::abs(h.cosine) >= kGraze; };
  return rc.firstHit(p, -d, 0.0, INFINITY, accept) ? AccessClass::Shadowed : AccessClass::Accessible;
}

/// The draft class of a point for direction d (unit) at sin A = sine.
DraftClass draftClass(const Face& face, const glm::dvec2& uv, const glm::dvec3& d, double sine) {
  const double c = glm::dot(outwardNormal(face, uv), d);
  if (c > kFacing) return DraftClass::Negative;
  return -c >= sine ? DraftClass::Sufficient : DraftClass::Insufficient;
}

/// Progress reporting from worker threads, serialised, with the count taken under the same
/// lock: the callback sees every stage's counts in increasing order.
class Progress {
 public:
  explicit Progress(const AccessOptions& o) : opt_(o) {}
  /// One more unit of `stage` done (`done` counts them; guarded by this object's lock).
  void step(const std::string& stage, int& done, int total) {
    std::lock_guard<std::mutex> lock(mu_);
    ++done;
    if (opt_.progress) opt_.progress(stage, done, total);
  }

 private:
  const AccessOptions& opt_;
  std::mutex mu_;
};

/// Every face's cuts for every direction: its own silhouettes and the traces that land on it.
std::vector<std::vector<UvCut>> gatherCuts(const Model& model, const RayCaster& rc, const std::vector<glm::dvec3>& dirs,
                                           const std::vector<const LightContours*>& contours, const AccessOptions& opt,
                                           Progress& progress, AccessResult& out) {
  const int nf = static_cast<int>(model.faces.size());
  const double diag = out.diagonal;
  std::vector<std::vector<UvCut>> cuts(nf);
  // Interior silhouettes of d cut their own faces: the solver's maximal curves (the contours'
  // copies are split at cusps, and their small pieces near the cusps dropped, which left gaps).
  for (size_t k = 0; k < dirs.size(); ++k)
    for (int f = 0; f < nf && f < static_cast<int>(contours[k]->interior.faces.size()); ++f)
      for (const SilhouetteCurve& c : contours[k]->interior.faces[f].curves) {
        cuts[f].push_back({c.uv, static_cast<int>(k)});
        ++out.stats.silhouettes;
      }
  // Draft analysis: the isoclines |n̂·d̂| = sin A cut their faces too.
  if (opt.draftAngleDeg > 0)
    for (size_t k = 0; k < dirs.size(); ++k) {
      ModelSilhouetteOptions mo;
      mo.face.tol = opt.tolRel;
      mo.face.timeBudgetMs = opt.faceTimeBudgetMs;
      mo.face.isoclineSine = std::sin(opt.draftAngleDeg * M_PI / 180);
      mo.threads = opt.threads;
      mo.cancel = opt.cancel;
      const ModelSilhouettes iso = modelSilhouettes(model, Light::directional(dirs[k]), mo);
      for (int f = 0; f < nf; ++f) {
        for (const SilhouetteCurve& c : iso.faces[f].curves) {
          cuts[f].push_back({c.uv, static_cast<int>(k)});
          ++out.stats.isoclines;
        }
        if (!iso.faces[f].finished)
          out.problems.push_back("face " + std::to_string(model.faces[f].sourceIndex + 1) + ": isoclines not finished (" +
                                 iso.faces[f].message + ")");
      }
    }
  // Shadow boundaries: every contour's rulings traced, contours in parallel.
  struct Job {
    size_t dir;
    const Contour* c;
  };
  std::vector<Job> jobs;
  for (size_t k = 0; k < dirs.size(); ++k)
    for (const Contour& c : contours[k]->contours) jobs.push_back({k, &c});
  std::vector<std::vector<Run>> runs(jobs.size());
  std::vector<long> rays(jobs.size(), 0);
  int done = 0;  // guarded by progress
  const int total = static_cast<int>(jobs.size());
  parallelFor(
      total, opt.threads,
      [&](int j) {
        ContourTracer tr(model, rc, *jobs[j].c, dirs[jobs[j].dir], diag, opt.tolRel);
        runs[j] = tr.trace();
        rays[j] = tr.rays;
        progress.step("tracing shadow boundaries", done, total);
      },
      opt.cancel);
  // In job order (deterministic whatever the thread count): the runs' ends joined, then fitted.
  const double polyTol = std::max(opt.tolRel, kPolylineRel) * diag, fitTol = kFitFraction * polyTol;
  std::vector<std::vector<std::pair<Run*, int>>> byFace(nf);
  for (size_t j = 0; j < jobs.size(); ++j) {
    out.stats.raysTraced += rays[j];
    for (Run& r : runs[j]) byFace[r.face].push_back({&r, static_cast<int>(jobs[j].dir)});
  }
  for (int f = 0; f < nf; ++f) {
    applyExtensions(byFace[f]);
    joinRunEnds(model.faces[f].surface, byFace[f], kJoinFactor * polyTol, kContourEndReachRel * diag);
    const SampledSilhouettes sil(model.faces[f].surface, cuts[f]);
    endOnSilhouettes(model.faces[f].surface, sil, byFace[f], kConvergeFactor * polyTol);
    endGrazingOnSilhouettes(model.faces[f].surface, sil, byFace[f], polyTol, kContourEndReachRel * diag);
    for (const auto& [r, dir] : byFace[f]) {
      cuts[f].push_back({fitRun(model.faces[f].surface, r->uv, fitTol, polyTol), dir});
      ++out.stats.traces;
    }
  }
  out.stats.contours += static_cast<long>(jobs.size());
  return cuts;
}

/// Split every face by its cuts and classify its regions for every direction.
void splitAndClassify(const Model& model, const RayCaster& rc, const std::vector<glm::dvec3>& dirs,
                      const std::vector<std::vector<UvCut>>& cuts, const std::vector<std::vector<glm::dvec4>>& junctions,
                      const AccessOptions& opt, Progress& progress, AccessResult& out) {
  const int nf = static_cast<int>(model.faces.size());
  std::vector<UvRegions> split(nf);
  std::vector<std::vector<AccessPiece>> pieces(nf);
  UvRegionOptions ro;
  ro.tol = opt.tolRel * out.diagonal;
  int done = 0;  // guarded by progress
  std::atomic<long> classified{0};
  double splitMs = 0, classifyMs = 0;
  std::mutex timeMu;
  parallelFor(
      nf,
      opt.threads,
      [&](int f) {
        const auto t0 = std::chrono::steady_clock::now();
        UvRegionOptions fo = ro;
        fo.junctions = junctions[f];
        split[f] = splitFaceUv(model, f, cuts[f], fo);
        const double s = msSince(t0);
        const auto t1 = std::chrono::steady_clock::now();
        const BSplineSurface& S = model.faces[f].surface;
        const bool cu = closedInU(S), cv = closedInV(S);
        for (const UvRegion& r : split[f].regions) {
          AccessPiece p;
          p.face = f;
          p.region = r;
          // A region next to a periodic seam may lie a period off the domain (unwrapped): moved
          // back by whole periods, loops and all (the writer needs pcurves on the surface's range).
          const glm::dvec2 at = wrapIntoDomain(S, cu, cv, r.interior);
          if (at != r.interior) shiftRegion(p.region, at - r.interior);
          p.point = S.eval(at.x, at.y);
          for (const glm::dvec3& d : dirs) {
            p.classes.push_back(classify(model, rc, f, at, d, out.diagonal));
            ++classified;
            if (opt.draftAngleDeg > 0) p.draft.push_back(draftClass(model.faces[f], at, d, std::sin(opt.draftAngleDeg * M_PI / 180)));
          }
          pieces[f].push_back(std::move(p));
        }
        {
          std::lock_guard<std::mutex> lock(timeMu);
          splitMs += s;
          classifyMs += msSince(t1);
        }
        progress.step("splitting faces", done, nf);
      },
      opt.cancel);
  out.stats.splitMs = splitMs;
  out.stats.classifyMs = classifyMs;
  out.stats.raysClassified = classified;
  for (int f = 0; f < nf; ++f) {
    out.faceAreas[f] = split[f].faceArea;
    // The pieces must cover their face (Σ areas within kPiecesSumRel); what else the
    // arrangement notes is a warning.
    double sum = 0;
    for (const UvRegion& r : split[f].regions) sum += r.area;
    const std::string name = "face " + std::to_string(model.faces[f].sourceIndex + 1) + ": ";
    if (std::abs(sum - split[f].faceArea) > kPiecesSumRel * std::abs(split[f].faceArea))
      out.problems.push_back(name + "the pieces' areas sum to " + std::to_string(sum) + ", the face's is " +
                             std::to_string(split[f].faceArea));
    for (const std::string& p : split[f].problems) out.warnings.push_back(name + p);
    out.stats.cutsDangling += split[f].cutsDangling;
    (pieces[f].size() > 1 ? out.stats.facesSplit : out.stats.facesWhole)++;
    for (AccessPiece& p : pieces[f]) out.pieces.push_back(std::move(p));
  }
  out.stats.pieces = static_cast<int>(out.pieces.size());
}

}  // namespace

const char* toString(AccessClass c) {
  switch (c) {
    case AccessClass::Accessible: return "accessible";
    case AccessClass::Shadowed: return "shadowed";
    case AccessClass::BackFacing: return "back_facing";
    case AccessClass::EdgeOn: return "edge_on";
  }
  return "?";
}

const char* toString(DraftClass c) {
  switch (c) {
    case DraftClass::Sufficient: return "draft_ok";
    case DraftClass::Insufficient: return "draft_insufficient";
    case DraftClass::Negative: return "draft_negative";
  }
  return "?";
}

const char* toString(MouldClass c) {
  switch (c) {
    case MouldClass::Direction1: return "direction1";
    case MouldClass::Direction2: return "direction2";
    case MouldClass::Both: return "both";
    case MouldClass::Undercut: return "undercut";
    case MouldClass::ZeroDraft: return "zero_draft";
  }
  return "?";
}

MouldClass mouldClass(const AccessPiece& p, size_t k) {
  const AccessClass a = p.classes[k], b = p.classes[k + 1];
  const bool ra = a == AccessClass::Accessible, rb = b == AccessClass::Accessible;
  if (ra && rb) return MouldClass::Both;
  if (ra) return MouldClass::Direction1;
  if (rb) return MouldClass::Direction2;
  if (a == AccessClass::EdgeOn && b == AccessClass::EdgeOn) return MouldClass::ZeroDraft;
  return MouldClass::Undercut;
}

AccessResult accessibility(const Model& model, const std::vector<glm::dvec3>& directions,
                           const std::vector<const LightContours*>& contours, const AccessOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  AccessResult out;
  out.diagonal = model.box.diagonal();
  const int nf = static_cast<int>(model.faces.size());
  out.faceAreas.assign(nf, 0.0);
  out.faceAreaUncertainty.assign(nf, 0.0);
  std::vector<glm::dvec3> dirs;
  for (const glm::dvec3& d : directions) dirs.push_back(glm::normalize(d));
  out.stats.directions = static_cast<int>(dirs.size());
  Progress progress(opt);

  // The directions' own data: parting-line candidates, unfinished faces.
  for (size_t k = 0; k < dirs.size(); ++k) {
    AccessDirection ad;
    ad.d = dirs[k];
    for (const Contour& c : contours[k]->contours)
      if (c.kind != ContourKind::Boundary) ad.partingCandidates.push_back(c.xyz);
    ad.unfinishedFaces = contours[k]->interior.unfinishedFaces;
    ad.problems = contours[k]->problems;
    if (ad.unfinishedFaces > 0) out.status = AccessResult::Status::Partial;
    out.directions.push_back(std::move(ad));
  }
  for (int f = 0; f < nf; ++f) out.faceAreaUncertainty[f] = areaUncertainty(model, f);

  // Trace the shadow boundaries, then split and classify.
  const RayCaster rc(model);
  auto t1 = std::chrono::steady_clock::now();
  const std::vector<std::vector<UvCut>> cuts = gatherCuts(model, rc, dirs, contours, opt, progress, out);
  out.stats.traceMs = msSince(t1);
  if (stopRequested(opt.cancel)) {
    out.status = AccessResult::Status::Cancelled;
    return out;
  }
  // The solver's boxes around singular points of every direction's silhouettes: where they
  // cross (UvRegionOptions::junctions).
  std::vector<std::vector<glm::dvec4>> junctions(nf);
  for (size_t k = 0; k < dirs.size(); ++k)
    for (int f = 0; f < nf && f < static_cast<int>(contours[k]->interior.faces.size()); ++f)
      for (const glm::dvec4& b : contours[k]->interior.faces[f].singularBoxes) junctions[f].push_back(b);
  splitAndClassify(model, rc, dirs, cuts, junctions, opt, progress, out);
  if (opt.keepCuts) out.cuts = cuts;
  if (stopRequested(opt.cancel)) out.status = AccessResult::Status::Cancelled;
  if (!out.problems.empty() && out.status == AccessResult::Status::Ok) out.status = AccessResult::Status::Partial;
  out.stats.totalMs = msSince(t0);
  return out;
}

AccessResult accessibility(const Model& model, const std::vector<glm::dvec3>& directions, const AccessOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<LightContours> lc;
  for (size_t k = 0; k < directions.size(); ++k) {
    // Stopped: no further direction's contours (their edge contours take no token).
    if (stopRequested(opt.cancel)) {
      AccessResult r;
      r.status = AccessResult::Status::Cancelled;
      r.stats.contoursMs = r.stats.totalMs = msSince(t0);
      return r;
    }
    ContourOptions co;
    co.interior.face.tol = opt.tolRel;
    co.interior.face.timeBudgetMs = opt.faceTimeBudgetMs;
    co.interior.threads = opt.threads;
    co.interior.cancel = opt.cancel;
    if (opt.progress)
      co.interior.progress = [&opt, k](int done, int total) { opt.progress("contours direction " + std::to_string(k + 1), done, total); };
    lc.push_back(modelContours(model, Light::directional(glm::normalize(directions[k])), co));
  }
  std::vector<const LightContours*> ptrs;
  for (const LightContours& c : lc) ptrs.push_back(&c);
  const double contoursMs = msSince(t0);
  AccessResult r = accessibility(model, directions, ptrs, opt);
  r.stats.contoursMs = contoursMs;
  r.stats.totalMs += contoursMs;
  return r;
}

}  // namespace sv
