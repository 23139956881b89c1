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

// A lower bound of sign · x_k over the curve c, within `tolerance` of its least value (the
// same branch and bound over its Bézier segments, split at their middle).
double curveExtreme(const Curve2& c, int k, double sign, double tolerance) {
  auto value = [&](const glm::dvec3& h) { return sign * h[k] / h.z; };
  auto bound = [&](const Curve2& s) {
    double lo = std::numeric_limits<double>::infinity();
    for (const glm::dvec3& h : s.poles) lo = std::min(lo, value(h));
    return lo;
  };
  std::vector<std::pair<Curve2, double>> open;
  double best = std::numeric_limits<double>::infinity(), result = best;
  for (Curve2& s : bezierSegments(c)) {
    best = std::min({best, value(s.poles.front()), value(s.poles.back())});
    const double b = bound(s);
    open.emplace_back(std::move(s), b);
  }
  int leaves = 0;
  while (!open.empty()) {
    auto [s, b] = std::move(open.back());
    open.pop_back();
    if (b >= best - tolerance || leaves >= kMaxBoxLeaves) {
      result = std::min(result, b);
      continue;
    }
    ++leaves;
    auto halves = splitCurve(s, 0.5 * (s.firstParam() + s.lastParam()));
    for (Curve2* h : {&halves.first, &halves.second}) {
      best = std::min(best, value(h->poles.back()));
      const double hb = bound(*h);
      open.emplace_back(std::move(*h), hb);
    }
  }
  return result;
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
      Curve2 p = ce.pcurve;
      const double a = std::max(e.t0, p.firstParam()), b = std::min(e.t1, p.lastParam());
      if (a < b && (a > p.firstParam() || b < p.lastParam())) p = restrictCurve(p, a, b);
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], curveExtreme(p, k, 1.0, uvTolerance));
        hi[k] = std::max(hi[k], -curveExtreme(p, k, -1.0, uvTolerance));
      }
    }
  return surfaceBox(f.surface, lo[0], hi[0], lo[1], hi[1], tolerance);
}

}  // namespace sv
