#include "shadowvol/casting.h"

#include "shadowvol/tolerances.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "shadowvol/bernstein_roots.h"

namespace sv {

using namespace tol::casting;  // tolerances.h

namespace {
/// Samples along the contour bounding its distance to a point light from below.
constexpr int kDistanceSamples = 512;
/// Clipping: samples checking that the contour lies in the box (margin relative to the box's
/// diagonal), and the parameter tolerance of the interval ends (relative to a segment).
constexpr int kInsideSamples = 256;

/// The ruling direction at p: V (directional) or p − l (point).
glm::dvec3 rulingAt(const Light& light, const glm::dvec3& p) {
  return light.kind == Light::Kind::Directional ? light.v : p - light.v;
}

/// A surface of degree 1 in v over the contour's knots and weights, its row v = 0 the contour
/// and its row v = 1 left for the caller (the rulings' far ends).
BSplineSurface ruledOn(const Curve3& c) {
  BSplineSurface s;
  s.degreeU = c.degree;
  s.degreeV = 1;
  s.knotsU = c.knots;
  s.knotsV = {0, 0, 1, 1};
  s.nu = c.poleCount();
  s.nv = 2;
  s.rational = c.rational;
  s.poles.resize(static_cast<size_t>(s.nu) * 2);
  for (int i = 0; i < s.nu; ++i) s.hpole(i, 0) = c.poles[i];
  return s;
}

/// The box face a ruling from p along d leaves through: axis and plane coordinate.
void exitFace(const Box& b, const glm::dvec3& p, const glm::dvec3& d, int& axis, double& plane) {
  double best = INFINITY;
  axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    const double bi = d[i] > 0 ? b.hi[i] : b.lo[i];
    const double s = (bi - p[i]) / d[i];
    if (s < best) best = s, axis = i, plane = bi;
  }
}
}  // namespace

double castLength(const Box& b) {
  const double d = b.diagonal();
  const glm::dvec3 e = (b.hi - b.lo) + glm::dvec3(2 * d);
  return glm::length(e);
}

CastResult castContour(const Curve3& c, const Light& light, double length) {
  CastResult r;
  r.surface = ruledOn(c);
  BSplineSurface& s = r.surface;
  if (light.kind == Light::Kind::Directional) {
    const double lv = glm::length(light.v);
    if (!(lv > 0) || !std::isfinite(lv)) {
      r.message = "zero-length or non-finite light direction";
      return r;
    }
    const glm::dvec3 step = light.v / lv * length;
    for (int i = 0; i < s.nu; ++i) {
      const glm::dvec4 P = c.poles[i];
      s.hpole(i, 1) = glm::dvec4(glm::dvec3(P) + P.w * step, P.w);
    }
  } else {
    const glm::dvec3 l = light.v;
    // min |C − l|: at most the sampled minimum; at least the distance to the pole box, which
    // contains the curve. Where the light is inside that box the sampled minimum, halved,
    // stands in (the rulings are then longer than needed, never shorter than ~length).
    double sampled = INFINITY;
    for (int k = 0; k <= kDistanceSamples; ++k) {
      const double t = c.firstParam() + (c.lastParam() - c.firstParam()) * k / kDistanceSamples;
      sampled = std::min(sampled, glm::length(c.eval(t) - l));
    }
    Box pb;
    for (int i = 0; i < c.poleCount(); ++i) pb.add(c.pole(i));
    const glm::dvec3 q = glm::clamp(l, pb.lo, pb.hi);
    const double boxDist = glm::length(q - l);
    const double dmin = boxDist > 0 ? boxDist : 0.5 * sampled;
    if (!(dmin > kLightOnContourRel * length)) {
      r.message = "the point light lies on the contour";
      return r;
    }
    const double S = length / dmin;
    for (int i = 0; i < s.nu; ++i) {
      const glm::dvec4 P = c.poles[i];
      s.hpole(i, 1) = glm::dvec4((1 + S) * glm::dvec3(P) - S * P.w * l, P.w);
    }
  }
  r.ok = s.isValid();
  if (!r.ok) r.message = "the cast surface is not a valid B-spline (non-finite poles)";
  return r;
}

