#include "shadowvol/silhouette.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <tuple>
#include <stdexcept>

#include "shadowvol/bezier_extraction.h"
#include "shadowvol/curve_fit.h"
#include "shadowvol/knots.h"
#include "shadowvol/local_frame.h"
#include "shadowvol/trim.h"
#include "shadowvol/validation.h"
#include "shadowvol/zero_set.h"

namespace sv {

using namespace tol::silhouette;  // the solver's tolerances (tolerances.h)

namespace {

constexpr int kProjectMaxIter = 30;
/// Bisections locating a trim crossing along a chain.
constexpr int kTrimBisections = 60;
/// Newton steps placing a trim crossing exactly on its pcurve, and how far (relative to the
/// domain extent) it may move from the polygon's estimate.
constexpr int kCrossingNewton = 30;
constexpr int kFitMaxRounds = 40;
/// Check points per data interval when measuring a fitted curve.
constexpr int kChecksPerInterval = 1;
/// Entries per datum of the table that maps a previous fit's parameter to its arc length.
constexpr int kArcTablePerDatum = 4;
/// Upper bound on knot spans of one fitted curve (a work bound).
constexpr int kMaxFitSpans = 1 << 12;

double periodU(const BSplineSurface& s) { return s.u1() - s.u0(); }
double periodV(const BSplineSurface& s) { return s.v1() - s.v0(); }

struct Ctx {
  const BSplineSurface& s;
  const Light& light;
  bool closedU, closedV;
  double du, dv;  // domain extents
  /// Isoclines (SilhouetteOptions::isoclineSine = s > 0): s²|V|², the field being
  /// G = (V·n)² − s²|V|²(n·n) instead of V·n.
  double iso2 = 0;
  double sine = 0;
};

glm::dvec2 wrapUV(const Ctx& c, glm::dvec2 uv) {
  if (c.closedU && (uv.x < c.s.u0() || uv.x > c.s.u1())) uv.x = c.s.u0() + std::fmod(std::fmod(uv.x - c.s.u0(), c.du) + c.du, c.du);
  if (c.closedV && (uv.y < c.s.v0() || uv.y > c.s.v1())) uv.y = c.s.v0() + std::fmod(std::fmod(uv.y - c.s.v0(), c.dv) + c.dv, c.dv);
  return uv;
}

/// f = V·n (Eq. 2) or (S − l)·n (Eq. 4) and its gradient from the surface's derivatives.
/// ∂n/∂u = Suu × Sv + Su × Suv, ∂n/∂v = Suv × Sv + Su × Svv; for the point light the extra
/// term Su·n vanishes.
glm::dvec3 fieldAndGradient(const Ctx& c, glm::dvec2 uv) {
  const glm::dvec2 w = wrapUV(c, uv);
  const SurfaceDerivs D = c.s.derivs(w.x, w.y);
  const glm::dvec3 n = glm::cross(D.Su, D.Sv);
  const glm::dvec3 nu = glm::cross(D.Suu, D.Sv) + glm::cross(D.Su, D.Suv);
  const glm::dvec3 nv = glm::cross(D.Suv, D.Sv) + glm::cross(D.Su, D.Svv);
  const glm::dvec3 V = c.light.kind == Light::Kind::Directional ? c.light.v : D.S - c.light.v;
  const double f = glm::dot(V, n), fu = glm::dot(V, nu), fv = glm::dot(V, nv);
  if (c.iso2 > 0)  // the isocline field G = f² − s²|V|²(n·n) and its gradient
    return {f * f - c.iso2 * glm::dot(n, n), 2 * (f * fu - c.iso2 * glm::dot(n, nu)), 2 * (f * fv - c.iso2 * glm::dot(n, nv))};
  return {f, fu, fv};
}

/// Newton onto F = 0 along the gradient from uv (the "foot" of a point): the zero-set point
/// the acceptance criterion measures against.
glm::dvec2 project(const Ctx& c, glm::dvec2 uv, long* steps = nullptr) {
  const double stop = kProjectStepRel * std::max(c.du, c.dv);
  double prevL = INFINITY;
  for (int it = 0; it < kProjectMaxIter; ++it) {
    const glm::dvec3 f = fieldAndGradient(c, uv);
    const double g2 = f.y * f.y + f.z * f.z;
    if (g2 == 0) break;
    const glm::dvec2 step = (f.x / g2) * glm::dvec2(f.y, f.z);
    // Damp steps that would leave the patch far behind (Newton far from the zero set).
    const double L = glm::length(step), cap = 0.05 * std::max(c.du, c.dv);
    uv -= L > cap ? step * (cap / L) : step;
    if (steps) ++*steps;
    // Converged, or stalled at the rounding noise of f (Newton no longer halves the step).
    if (L <= stop || (it >= 3 && L >= 0.5 * prevL)) break;
    prevL = L;
  }
  if (!c.closedU) uv.x = std::clamp(uv.x, c.s.u0(), c.s.u1());
  if (!c.closedV) uv.y = std::clamp(uv.y, c.s.v0(), c.s.v1());
  return uv;
}

/// Newton onto F = 0 along a fixed uv direction d (across a reference curve whose tangent is
/// ⟂ d): keeps data points where the reference put them along the curve, so their
/// parameterisation stays as smooth as the reference. Falls back to `project` when F hardly
/// changes along d.
glm::dvec2 projectAcross(const Ctx& c, glm::dvec2 uv, glm::dvec2 d, long* steps) {
  const double Ld = glm::length(d);
  if (!(Ld > 0)) return project(c, uv, steps);
  d /= Ld;
  const double stop = kProjectStepRel * std::max(c.du, c.dv), cap = 0.05 * std::max(c.du, c.dv);
  glm::dvec2 q = uv;
  double prev = INFINITY;
  for (int it = 0; it < kProjectMaxIter; ++it) {
    const glm::dvec3 f = fieldAndGradient(c, q);
    const double g = f.y * d.x + f.z * d.y, gn = std::sqrt(f.y * f.y + f.z * f.z);
    if (!(std::abs(g) > 0.2 * gn)) return project(c, uv, steps);  // d nearly tangent to the zero set
    double step = f.x / g;
    if (std::abs(step) > cap) return project(c, uv, steps);
    q -= step * d;
    if (steps) ++*steps;
    step = std::abs(step);
    if (step <= stop || (it >= 3 && step >= 0.5 * prev)) break;
    prev = step;
  }
  if (!c.closedU) q.x = std::clamp(q.x, c.s.u0(), c.s.u1());
  if (!c.closedV) q.y = std::clamp(q.y, c.s.v0(), c.s.v1());
  return q;
}

glm::dvec3 evalAt(const Ctx& c, glm::dvec2 uv) {
  const glm::dvec2 w = wrapUV(c, uv);
  return c.s.eval(w.x, w.y);
}

// ---------------------------------------------------------------------------------------------
// Linking pieces into chains.

struct Chain {
  std::vector<glm::dvec2> pts;
  std::vector<int> iso;  ///< per edge (pts[k], pts[k+1]): −1 traced, 0 along u = const, 1 along v = const
  bool closed = false;
  CurveEnd startEnd = CurveEnd::DomainBoundary, endEnd = CurveEnd::DomainBoundary;
  int startEdge = -1, endEdge = -1;  ///< the model edge a trim-boundary end lies on
};

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) { return p[x] == x ? x : p[x] = find(p[x]); }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

/// Canonical key of an end point: wrapped onto the domain so seam ends meet.
glm::dvec2 nodeKey(const Ctx& c, glm::dvec2 p) {
  glm::dvec2 w = wrapUV(c, p);
  // A point on the far seam u1 is the same as on u0.
  if (c.closedU && std::abs(w.x - c.s.u1()) <= kLinkRel * c.du) w.x = c.s.u0();
  if (c.closedV && std::abs(w.y - c.s.v1()) <= kLinkRel * c.dv) w.y = c.s.v0();
  return {(w.x - c.s.u0()) / c.du, (w.y - c.s.v0()) / c.dv};
}

void uniteClose(const std::vector<glm::dvec2>& keys, const std::vector<int>& which, double tol, UnionFind& uf) {
  // Sweep along x over the sorted keys.
  std::vector<int> idx = which;
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return keys[a].x < keys[b].x || (keys[a].x == keys[b].x && a < b); });
  for (size_t i = 0; i < idx.size(); ++i)
    for (size_t j = i + 1; j < idx.size() && keys[idx[j]].x - keys[idx[i]].x <= tol; ++j)
      if (std::abs(keys[idx[j]].y - keys[idx[i]].y) <= tol) uf.unite(idx[i], idx[j]);
}

