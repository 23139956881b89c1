/// \file surface_box.cpp
#include "shadowvol/surface_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "shadowvol/bezier_extraction.h"

namespace sv {
namespace {

/// Leaves (patches split off) at most per side of the box.
constexpr int kMaxBoxLeaves = 4096;
/// faceBox brackets the uv range of pcurves of at most this many knot spans (on their edge's
/// range); longer ones (fitted pcurves, whose poles hug them) are bounded by those poles.
constexpr int kBracketedSpans = 16;

using Patch = BezierPatch<glm::dvec4>;

// The least of sign · x_k over the poles of P (a bound of the patch from below, weights > 0).
double lowerBound(const Patch& P, int k, double sign) {
  double lo = std::numeric_limits<double>::infinity();
  for (const glm::dvec4& c : P.c) lo = std::min(lo, sign * c[k] / c.w);
  return lo;
}

// The least of sign · x_k at the corners of P (points of the surface).
double cornerValue(const Patch& P, int k, double sign) {
  const glm::dvec4 c[4] = {P.at(0, 0), P.at(P.du, 0), P.at(0, P.dv), P.at(P.du, P.dv)};
  double v = std::numeric_limits<double>::infinity();
  for (const glm::dvec4& x : c) v = std::min(v, sign * x[k] / x.w);
  return v;
}

// True when x_k varies more between neighbouring poles along u than along v.
bool variesMoreAlongU(const Patch& P, int k) {
  double du = 0, dv = 0;
  for (int i = 0; i <= P.du; ++i)
    for (int j = 0; j <= P.dv; ++j) {
      const double x = P.at(i, j)[k] / P.at(i, j).w;
      if (i < P.du) du = std::max(du, std::abs(P.at(i + 1, j)[k] / P.at(i + 1, j).w - x));
      if (j < P.dv) dv = std::max(dv, std::abs(P.at(i, j + 1)[k] / P.at(i, j + 1).w - x));
    }
  return du >= dv;
}

// A lower bound of sign · x_k over the patches, within `tolerance` of the least value.
double extreme(const std::vector<Patch>& patches, int k, double sign, double tolerance) {
  struct Item {
    Patch patch;
    double bound;
  };
  std::vector<Item> open;
  double best = std::numeric_limits<double>::infinity(), result = best;
  for (const Patch& P : patches) {
    best = std::min(best, cornerValue(P, k, sign));
    open.push_back({P, lowerBound(P, k, sign)});
  }
  int leaves = 0;
  while (!open.empty()) {
    Item it = std::move(open.back());
    open.pop_back();
    if (it.bound >= best - tolerance || leaves >= kMaxBoxLeaves) {
      result = std::min(result, it.bound);
      continue;
    }
    ++leaves;
    auto halves = variesMoreAlongU(it.patch, k) ? splitU(it.patch, 0.5) : splitV(it.patch, 0.5);
    for (Patch* h : {&halves.first, &halves.second}) {
      best = std::min(best, cornerValue(*h, k, sign));
      const double b = lowerBound(*h, k, sign);
      open.push_back({std::move(*h), b});
    }
  }
  return result;
}

// A lower bound of sign · x_k over the curve c, within `tolerance` of its least value: the same
// branch and bound over its Bézier segments (homogeneous poles), split at their middle by de
// Casteljau.
double curveExtreme(const Curve2& c, int k, double sign, double tolerance) {
  using Poles = std::vector<glm::dvec3>;
  auto value = [&](const glm::dvec3& h) { return sign * h[k] / h.z; };
  auto bound = [&](const Poles& P) {
    double lo = std::numeric_limits<double>::infinity();
    for (const glm::dvec3& h : P) lo = std::min(lo, value(h));
    return lo;
  };
  std::vector<std::pair<Poles, double>> open;
  double best = std::numeric_limits<double>::infinity(), result = best;
  for (const Curve2& s : bezierSegments(c)) {
    best = std::min({best, value(s.poles.front()), value(s.poles.back())});
    open.emplace_back(s.poles, bound(s.poles));
  }
  int leaves = 0;
  while (!open.empty()) {
    auto [P, b] = std::move(open.back());
    open.pop_back();
    if (b >= best - tolerance || leaves >= kMaxBoxLeaves) {
      result = std::min(result, b);
      continue;
    }
    ++leaves;
    const size_t n = P.size();
    Poles L(n), R(n);
    for (size_t r = 0; r < n; ++r) {
      L[r] = P[0];
      R[n - 1 - r] = P[n - 1 - r];
      for (size_t i = 0; i + 1 < n - r; ++i) P[i] = 0.5 * (P[i] + P[i + 1]);
    }
    best = std::min(best, value(R.front()));
    const double bl = bound(L), br = bound(R);
    open.emplace_back(std::move(L), bl);
    open.emplace_back(std::move(R), br);
  }
  return result;
}

// The index i of the knot span [knots[i], knots[i+1]) of c holding t (i in [degree, n − 1]).
int spanIndex(const Curve2& c, double t) {
  const int n = c.poleCount();
  const auto it = std::upper_bound(c.knots.begin() + c.degree + 1, c.knots.begin() + n, t);
  return static_cast<int>(it - c.knots.begin()) - 1;
}

// Non-empty knot spans of c meeting [a, b].
int spanCount(const Curve2& c, double a, double b) {
  int count = 0;
  for (int i = spanIndex(c, a); i < c.poleCount() && c.knots[i] < b; ++i) count += c.knots[i + 1] > c.knots[i] ? 1 : 0;
  return count;
}

// The part of P over [u0, u1] × [v0, v1] (P overlaps it), by de Casteljau splits.
Patch clipped(Patch P, double u0, double u1, double v0, double v1) {
  if (u0 > P.u0) P = splitU(P, (u0 - P.u0) / (P.u1 - P.u0)).second;
  if (u1 < P.u1) P = splitU(P, (u1 - P.u0) / (P.u1 - P.u0)).first;
  if (v0 > P.v0) P = splitV(P, (v0 - P.v0) / (P.v1 - P.v0)).second;
  if (v1 < P.v1) P = splitV(P, (v1 - P.v0) / (P.v1 - P.v0)).first;
  return P;
}

}  // namespace

Box surfaceBox(const BSplineSurface& s, double u0, double u1, double v0, double v1, double tolerance) {
  u0 = std::max(u0, s.u0()), u1 = std::min(u1, s.u1());
  v0 = std::max(v0, s.v0()), v1 = std::min(v1, s.v1());
  if (!(u0 < u1)) u0 = s.u0(), u1 = s.u1();
  if (!(v0 < v1)) v0 = s.v0(), v1 = s.v1();
  const PatchGrid<glm::dvec4> grid = bezierPatches(s);
  std::vector<Patch> patches;
  for (const Patch& P : grid.patches)
    if (P.u1 > u0 && P.u0 < u1 && P.v1 > v0 && P.v0 < v1) patches.push_back(clipped(P, u0, u1, v0, v1));
  Box box;
  if (patches.empty()) return box;
  for (int k = 0; k < 3; ++k) {
    box.lo[k] = extreme(patches, k, 1.0, tolerance);
    box.hi[k] = -extreme(patches, k, -1.0, tolerance);
  }
  return box;
}

Box faceBox(const Model& m, int face, double relative) {
  const Face& f = m.faces[face];
  const double tolerance = relative * f.surface.poleBox().diagonal();
  // The uv box of the trims: each pcurve on its edge's range, bracketed like the surface.
  const double uvTolerance = relative * std::hypot(f.surface.u1() - f.surface.u0(), f.surface.v1() - f.surface.v0());
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const Loop& loop : f.loops)
    for (int c : loop.coedges) {
      const CoEdge& ce = m.coedges[c];
      const Edge& e = m.edges[ce.edge];
      const Curve2& p = ce.pcurve;
      const double a = std::max(e.t0, p.firstParam()), b = std::min(e.t1, p.lastParam());
      if (spanCount(p, a, b) > kBracketedSpans) {
        // Many spans (a fitted pcurve): the poles of the spans over [a, b] hug the curve.
        const int first = std::max(0, spanIndex(p, a) - p.degree), last = spanIndex(p, b);
        for (int i = first; i <= last; ++i)
          for (int k = 0; k < 2; ++k) {
            const double x = p.poles[i][k] / p.poles[i].z;
            lo[k] = std::min(lo[k], x), hi[k] = std::max(hi[k], x);
          }
        continue;
      }
      const Curve2 q = a < b && (a > p.firstParam() || b < p.lastParam()) ? restrictCurve(p, a, b) : p;
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], curveExtreme(q, k, 1.0, uvTolerance));
        hi[k] = std::max(hi[k], -curveExtreme(q, k, -1.0, uvTolerance));
      }
    }
  return surfaceBox(f.surface, lo[0], hi[0], lo[1], hi[1], tolerance);
}

}  // namespace sv