namespace {
/// Why the contour cannot be cast clipped: it leaves the clip box or passes through the point
/// light (sampled, within kClipMarginRel of the box's diagonal); empty when it can.
std::string clipProblem(const Curve3& c, const Light& light, const Box& clip) {
  const double margin = kClipMarginRel * clip.diagonal();
  for (int k = 0; k <= kInsideSamples; ++k) {
    const glm::dvec3 p = c.eval(c.firstParam() + (c.lastParam() - c.firstParam()) * k / kInsideSamples);
    if (!clip.contains(p, margin)) return "the contour leaves the clip box";
    if (light.kind == Light::Kind::Point && glm::length(p - light.v) <= margin) return "the point light lies on the contour";
  }
  return {};
}

/// Appends to `at` the sign changes in [a, b] of the Bernstein polynomial f, its coefficients'
/// rounding bounded by 64 ε times their largest magnitude.
void clipRoots(const std::vector<double>& f, double a, double b, std::vector<double>& at) {
  Bernstein1 B;
  B.c = f;
  B.err.assign(f.size(), 0.0);
  double mag = 0;
  for (double v : f) mag = std::max(mag, std::abs(v));
  for (double& e : B.err) e = kClipRoundingUlps * tol::kMachineEpsilon * mag;
  B.a = a;
  B.b = b;
  for (double r : signChangeRoots(B, kClipRootTolRel)) at.push_back(r);
}

/// The cuts of one Bézier segment of the contour, as parameters of the contour: for a point
/// light where a ruling's axis component changes sign (X_i − l_i W), and where the exit
/// distances through two sides of the clip box are equal.
void segmentCuts(const Curve3& seg, const Light& light, const Box& clip, std::vector<double>& cuts) {
  const bool point = light.kind == Light::Kind::Point;
  const glm::dvec3 l = light.v;
  const int q = seg.degree;
  const double ta = seg.firstParam(), tb = seg.lastParam();
  std::vector<double> W(q + 1), X[3];
  for (int i = 0; i < 3; ++i) X[i].resize(q + 1);
  for (int k = 0; k <= q; ++k) {
    W[k] = seg.poles[k].w;
    for (int i = 0; i < 3; ++i) X[i][k] = seg.poles[k][i];
  }
  // Point light: where a ruling's axis component changes sign (X_i − l_i W).
  std::vector<double> local{0.0, 1.0};
  if (point)
    for (int i = 0; i < 3; ++i) {
      std::vector<double> h(q + 1);
      for (int k = 0; k <= q; ++k) h[k] = X[i][k] - l[i] * W[k];
      clipRoots(h, 0.0, 1.0, local);
    }
  std::sort(local.begin(), local.end());
  std::vector<double> equal;  // where two faces' exit distances are equal
  for (size_t m = 0; m + 1 < local.size(); ++m) {
    const double s0 = local[m], s1 = local[m + 1];
    if (!(s1 > s0)) continue;
    const glm::dvec3 pm = seg.eval(ta + (tb - ta) * 0.5 * (s0 + s1));
    const glm::dvec3 dm = rulingAt(light, pm);
    double b[3];
    for (int i = 0; i < 3; ++i) b[i] = dm[i] > 0 ? clip.hi[i] : clip.lo[i];
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        if (!point && (light.v[i] == 0 || light.v[j] == 0)) continue;
        std::vector<double> g;
        if (!point) {
          g.resize(q + 1);
          for (int k = 0; k <= q; ++k)
            g[k] = (b[i] * W[k] - X[i][k]) * light.v[j] - (b[j] * W[k] - X[j][k]) * light.v[i];
        } else {
          std::vector<double> A(q + 1), B(q + 1), C(q + 1), D(q + 1);
          for (int k = 0; k <= q; ++k) {
            A[k] = b[i] * W[k] - X[i][k];
            B[k] = X[j][k] - l[j] * W[k];
            C[k] = b[j] * W[k] - X[j][k];
            D[k] = X[i][k] - l[i] * W[k];
          }
          const std::vector<double> AB = bernsteinProduct(A, B), CD = bernsteinProduct(C, D);
          g.resize(AB.size());
          for (size_t k = 0; k < g.size(); ++k) g[k] = AB[k] - CD[k];
        }
        // Restricted to [s0, s1] through the segment's parameter (roots outside are dropped).
        std::vector<double> rs;
        clipRoots(g, 0.0, 1.0, rs);
        for (double r : rs)
          if (r > s0 && r < s1) equal.push_back(r);
      }
  }
  for (double s : local) cuts.push_back(ta + (tb - ta) * s);
  for (double s : equal) cuts.push_back(ta + (tb - ta) * s);
}