CurveEnd classifyEnd(const Ctx& c, glm::dvec2 p, const std::vector<glm::dvec4>& singular) {
  for (const auto& b : singular) {
    const double mu = 4 * (b.z - b.x) + kLinkLooseRel * c.du, mv = 4 * (b.w - b.y) + kLinkLooseRel * c.dv;
    if (p.x >= b.x - mu && p.x <= b.z + mu && p.y >= b.y - mv && p.y <= b.w + mv) return CurveEnd::Singular;
  }
  const glm::dvec2 w = wrapUV(c, p);
  const double eu = kLinkLooseRel * c.du, ev = kLinkLooseRel * c.dv;
  if ((!c.closedU && (std::abs(w.x - c.s.u0()) <= eu || std::abs(w.x - c.s.u1()) <= eu)) ||
      (!c.closedV && (std::abs(w.y - c.s.v0()) <= ev || std::abs(w.y - c.s.v1()) <= ev)))
    return CurveEnd::DomainBoundary;
  return CurveEnd::Unresolved;
}

std::vector<Chain> linkPieces(const Ctx& c, const std::vector<ZeroPiece>& pieces, const std::vector<glm::dvec4>& singular,
                              std::vector<glm::dvec2>& crossings) {
  const int np = static_cast<int>(pieces.size());
  std::vector<glm::dvec2> keys(2 * np);
  for (int i = 0; i < np; ++i) {
    keys[2 * i] = nodeKey(c, pieces[i].pts.front());
    keys[2 * i + 1] = nodeKey(c, pieces[i].pts.back());
  }
  UnionFind uf(2 * np);
  std::vector<int> all(2 * np);
  std::iota(all.begin(), all.end(), 0);
  uniteClose(keys, all, kLinkRel, uf);
  // Second pass: ends still alone may join other lone ends at a looser tolerance.
  {
    std::map<int, int> count;
    for (int e = 0; e < 2 * np; ++e) ++count[uf.find(e)];
    std::vector<int> lone;
    for (int e = 0; e < 2 * np; ++e)
      if (count[uf.find(e)] == 1 && classifyEnd(c, pieces[e / 2].pts[e % 2 ? pieces[e / 2].pts.size() - 1 : 0], {}) ==
                                        CurveEnd::Unresolved)
        lone.push_back(e);
    uniteClose(keys, lone, kLinkLooseRel, uf);
  }
  // Graph: nodes = classes of ends; pieces = edges.
  std::map<int, std::vector<int>> incident;  // node -> ends
  for (int e = 0; e < 2 * np; ++e) incident[uf.find(e)].push_back(e);
  auto endPoint = [&](int e) -> glm::dvec2 {
    const auto& P = pieces[e / 2].pts;
    return e % 2 ? P.back() : P.front();
  };
  for (const auto& [node, ends] : incident)
    if (ends.size() > 2) crossings.push_back(endPoint(ends[0]));  // three or more branches meet

  std::vector<bool> used(np, false);
  // Append piece (entered at end e) to the chain, shifted by whole periods to continue it.
  auto append = [&](Chain& ch, int e) {
    const auto& P = pieces[e / 2].pts;
    std::vector<glm::dvec2> q(P.begin(), P.end());
    if (e % 2) std::reverse(q.begin(), q.end());
    if (!ch.pts.empty()) {
      glm::dvec2 shift(0.0);
      const glm::dvec2 d = ch.pts.back() - q.front();
      if (c.closedU) shift.x = std::round(d.x / c.du) * c.du;
      if (c.closedV) shift.y = std::round(d.y / c.dv) * c.dv;
      for (auto& x : q) x += shift;
      ch.pts.insert(ch.pts.end(), q.begin() + 1, q.end());
    } else {
      ch.pts = q;
    }
    ch.iso.insert(ch.iso.end(), q.size() - 1, pieces[e / 2].iso);
  };
  auto walk = [&](int startEnd) {
    Chain ch;
    int e = startEnd;
    for (;;) {
      const int piece = e / 2;
      used[piece] = true;
      append(ch, e);
      const int other = e ^ 1;
      const auto& ends = incident[uf.find(other)];
      if (ends.size() != 2) break;  // a curve end or a crossing
      const int next = ends[0] == other ? ends[1] : ends[0];
      if (used[next / 2]) {
        ch.closed = (uf.find(next) == uf.find(startEnd));
        break;
      }
      e = next;
    }
    return ch;
  };
  std::vector<Chain> chains;
  // Open chains start at nodes that are not of degree 2.
  for (const auto& [node, ends] : incident) {
    if (ends.size() == 2) continue;
    for (int e : ends)
      if (!used[e / 2]) chains.push_back(walk(e));
  }
  // What remains are closed loops.
  for (int i = 0; i < np; ++i)
    if (!used[i]) chains.push_back(walk(2 * i));
  for (auto& ch : chains) {
    if (ch.closed) continue;
    ch.startEnd = classifyEnd(c, ch.pts.front(), singular);
    ch.endEnd = classifyEnd(c, ch.pts.back(), singular);
  }
  return chains;
}

/// Orient a chain so that the front-facing side (F < 0, V·n < 0) lies to its left in (u, v).
void orientChain(const Ctx& c, Chain& ch) {
  if (ch.pts.size() < 2) return;
  const size_t k = ch.pts.size() / 2;
  const glm::dvec2 t = ch.pts[std::min(k + 1, ch.pts.size() - 1)] - ch.pts[k == ch.pts.size() - 1 ? k - 1 : k];
  const glm::dvec3 f = fieldAndGradient(c, ch.pts[k]);
  const glm::dvec2 left(-t.y, t.x);
  if (glm::dot(left, glm::dvec2(f.y, f.z)) > 0) {
    std::reverse(ch.pts.begin(), ch.pts.end());
    std::reverse(ch.iso.begin(), ch.iso.end());
    std::swap(ch.startEnd, ch.endEnd);
  }
}

// ---------------------------------------------------------------------------------------------
// Trimming.

/// The exact crossing of the zero set with the trimming loop near `approx` (a point of the
/// loop's polygon): F(u(t), v(t)) = 0 by Newton in the pcurve's parameter t, started where the
/// polygon puts it. The curve then ends on the pcurve itself, where the edge's own contours
/// (edge_contours.h: the roots of the same F along the same pcurve) begin. False when Newton
/// does not settle near the estimate; the estimate is then kept.
bool crossingOnPcurve(const Ctx& c, const TrimRegion& trim, const Model& model, glm::dvec2 approx, glm::dvec2& out, int& edge) {
  const TrimRegion::Nearest nb = trim.nearestBoundary(approx);
  if (nb.coedge < 0) return false;
  const CoEdge& ce = model.coedges[nb.coedge];
  const Edge& ed = model.edges[ce.edge];
  const double lo = std::max(ed.t0, ce.pcurve.firstParam()), hi = std::min(ed.t1, ce.pcurve.lastParam());
  double t = nb.t;
  bool settled = false;
  for (int it = 0; it < kCrossingNewton && !settled; ++it) {
    const auto d = ce.pcurve.derivs(t, 1);
    const glm::dvec3 f = fieldAndGradient(c, d[0]);
    const double fp = f.y * d[1].x + f.z * d[1].y;
    if (fp == 0 || !std::isfinite(fp)) return false;
    const double next = std::clamp(t - f.x / fp, lo, hi);
    settled = std::abs(next - t) <= kProjectStepRel * (hi - lo);
    t = next;
  }
  if (!settled) return false;
  glm::dvec2 p = ce.pcurve.eval(t);
  // Back to the chain's unwrapped parameters (whole periods away on a closed surface).
  const glm::dvec2 shift = approx - wrapUV(c, approx);
  p += shift;
  if (glm::length(p - approx) > kCrossingMaxMoveRel * std::max(c.du, c.dv)) return false;
  out = p;
  edge = ce.edge;
  return true;
}

std::vector<Chain> clipChain(const Ctx& c, const Chain& ch, const TrimRegion& trim, const Model* model) {
  if (trim.wholeDomain()) return {ch};
  std::vector<Chain> out;
  Chain cur;
  auto push = [&](const glm::dvec2& p, int iso) {
    if (!cur.pts.empty()) cur.iso.push_back(iso);
    cur.pts.push_back(p);
  };
  bool prevIn = trim.inside(ch.pts[0]);
  if (prevIn) {
    push(ch.pts[0], -1);
    cur.startEnd = ch.closed ? CurveEnd::TrimBoundary : ch.startEnd;
  }
  bool allIn = prevIn;
  for (size_t k = 1; k < ch.pts.size(); ++k) {
    const bool in = trim.inside(ch.pts[k]);
    const int iso = ch.iso[k - 1];
    allIn = allIn && in;
    if (in != prevIn) {
      // Bisection between the two samples, each midpoint projected onto F = 0 (or kept on
      // its knot line for iso edges).
      glm::dvec2 a = ch.pts[k - 1], b = ch.pts[k];
      for (int it = 0; it < kTrimBisections; ++it) {
        const glm::dvec2 m = iso < 0 ? project(c, 0.5 * (a + b)) : 0.5 * (a + b);
        if (trim.inside(m) == prevIn) a = m;
        else b = m;
        if (glm::length(b - a) <= kProjectStepRel * std::max(c.du, c.dv)) break;
      }
      glm::dvec2 x = prevIn ? a : b;
      int edge = -1;
      if (model && iso < 0) crossingOnPcurve(c, trim, *model, x, x, edge);
      if (prevIn) {
        push(x, iso);
        cur.endEnd = CurveEnd::TrimBoundary;
        cur.endEdge = edge;
        out.push_back(std::move(cur));
        cur = Chain{};
      } else {
        push(x, -1);
        cur.startEnd = CurveEnd::TrimBoundary;
        cur.startEdge = edge;
      }
    }
    if (in) push(ch.pts[k], iso);
    prevIn = in;
  }
  if (allIn) return {ch};
  if (prevIn && cur.pts.size() >= 2) {
    cur.endEnd = ch.closed ? CurveEnd::TrimBoundary : ch.endEnd;
    // A closed chain cut once or more: its last and first runs are one run.
    if (ch.closed && !out.empty() && trim.inside(ch.pts[0])) {
      Chain merged = cur;
      merged.pts.insert(merged.pts.end(), out.front().pts.begin() + 1, out.front().pts.end());
      merged.iso.insert(merged.iso.end(), out.front().iso.begin(), out.front().iso.end());
      merged.endEnd = out.front().endEnd;
      merged.endEdge = out.front().endEdge;
      out.front() = merged;
    } else {
      out.push_back(std::move(cur));
    }
  }
  std::vector<Chain> kept;
  for (auto& o : out)
    if (o.pts.size() >= 2) kept.push_back(std::move(o));
  return kept;
}

// ---------------------------------------------------------------------------------------------
// Fitting and measuring.

/// True iff uv lies on an interior knot line of the surface (or on a periodic seam): there
/// the zero set is only as smooth as the surface, so the fit puts a knot there.
/// dir 0: on a u knot line (u = knot) or the u seam; 1: on a v knot line or the v seam;
/// −1: either.
bool onKnotLine(const Ctx& c, glm::dvec2 uv, const std::vector<double>& ku, const std::vector<double>& kv, int dir = -1) {
  const glm::dvec2 w = wrapUV(c, uv);
  const double eu = kOnKnotLineRel * c.du, ev = kOnKnotLineRel * c.dv;
  if (dir != 1) {
    for (size_t i = 1; i + 1 < ku.size(); ++i)
      if (std::abs(w.x - ku[i]) <= eu) return true;
    if (c.closedU && (std::abs(w.x - c.s.u0()) <= eu || std::abs(w.x - c.s.u1()) <= eu)) return true;
  }
  if (dir != 0) {
    for (size_t i = 1; i + 1 < kv.size(); ++i)
      if (std::abs(w.y - kv[i]) <= ev) return true;
    if (c.closedV && (std::abs(w.y - c.s.v0()) <= ev || std::abs(w.y - c.s.v1()) <= ev)) return true;
  }
  return false;
}

bool finiteCurve(const Curve2& a, const Curve3& b) {
  for (const auto& P : a.poles)
    if (!std::isfinite(P.x) || !std::isfinite(P.y)) return false;
  for (const auto& P : b.poles)
    if (!std::isfinite(P.x) || !std::isfinite(P.y) || !std::isfinite(P.z)) return false;
  return true;
}

/// The previous fit's normalised mixed arc length (half 3D, half uv, like the chord parameter
/// tau) tabulated at M + 1 parameters: tabL[j] at tabX[j] = j / M, for inverting it.
void mixedArcTable(const Curve2& cuv, const Curve3& c3, int M, std::vector<double>& tabX, std::vector<double>& tabL) {
  tabX.resize(M + 1);
  tabL.assign(M + 1, 0.0);
  std::vector<double> l3(M + 1, 0.0), l2(M + 1, 0.0);
  glm::dvec3 X0 = c3.eval(0.0);
  glm::dvec2 Q0 = cuv.eval(0.0);
  for (int j = 0; j <= M; ++j) {
    tabX[j] = static_cast<double>(j) / M;
    if (j == 0) continue;
    const glm::dvec3 X1 = c3.eval(tabX[j]);
    const glm::dvec2 Q1 = cuv.eval(tabX[j]);
    l3[j] = l3[j - 1] + glm::length(X1 - X0);
    l2[j] = l2[j - 1] + glm::length(Q1 - Q0);
    X0 = X1;
    Q0 = Q1;
  }
  for (int j = 0; j <= M; ++j)
    tabL[j] = 0.5 * (l3[M] > 0 ? l3[j] / l3[M] : tabX[j]) + 0.5 * (l2[M] > 0 ? l2[j] / l2[M] : tabX[j]);
}