/// The shadow surface of one stretch of the contour, its far row the stretch's exact image on
/// the plane of the box side (axis i, coordinate b) its rulings leave through. False (r.message
/// says why) when the rulings' far ends lie on both sides of the light: no surface for the box.
bool castStretch(const Curve3& piece, const Light& light, int i, double b, CastResult& r) {
  const bool point = light.kind == Light::Kind::Point;
  const glm::dvec3 l = light.v;
  r.surface = ruledOn(piece);
  BSplineSurface& s = r.surface;
  bool positive = true, negative = true;
  std::vector<glm::dvec4> far(s.nu);
  for (int n = 0; n < s.nu; ++n) {
    const glm::dvec4 P = piece.poles[n];
    const glm::dvec3 X(P);
    if (!point) {
      far[n] = glm::dvec4(X + (b * P.w - X[i]) / light.v[i] * light.v, P.w);
    } else {
      far[n] = glm::dvec4((b - l[i]) * X + (X[i] - b * P.w) * l, X[i] - l[i] * P.w);
    }
    positive = positive && far[n].w > 0;
    negative = negative && far[n].w < 0;
  }
  if (!positive && !negative) {
    r.message = "a ruling's far end changes sides of the light (clip box too close to it)";
    return false;
  }
  for (int n = 0; n < s.nu; ++n) {
    s.hpole(n, 1) = negative ? -far[n] : far[n];
  }
  s.rational = piece.rational || point;
  r.ok = s.isValid();
  if (!r.ok) r.message = "the clipped surface is not a valid B-spline (non-finite poles)";
  return true;
}
}  // namespace

std::vector<CastResult> castContourClipped(const Curve3& c, const Light& light, const Box& clip) {
  std::vector<CastResult> out;
  auto fail = [&](const std::string& why) {
    CastResult r;
    r.message = why;
    return std::vector<CastResult>{r};
  };
  const std::string problem = clipProblem(c, light, clip);
  if (!problem.empty()) return fail(problem);
  // Interval ends, per Bézier segment.
  std::vector<double> cuts{c.firstParam(), c.lastParam()};
  for (const Curve3& seg : bezierSegments(c)) segmentCuts(seg, light, clip, cuts);
  std::sort(cuts.begin(), cuts.end());
  const double span = c.lastParam() - c.firstParam();
  std::vector<double> ends{cuts.front()};
  for (double t : cuts)
    if (t - ends.back() > kClipMergeRel * span) ends.push_back(t);
  ends.back() = c.lastParam();
  // One surface per interval: the exit face at its middle decides the plane.
  for (size_t k = 0; k + 1 < ends.size(); ++k) {
    const Curve3 piece = restrictCurve(c, ends[k], ends[k + 1]);
    const glm::dvec3 pm = c.eval(0.5 * (ends[k] + ends[k + 1]));
    int i = -1;
    double b = 0;
    exitFace(clip, pm, rulingAt(light, pm), i, b);
    if (i < 0) return fail("zero-length ruling direction");
    CastResult r;
    if (!castStretch(piece, light, i, b, r)) return fail(r.message);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace sv