/// Least-squares fits of the zero-set data (duv, dxyz at parameters t) with degree p and knots
/// U: the uv curve, and the 3D curve — for a rational surface its homogeneous coordinates.
void fitData(const Ctx& c, const std::vector<glm::dvec2>& duv, const std::vector<glm::dvec3>& dxyz,
             const std::vector<double>& t, int p, const std::vector<double>& U, Curve2& cuv, Curve3& c3) {
  cuv = fitLeastSquares<2>(duv, t, p, U);
  if (c.s.rational) {
    // The 3D image of a uv curve under a rational surface is rational: fit its homogeneous
    // coordinates Sw(uv(t)) (a polynomial map of a smooth curve, smooth however the
    // weights vary), each row weighted by 1/w so the fit is even in model space.
    std::vector<glm::dvec4> dh(duv.size());
    std::vector<double> rw(duv.size());
    for (size_t k = 0; k < duv.size(); ++k) {
      const glm::dvec2 q = wrapUV(c, duv[k]);
      dh[k] = c.s.evalHomogeneous(q.x, q.y);
      rw[k] = 1.0 / dh[k].w;
    }
    c3 = Curve3{};
    c3.degree = p;
    c3.knots = U;
    c3.poles = fitLeastSquaresPoles(dh, t, p, U, rw);
    c3.rational = true;
  } else {
    c3 = fitLeastSquares<3>(dxyz, t, p, U);
  }
}

/// The fit's error per span (the worst distance to the zero set at the check points between
/// the data of that span) and overall (`worst`); false when the fit is no curve yet.
bool fitErrors(const Ctx& c, const Curve2& cuv, const Curve3& c3, const std::vector<double>& t, int p, int spans,
               std::vector<double>& spanWorst, double& worst, long& steps) {
  // A fit with a non-positive weight (too few spans for weights varying by decades) is no
  // curve yet: refine.
  bool usable = finiteCurve(cuv, c3);
  for (const auto& Q : c3.poles) usable = usable && Q.w > 0;
  // Error per span: the worst check point between the data of that span.
  spanWorst.assign(spans, usable ? 0.0 : INFINITY);
  worst = usable ? 0.0 : INFINITY;
  for (size_t k = 0; usable && k + 1 < t.size(); ++k)
    for (int sI = 0; sI <= kChecksPerInterval; ++sI) {
      const double x = t[k] + (t[k + 1] - t[k]) * (sI + 0.5) / (kChecksPerInterval + 1);
      const glm::dvec2 q = cuv.eval(x);
      const glm::dvec3 Z = evalAt(c, project(c, q, &steps));
      double d = std::max(glm::length(evalAt(c, q) - Z), glm::length(c3.eval(x) - Z));
      if (!std::isfinite(d)) d = INFINITY;
      const size_t span = k / (2 * p);
      spanWorst[span] = std::max(spanWorst[span], d);
      worst = std::max(worst, d);
    }
  return usable;
}

/// The next round's span breaks: each span of brk that misses kFitSafety·tolAbs split.
std::vector<double> refinedBreaks(const std::vector<double>& brk, const std::vector<double>& spanWorst, bool usable,
                                  int p, double tolAbs) {
  const int spans = static_cast<int>(brk.size()) - 1;
  // The error of a degree-p fit falls like h^(p+1): split each span that misses the target
  // into the count that should meet it, with a margin, but at least two (the estimate is
  // rough early on). A fit that is no curve yet (a non-positive weight: too few spans for
  // weights varying by decades) has every span halved.
  std::vector<double> next{0.0};
  for (int k = 0; k < spans; ++k) {
    int n = 1;
    if (!usable) {
      n = 2;
    } else if (spanWorst[k] > kFitSafety * tolAbs) {
      const double ratio = std::isfinite(spanWorst[k]) ? spanWorst[k] / (kFitSafety * tolAbs) : kUnmeasuredMissRatio;
      n = static_cast<int>(std::ceil(std::clamp(1.25 * std::pow(ratio, 1.0 / (p + 1)), 2.0, 16.0)));
    }
    for (int j = 1; j <= n; ++j) next.push_back(j == n ? brk[k + 1] : brk[k] + (brk[k + 1] - brk[k]) * j / n);
  }
  return next;
}

/// Fit one segment of a chain (between knot-line crossings, where the zero set is analytic)
/// with B-spline curves in uv and 3D sharing one knot vector ("data reduction", section 3.1).
/// The ends interpolate the segment's exact end points; the data are zero-set points placed
/// 2p per span (so every span is well determined), each the Newton projection onto F = 0 of a
/// reference curve: the chain's polyline first, then the previous fit at its own arc length,
/// which is smooth, so the data's parameterisation is smooth and few poles suffice. The spans
/// that miss are split (the others kept) until both curves stay within kFitSafety·tol of the
/// zero set at every check point between the data.
bool fitSegment(const Ctx& c, const std::vector<glm::dvec2>& P, const std::vector<glm::dvec3>& X, int p, double tolAbs,
                Curve2& cuv, Curve3& c3, double& worst, long& steps, const std::function<bool()>& stopped) {
  // Parameters: the mean of the normalised chord lengths in 3D and in uv. Either alone fails
  // somewhere: 3D chords vanish where the surface's parameterisation crowds (extreme weights,
  // near poles), uv chords where it stretches.
  const std::vector<double> t3 = chordParams<3>(X), t2 = chordParams<2>(P);
  std::vector<double> tau(t3.size());
  for (size_t k = 0; k < tau.size(); ++k) tau[k] = 0.5 * (t3[k] + t2[k]);
  auto polylineAt = [&](double x) {
    const size_t k = std::max<size_t>(1, std::min<size_t>(std::upper_bound(tau.begin(), tau.end(), x) - tau.begin(), tau.size() - 1));
    const double a = (x - tau[k - 1]) / std::max(tau[k] - tau[k - 1], tol::kNoZeroDivide);
    return std::make_pair((1 - a) * P[k - 1] + a * P[k], P[k] - P[k - 1]);
  };
  double segLength = 0;
  for (size_t k = 1; k < X.size(); ++k) segLength += glm::length(X[k] - X[k - 1]);
  // The knot spans' break points; only the spans that miss the target are refined, so a
  // tight turn (near a saddle of F, where two branches almost meet) does not multiply the
  // spans of the whole curve.
  std::vector<double> brk{0.0, 1.0};
  for (int round = 0; round < kFitMaxRounds; ++round) {
    if (stopped && stopped()) return false;  // a round costs up to kMaxFitSpans·2p projections
    const int spans = static_cast<int>(brk.size()) - 1;
    std::vector<double> U(p + 1, 0.0), t;
    U.insert(U.end(), brk.begin() + 1, brk.end() - 1);
    U.insert(U.end(), p + 1, 1.0);
    for (int k = 0; k < spans; ++k)
      for (int i = 0; i < 2 * p; ++i) t.push_back(brk[k] + (brk[k + 1] - brk[k]) * i / (2 * p));
    t.push_back(1.0);
    std::vector<glm::dvec2> duv;
    std::vector<glm::dvec3> dxyz;
    // The previous fit is the better reference only once it is close to the zero set;
    // before that, projecting across a poor fit can land on another part of a curling curve.
    const bool trustFit = round > 0 && worst <= kTrustFitRel * segLength;
    // The previous fit's own parameter carries the kinks of the chord parameterisation it was
    // fitted to (and of any earlier reference): data placed at it would keep them, and a fit
    // of kinked data converges like a low-degree one (thousands of spans for a smooth loop).
    // So the data parameter t is the previous fit's normalised mixed arc length (the same mix
    // of 3D and uv as tau), smooth wherever the curve is: x(t) by inverting a table of it.
    std::vector<double> tabX, tabL;
    if (trustFit) mixedArcTable(cuv, c3, kArcTablePerDatum * static_cast<int>(t.size()), tabX, tabL);
    auto fitParamAt = [&](double x) {
      const size_t j = std::clamp<size_t>(std::upper_bound(tabL.begin(), tabL.end(), x) - tabL.begin(), 1, tabL.size() - 1);
      const double a = (x - tabL[j - 1]) / std::max(tabL[j] - tabL[j - 1], tol::kNoZeroDivide);
      return std::clamp((1 - a) * tabX[j - 1] + a * tabX[j], 0.0, 1.0);
    };
    for (double x : t) {
      glm::dvec2 ref, tangent;
      if (!trustFit) {
        std::tie(ref, tangent) = polylineAt(x);
      } else {
        const auto d = cuv.derivs(fitParamAt(x), 1);
        ref = d[0];
        tangent = d[1];
      }
      const glm::dvec2 q = (x == 0.0) ? P.front() : (x == 1.0 ? P.back() : projectAcross(c, ref, glm::dvec2(-tangent.y, tangent.x), &steps));
      duv.push_back(q);
      dxyz.push_back(evalAt(c, q));
    }
    fitData(c, duv, dxyz, t, p, U, cuv, c3);
    std::vector<double> spanWorst;
    const bool usable = fitErrors(c, cuv, c3, t, p, spans, spanWorst, worst, steps);
    if (worst <= kFitSafety * tolAbs) return true;
    brk = refinedBreaks(brk, spanWorst, usable, p, tolAbs);
    if (static_cast<int>(brk.size()) - 1 > kMaxFitSpans) return false;
  }
  return false;
}

/// The exact 3D curve and straight uv curve of a run along a knot line, from uv a to b,
/// both of degree p on [0, 1].
void isoSegment(const Ctx& c, glm::dvec2 a, glm::dvec2 b, int iso, int p, Curve2& cu, Curve3& cx) {
  const glm::dvec2 wa = wrapUV(c, a);
  const glm::dvec2 d = b - a;
  Curve3 full = iso == 0 ? isoCurveAtU(c.s, wa.x) : isoCurveAtV(c.s, wa.y);
  double ta = iso == 0 ? wa.y : wa.x, tb = ta + (iso == 0 ? d.y : d.x);
  const bool rev = tb < ta;
  if (rev) std::swap(ta, tb);
  // Bring the run into the domain across a periodic seam (runs are cut at seams).
  const bool closed = iso == 0 ? c.closedV : c.closedU;
  const double lo = iso == 0 ? c.s.v0() : c.s.u0(), hi = iso == 0 ? c.s.v1() : c.s.u1(), per = hi - lo;
  if (closed && ta < lo - kSeamRangeRel * per) {
    ta += per;
    tb += per;
  }
  if (closed && tb > hi + kSeamRangeRel * per) {
    ta -= per;
    tb -= per;
  }
  Curve3 part = restrictCurve(full, std::max(ta, lo), std::min(tb, hi));
  if (rev) part = reverseCurve(part);
  part = reparameterize(part, 0.0, 1.0);
  if (part.degree < p) part = elevateDegree(part, p - part.degree);
  cx = part;
  Curve2 line = Curve2::fromPoles(1, {0, 0, 1, 1}, {a, b});
  cu = elevateDegree(line, p - 1);
  // Match the knot vectors: refine each curve with the other's interior knots.
  for (double k : distinctKnots(cx.knots))
    if (k > 0 && k < 1) cu = insertKnot(cu, k, knotMultiplicity(cx.knots, k) - knotMultiplicity(cu.knots, k));
  if (cu.degree > cx.degree) cx = elevateDegree(cx, cu.degree - cx.degree);
}

enum class FitStatus { Ok, ZeroLength, Failed, Stopped };

/// Fit a chain; ZeroLength when its 3D image is a point within the tolerance (e.g. a run along
/// a nearly collapsed side, where F ≈ 0 because n ≈ 0): no curve, nothing lost.
FitStatus fitChain(const Ctx& c, const Chain& chIn, double tolAbs, double tolRel, SilhouetteCurve& out, long& steps,
                   const std::function<bool()>& stopped) {
  // Step 1: the chain's points without repeats, with the kind of each edge.
  std::vector<glm::dvec2> P;
  std::vector<glm::dvec3> X;
  std::vector<int> iso;
  for (size_t k = 0; k < chIn.pts.size(); ++k) {
    const glm::dvec3 x = evalAt(c, chIn.pts[k]);
    if (!X.empty() && glm::length(x - X.back()) <= kRepeatPointOfTol * tolAbs) {
      if (k > 0 && chIn.iso[k - 1] >= 0 && !iso.empty()) iso.back() = chIn.iso[k - 1];
      continue;
    }
    if (!P.empty()) iso.push_back(chIn.iso[k - 1]);
    P.push_back(chIn.pts[k]);
    X.push_back(x);
  }
  if (P.size() < 2) return FitStatus::ZeroLength;
  // Step 2: cut where the edge kind changes and, on traced runs, at knot-line crossings.
  const auto ku = distinctKnots(c.s.knotsU), kv = distinctKnots(c.s.knotsV);
  std::vector<size_t> cut{0};
  for (size_t k = 1; k + 1 < P.size(); ++k)
    // Traced runs: at every knot-line crossing. Runs along a knot line: where they cross a
    // knot line of the other direction or a seam (an iso-curve is extracted per span range).
    if (iso[k - 1] != iso[k] || (iso[k] < 0 && onKnotLine(c, P[k], ku, kv)) ||
        (iso[k] >= 0 && onKnotLine(c, P[k], ku, kv, 1 - iso[k])))
      cut.push_back(k);
  cut.push_back(P.size() - 1);
  const int p = tolRel >= kQuinticBelowTol ? 3 : 5;
  // Step 3: fit each segment (exactly along knot lines), then join them.
  std::vector<Curve2> puv;
  std::vector<Curve3> pxyz;
  std::vector<double> lens{0.0};
  std::vector<bool> isoSeg;
  double worstAll = 0;
  for (size_t k = 0; k + 1 < cut.size(); ++k) {
    std::vector<glm::dvec2> sp(P.begin() + cut[k], P.begin() + cut[k + 1] + 1);
    std::vector<glm::dvec3> sx(X.begin() + cut[k], X.begin() + cut[k + 1] + 1);
    Curve2 cu;
    Curve3 cx;
    const int kind = iso[cut[k]];
    if (kind >= 0) {
      const glm::dvec2 d = sp.back() - sp.front();
      if (std::abs(kind == 0 ? d.y : d.x) <= kZeroRunRel * (kind == 0 ? c.dv : c.du)) continue;  // zero length
      isoSegment(c, sp.front(), sp.back(), kind, p, cu, cx);
    } else {
      double worst = 0;
      if (!fitSegment(c, sp, sx, p, tolAbs, cu, cx, worst, steps, stopped))
        return stopped && stopped() ? FitStatus::Stopped : FitStatus::Failed;
      worstAll = std::max(worstAll, worst);
    }
    double L = 0;
    for (size_t i = 1; i < sx.size(); ++i) L += glm::length(sx[i] - sx[i - 1]);
    lens.push_back(lens.back() + std::max(L, tol::kNoZeroDivide));
    isoSeg.push_back(kind >= 0);
    puv.push_back(std::move(cu));
    pxyz.push_back(std::move(cx));
  }
  if (puv.empty()) return FitStatus::ZeroLength;
  // All parts at one degree (iso parts may have come out higher).
  int pmax = 0;
  for (const auto& cu : puv) pmax = std::max(pmax, cu.degree);
  for (const auto& cx : pxyz) pmax = std::max(pmax, cx.degree);
  for (auto& cu : puv)
    if (cu.degree < pmax) cu = elevateDegree(cu, pmax - cu.degree);
  for (auto& cx : pxyz)
    if (cx.degree < pmax) cx = elevateDegree(cx, pmax - cx.degree);
  for (double& l : lens) l /= lens.back();
  const Curve2 cuv = joinCurves(puv, lens);
  const Curve3 c3 = joinCurves(pxyz, lens);
  // Residual |V̂·n̂| along the uv curve, densely, and the 3D length.
  double resid = 0, len = 0;
  const int dense = std::max(256, 8 * cuv.poleCount());
  glm::dvec3 prev = c3.eval(0);
  for (int k = 0; k <= dense; ++k) {
    const double x = static_cast<double>(k) / dense;
    const glm::dvec2 q = wrapUV(c, cuv.eval(x));
    // Crease runs are silhouettes of the Eq. 5 kind, not zeros of V·n: no residual there.
    const size_t seg = std::min<size_t>(std::upper_bound(lens.begin(), lens.end(), x) - lens.begin(), lens.size() - 1) - 1;
    if (!isoSeg[std::min(seg, isoSeg.size() - 1)])
      resid = std::max(resid, std::abs(std::abs(unitSilhouetteField(c.s, c.light, q.x, q.y)) - c.sine));
    const glm::dvec3 Xk = c3.eval(x);
    len += glm::length(Xk - prev);
    prev = Xk;
  }
  out.uv = cuv;
  out.xyz = c3;
  out.maxResidual = resid;
  out.maxDistance = worstAll;
  out.length = len;
  return FitStatus::Ok;
}

/// C0 knot lines (along u when alongU, else v) whose neighbouring pole rows are not collinear
/// with the knot-line row: the tangent plane jumps there (a crease). Full multiplicity with
/// collinear rows (the NURBS circle's double knots) is G1 and no crease. Indexed like the
/// distinct knots; tol is the solver's relative tolerance.
std::vector<bool> creaseLines(const BSplineSurface& s, bool alongU, double diag, double tol) {
  const auto& K = alongU ? s.knotsU : s.knotsV;
  const int p = alongU ? s.degreeU : s.degreeV;
  const auto ks = distinctKnots(K);
  std::vector<bool> out(ks.size(), false);
  for (size_t i = 1; i + 1 < ks.size(); ++i) {
    if (knotMultiplicity(K, ks[i]) < p) continue;
    const long last = static_cast<long>(std::upper_bound(K.begin(), K.end(), ks[i]) - K.begin()) - 1;
    const int k = static_cast<int>(last - p);  // the pole row on the knot line
    const int n = alongU ? s.nv : s.nu;
    for (int j = 0; j < n && !out[i]; ++j) {
      auto P = [&](int r) { return alongU ? s.pole(r, j) : s.pole(j, r); };
      const glm::dvec3 d0 = P(k) - P(k - 1), d1 = P(k + 1) - P(k);
      const double l0 = glm::length(d0), l1 = glm::length(d1);
      if (l0 <= kCollapsedRowRel * diag || l1 <= kCollapsedRowRel * diag) continue;  // a collapsed row decides nothing
      // A kink of angle θ moves the silhouette by about θ·(curvature radius) along the
      // line: below the tolerance it is no crease (the ends on both sides link up).
      out[i] = glm::length(glm::cross(d0, d1)) > std::max(kCreaseMinSin, tol) * l0 * l1 || glm::dot(d0, d1) <= 0;
    }
  }
  return out;
}

/// A piece of a Bézier patch split for its weights, with which of its sides (u0, u1, v0, v1)
/// lie on the original patch's sides.
struct WeightPiece {
  BezierPatch<glm::dvec4> Sw;
  bool side[4];
};

/// The ratio of a patch's largest weight to its smallest.
double weightRatio(const BezierPatch<glm::dvec4>& P) {
  double lo = INFINITY, hi = 0;
  for (const auto& q : P.c) {
    lo = std::min(lo, q.w);
    hi = std::max(hi, q.w);
  }
  return hi / lo;
}

/// What building a field patch needs besides the piece: the local frame's light and input
/// magnitude, the grid's size, its creases, the tolerance for collapsed sides.
struct FieldSetup {
  bool isocline;
  const Light& localLight;
  double inputAbs;
  double poleTol;
  int spansU, spansV;
  const std::vector<bool>& creaseU;
  const std::vector<bool>& creaseV;
};

/// The field of one piece of the grid's patch (a, b) (Eq. 2 / Eq. 4, or the isocline field),
/// its rounding bounds, collapsed sides, creases and sides on the domain's boundary.
FieldPatch makeField(const Ctx& c, const FieldSetup& fs, const WeightPiece& pc, int a, int b) {
  const Light& localLight = fs.localLight;
  const double inputAbs = fs.inputAbs, poleTol = fs.poleTol;
  const auto& Sw = pc.Sw;
  FieldPatch fp = fs.isocline ? FieldPatch{isoclineField(Sw, localLight.v, c.sine), isoclineFieldBound(Sw, localLight.v, c.sine, inputAbs)}
                           : FieldPatch{silhouetteField(Sw, localLight), silhouetteFieldBound(Sw, localLight, inputAbs)};
  auto same = [&](int i0, int j0, int di, int dj, int n) {
    const glm::dvec3 P0 = glm::dvec3(Sw.at(i0, j0)) / Sw.at(i0, j0).w;
    for (int k = 1; k < n; ++k) {
      const auto& Q = Sw.at(i0 + k * di, j0 + k * dj);
      if (glm::length(glm::dvec3(Q) / Q.w - P0) > poleTol) return false;
    }
    return true;
  };
  fp.collapsed[0] = same(0, 0, 0, 1, Sw.dv + 1);
  fp.collapsed[1] = same(Sw.du, 0, 0, 1, Sw.dv + 1);
  fp.collapsed[2] = same(0, 0, 1, 0, Sw.du + 1);
  fp.collapsed[3] = same(0, Sw.dv, 1, 0, Sw.du + 1);
  fp.gridU = a;
  fp.gridV = b;
  // Crease handling pairs whole neighbouring patches; split patches take no part in it.
  fp.crease[1] = pc.side[1] && pc.side[0] && pc.side[2] && pc.side[3] && a + 1 < fs.spansU && fs.creaseU[a + 1];
  fp.crease[3] = pc.side[1] && pc.side[0] && pc.side[2] && pc.side[3] && b + 1 < fs.spansV && fs.creaseV[b + 1];
  // A periodic seam is one curve with two sides in the domain (u0 ≡ u1, v0 ≡ v1): a
  // silhouette lying on it is emitted from the u1 / v1 side only, as on interior knot lines
  // (zeroSet), not a second time from the u0 / v0 side.
  fp.onDomainBoundary[0] = pc.side[0] && a == 0 && !c.closedU;
  fp.onDomainBoundary[1] = pc.side[1] && a == fs.spansU - 1;
  fp.onDomainBoundary[2] = pc.side[2] && b == 0 && !c.closedV;
  fp.onDomainBoundary[3] = pc.side[3] && b == fs.spansV - 1;
  return fp;
}

/// The two halves of a piece whose weights span decades, split along the direction in which
/// the weights change most unless that makes a piece thinner than kMaxWeightSplitAspect.
std::pair<WeightPiece, WeightPiece> splitByWeight(const Ctx& c, const WeightPiece& pc) {
  double du = 0, dv = 0;
  for (int i = 0; i <= pc.Sw.du; ++i)
    du = std::max(du, std::abs(std::log(pc.Sw.at(i, 0).w / pc.Sw.at(0, 0).w)));
  for (int j = 0; j <= pc.Sw.dv; ++j)
    dv = std::max(dv, std::abs(std::log(pc.Sw.at(0, j).w / pc.Sw.at(0, 0).w)));
  for (int i = 0; i <= pc.Sw.du; ++i)
    for (int j = 0; j <= pc.Sw.dv; ++j) {
      du = std::max(du, std::abs(std::log(pc.Sw.at(i, j).w / pc.Sw.at(0, j).w)));
      dv = std::max(dv, std::abs(std::log(pc.Sw.at(i, j).w / pc.Sw.at(i, 0).w)));
    }
  // ... unless that makes the piece thinner than kMaxWeightSplitAspect: the rounding
  // bound of a thin piece's field grows like one over its width (differences of
  // nearly equal poles), and at a corner where weights jump by 1e4 splitting along u
  // only made a piece 1.5e-4 wide whose bound hid a real sign change (stress seed 4 of
  // ExtremeWeightsAndHighDegree).
  const double eu = (pc.Sw.u1 - pc.Sw.u0) / c.du, ev = (pc.Sw.v1 - pc.Sw.v0) / c.dv;
  bool alongU = du >= dv;
  if (alongU && eu * kMaxWeightSplitAspect < ev) alongU = false;
  else if (!alongU && ev * kMaxWeightSplitAspect < eu) alongU = true;
  auto halves = alongU ? splitU(pc.Sw, 0.5) : splitV(pc.Sw, 0.5);
  WeightPiece lo{halves.first, {pc.side[0], pc.side[1], pc.side[2], pc.side[3]}};
  WeightPiece hi{halves.second, {pc.side[0], pc.side[1], pc.side[2], pc.side[3]}};
  if (alongU) {
    lo.side[1] = false;
    hi.side[0] = false;
  } else {
    lo.side[3] = false;
    hi.side[2] = false;
  }
  return {std::move(lo), std::move(hi)};
}

/// Step 1 of solve: the field F per Bézier patch (Eq. 2 / Eq. 4, or the isocline field), with
/// rounding bounds, built about the pole box's centre (local_frame.h); patches whose weights
/// span decades split first (their halves' weights vary less: the symbolic field sums products
/// of poles of very different weights, and the small terms would drown in the rounding of the
/// large ones).
std::vector<FieldPatch> fieldPatches(const Ctx& c, const TrimRegion* trim, const SilhouetteOptions& opt, double diag,
                                     bool isocline, FaceSilhouettes& res) {
  const BSplineSurface& s = c.s;
  const LocalFrame frame = localFrame(s, c.light, diag);
  const PatchGrid<glm::dvec4> grid = bezierPatches(frame.surface);
  const std::vector<bool> creaseU = creaseLines(s, true, diag, opt.tol), creaseV = creaseLines(s, false, diag, opt.tol);
  const FieldSetup fs{isocline, frame.light, frame.inputAbs, kCollapsedSideRel * std::max(diag, tol::kNoZeroDivide),
                      grid.spansU(), grid.spansV(), creaseU, creaseV};
  std::vector<FieldPatch> fps;
  // Patches wholly outside the face's trimmed domain (with a margin) hold none of its
  // silhouettes — step 3 clips the curves to the trims — so they are not solved: a folded or
  // collapsed stretch of the surface that the trims cut away (linkrods.step's faces 21, 23, 34,
  // 36: v in 3.601..3.616, where Su and Sv turn nearly parallel) no longer uses up the work
  // bound. Only where neither direction is periodic (the loops' polygons then share the grid's
  // coordinates).
  const bool skipOutside = trim && opt.clipToTrim && !trim->wholeDomain() && !c.closedU && !c.closedV;
  const double skipMargin = kOutsideTrimMarginRel * std::max(c.du, c.dv);
  for (int a = 0; a < grid.spansU(); ++a)
    for (int b = 0; b < grid.spansV(); ++b) {
      const BezierPatch<glm::dvec4>& P = grid.at(a, b);
      if (skipOutside && trim->rectangleOutside({P.u0, P.v0}, {P.u1, P.v1}, skipMargin)) {
        ++res.stats.patchesOutsideTrim;
        continue;
      }
      std::vector<WeightPiece> todo{{P, {true, true, true, true}}};
      while (!todo.empty()) {
        WeightPiece pc = std::move(todo.back());
        todo.pop_back();
        const double extent = std::max((pc.Sw.u1 - pc.Sw.u0) / c.du, (pc.Sw.v1 - pc.Sw.v0) / c.dv);
        if (weightRatio(pc.Sw) > kMaxPatchWeightRatio && extent > kMinWeightSplitRel) {
          auto [lo, hi] = splitByWeight(c, pc);
          todo.push_back(std::move(hi));
          todo.push_back(std::move(lo));
          continue;
        }
        fps.push_back(makeField(c, fs, pc, a, b));
      }
    }
  return fps;
}

/// Step 2 of solve: the zero set of the field patches by subdivision; its statistics, and why
/// it did not finish, in res.
ZeroSetResult solveZeroSet(const Ctx& c, const std::vector<FieldPatch>& fps, const SilhouetteOptions& opt,
                           const std::chrono::steady_clock::time_point& deadline, FaceSilhouettes& res) {
  ZeroSetOptions zo;
  zo.prune = opt.prune;
  zo.minPatchU = opt.minPatchRel * c.du;
  zo.minPatchV = opt.minPatchRel * c.dv;
  zo.maxPatches = opt.maxPatches;
  zo.cancel = opt.cancel;
  if (opt.timeBudgetMs > 0) zo.deadline = &deadline;
  ZeroSetResult zs = zeroSet(fps, zo);
  res.stats.patchesVisited = zs.visited;
  res.stats.patchesPruned = zs.pruned;
  res.stats.leaves = zs.leaves;
  res.stats.singularBoxes = static_cast<long>(zs.singularBoxes.size());
  res.finished = zs.finished;
  if (!zs.finished) {
    const bool late = opt.timeBudgetMs > 0 && std::chrono::steady_clock::now() > deadline;
    const bool cancelled = stopRequested(opt.cancel);
    res.cancelled = cancelled;
    res.message = cancelled ? "cancelled"
                  : late    ? "time budget reached during subdivision"
                            : "work bound reached (" + std::to_string(opt.maxPatches) + " patches)";
  }
  return zs;
}

/// Step 3 of solve: the zero set's pieces linked into maximal chains, oriented, clipped to the
/// trims (crossings found while linking go to res.singularPoints).
std::vector<Chain> clippedChains(const Ctx& c, const ZeroSetResult& zs, const TrimRegion* trim, const Model* model,
                                 const SilhouetteOptions& opt, FaceSilhouettes& res) {
  std::vector<glm::dvec2> crossings;
  std::vector<Chain> chains = linkPieces(c, zs.pieces, zs.singularBoxes, crossings);
  for (const auto& x : crossings) {
    res.singularPoints.push_back(x);
    res.singularBoxes.emplace_back(x.x, x.y, x.x, x.y);
  }
  std::vector<Chain> clipped;
  for (auto& ch : chains) {
    if (ch.pts.size() < 2) continue;
    orientChain(c, ch);
    if (trim && opt.clipToTrim) {
      for (auto& piece : clipChain(c, ch, *trim, model)) clipped.push_back(std::move(piece));
    } else {
      clipped.push_back(std::move(ch));
    }
  }
  return clipped;
}

/// Step 4 of solve: each chain fitted with as few poles as meet the tolerance, and measured;
/// the time budget and the cancel flag are polled between chains and between fitting rounds.
void fitChains(const Ctx& c, const std::vector<Chain>& clipped, double tolAbs, const SilhouetteOptions& opt,
               const std::chrono::steady_clock::time_point& deadline, FaceSilhouettes& res) {
  const BSplineSurface& s = c.s;
  const std::function<bool()> stopped = [&] {
    return stopRequested(opt.cancel) || (opt.timeBudgetMs > 0 && std::chrono::steady_clock::now() > deadline);
  };
  for (const auto& ch : clipped) {
    SilhouetteCurve sc;
    const FitStatus st = stopped() ? FitStatus::Stopped : fitChain(c, ch, tolAbs, opt.tol, sc, res.stats.newtonSteps, stopped);
    if (st == FitStatus::Stopped) {
      res.finished = false;
      res.cancelled = res.cancelled || stopRequested(opt.cancel);
      res.message += (res.message.empty() ? "" : "; ") + std::string("stopped before fitting every curve (time budget or cancel)");
      break;
    }
    // A chain whose 3D image is a point within the tolerance is no curve. It is a stub
    // along a (nearly) collapsed side, where F ≈ 0 because n ≈ 0, or a whole component of the
    // zero set that small (where the weights crowd the parameterisation into a corner:
    // 1e-9 of a model of diagonal 14, stress seed 4 of ExtremeWeightsAndHighDegree). The
    // latter is reported as a point; where the normal vanishes there is no silhouette.
    auto keepAsPoint = [&] {
      const glm::dvec2 q = ch.pts[ch.pts.size() / 2];
      const glm::dvec2 w = wrapUV(c, q);
      const SurfaceDerivs D = s.derivs(w.x, w.y);
      const double ln = glm::length(glm::cross(D.Su, D.Sv));
      if (ln > kDegenerateNormalRel * glm::length(D.Su) * glm::length(D.Sv)) res.points.push_back({q, D.S});
    };
    if (st == FitStatus::ZeroLength) {
      keepAsPoint();
      continue;
    }
    if (st == FitStatus::Failed) {
      // Never dropped silently: the face is reported as not finished.
      res.finished = false;
      res.message += (res.message.empty() ? "" : "; ") + std::string("a curve of ") + std::to_string(ch.pts.size()) +
                     " points could not be fitted within the tolerance";
      continue;
    }
    sc.closed = ch.closed;
    sc.startEnd = ch.startEnd;
    sc.endEnd = ch.endEnd;
    sc.startEdge = ch.startEdge;
    sc.endEdge = ch.endEdge;
    if (sc.length <= 10 * tolAbs && !sc.closed) {
      keepAsPoint();
      continue;
    }
    res.curves.push_back(std::move(sc));
  }
}

FaceSilhouettes solve(const BSplineSurface& s, const TrimRegion* trim, const Model* model, const Light& light,
                      const SilhouetteOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  FaceSilhouettes res;
  const double diag = opt.diagonal > 0 ? opt.diagonal : s.poleBox().diagonal();
  const double tolAbs = opt.tol * diag;
  Ctx c{s, light, closedInU(s), closedInV(s), periodU(s), periodV(s)};
  const bool isocline = opt.isoclineSine > 0 && light.kind == Light::Kind::Directional;
  if (isocline) {
    c.sine = opt.isoclineSine;
    c.iso2 = c.sine * c.sine * glm::dot(light.v, light.v);
  }

  // Step 1: the field F per Bézier patch (Eq. 2 / Eq. 4), with rounding bounds.
  const std::vector<FieldPatch> fps = fieldPatches(c, trim, opt, diag, isocline, res);

  // Step 2: the zero set by subdivision.
  const auto deadline = t0 + std::chrono::microseconds(static_cast<long long>(opt.timeBudgetMs * 1000));
  const ZeroSetResult zs = solveZeroSet(c, fps, opt, deadline, res);
  if (zs.zeroPatches == static_cast<long>(fps.size())) {
    res.edgeOn = true;  // F ≡ 0: the face contributes through its edges only
    res.stats.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }
  for (const auto& b : zs.singularBoxes) {
    res.singularPoints.emplace_back(0.5 * (b.x + b.z), 0.5 * (b.y + b.w));
    res.singularBoxes.push_back(b);
  }

  // Step 3: link into maximal chains, orient, clip to the trims.
  const std::vector<Chain> clipped = clippedChains(c, zs, trim, model, opt, res);

  // Step 4: fit each chain with as few poles as meet the tolerance, and measure it.
  fitChains(c, clipped, tolAbs, opt, deadline, res);
  res.stats.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace

const char* toString(CurveEnd e) {
  switch (e) {
    case CurveEnd::DomainBoundary: return "domain_boundary";
    case CurveEnd::TrimBoundary: return "trim_boundary";
    case CurveEnd::Singular: return "singular_point";
    case CurveEnd::Unresolved: return "unresolved";
  }
  return "unresolved";
}

glm::dvec3 evalWrapped(const BSplineSurface& s, double u, double v) {
  const Light dummy;
  Ctx c{s, dummy, closedInU(s), closedInV(s), periodU(s), periodV(s)};
  return evalAt(c, {u, v});
}

double unitSilhouetteField(const BSplineSurface& s, const Light& light, double u, double v) {
  const SurfaceDerivs D = s.derivs(u, v);
  const glm::dvec3 n = glm::cross(D.Su, D.Sv);
  const double ln = glm::length(n);
  if (ln <= kDegenerateNormalRel * glm::length(D.Su) * glm::length(D.Sv) || ln == 0) return 0.0;
  const glm::dvec3 V = light.kind == Light::Kind::Directional ? light.v : D.S - light.v;
  const double lv = glm::length(V);
  if (lv == 0) return 0.0;
  return glm::dot(V, n) / (lv * ln);
}

namespace {

/// The solver's failures (a programmer error surfacing as an exception, or memory) end the
/// face, reported, never the program.
FaceSilhouettes guarded(const BSplineSurface& s, const TrimRegion* trim, const Model* model, const Light& light,
                        const SilhouetteOptions& opt) {
  try {
    // Validation (validation.h): such input is reported, never solved.
    const std::string surfaceError = surfaceProblem(s), lightError = lightProblem(light);
    if (!surfaceError.empty() || !lightError.empty()) {
      FaceSilhouettes r;
      r.finished = false;
      r.message = surfaceError.empty() ? "invalid light: " + lightError : "invalid surface: " + surfaceError;
      return r;
    }
    return solve(s, trim, model, light, opt);
  } catch (const std::exception& e) {
    FaceSilhouettes r;
    r.finished = false;
    r.message = std::string("internal error: ") + e.what();
    return r;
  }
}

}  // namespace

FaceSilhouettes surfaceSilhouettes(const BSplineSurface& s, const Light& light, const SilhouetteOptions& opt) {
  return guarded(s, nullptr, nullptr, light, opt);
}

FaceSilhouettes faceSilhouettes(const Face& face, const Model* model, const Light& light, const SilhouetteOptions& opt) {
  if (!model) return guarded(face.surface, nullptr, nullptr, light, opt);
  // The trims are built only from a valid face (its loops' pcurves); else it is reported.
  if (const std::string e = faceProblem(face, *model); !e.empty()) {
    FaceSilhouettes r;
    r.finished = false;
    r.message = "invalid face: " + e;
    return r;
  }
  const TrimRegion trim(face, *model);
  return guarded(face.surface, &trim, model, light, opt);
}

}  // namespace sv
