#include "shadowvol/zero_set.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "shadowvol/bernstein_roots.h"

namespace sv {

namespace {

/// Split ratio a little off the middle (see bernstein_roots.cpp): zeros at symmetric
/// parameters never land exactly on a split line.
constexpr double kSplit = 0.5123456789;
/// Relative rounding added per de Casteljau level to the error bound of the halves.
/// Split across the other direction when the coefficients vary less than this fraction along
/// the one the size rule picked.
constexpr double kVariationSwitch = 0.01;
constexpr double kSplitRound = 4 * 1.1102230246251565e-16;

struct Work {
  const ZeroSetOptions& opt;
  ZeroSetResult& out;
};

/// No coefficient is certainly negative: F ≥ 0 up to rounding, so F has no sign change that
/// rounding could not explain (a transversal zero always leaves coefficients of both certain
/// signs in every patch larger than rounding/|∇F|). Tangential zeros (F ≥ 0 touching 0 along a
/// curve: no silhouette) are pruned here instead of being subdivided without end.
bool certainlyPositive(const BezierPatch<double>& F, const BezierPatch<double>& E) {
  for (size_t k = 0; k < F.c.size(); ++k)
    if (!(F.c[k] >= -E.c[k])) return false;
  return true;
}
bool certainlyNegative(const BezierPatch<double>& F, const BezierPatch<double>& E) {
  for (size_t k = 0; k < F.c.size(); ++k)
    if (!(F.c[k] <= E.c[k])) return false;
  return true;
}

/// Minimum certain |∂F/∂u| coefficient difference with a consistent sign, or 0 if the
/// differences do not share a sign beyond their rounding bounds.
double monotoneMarginU(const BezierPatch<double>& F, const BezierPatch<double>& E) {
  if (F.du == 0) return 0;
  int sign = 0;
  double m = INFINITY;
  for (int i = 0; i < F.du; ++i)
    for (int j = 0; j <= F.dv; ++j) {
      const double d = F.at(i + 1, j) - F.at(i, j), e = E.at(i + 1, j) + E.at(i, j);
      const int s = d > e ? 1 : (d < -e ? -1 : 0);
      if (s == 0 || (sign != 0 && s != sign)) return 0;
      sign = s;
      m = std::min(m, std::abs(d) - e);
    }
  return m * F.du / (F.u1 - F.u0);
}

BezierPatch<double> transposePatch(const BezierPatch<double>& F) {
  BezierPatch<double> T(F.dv, F.du);
  T.setDomain(F.v0, F.v1, F.u0, F.u1);
  for (int i = 0; i <= F.du; ++i)
    for (int j = 0; j <= F.dv; ++j) T.at(j, i) = F.at(i, j);
  return T;
}

/// F on one side of the patch as a polynomial along that side (side 0/1: in v; 2/3: in u).
Bernstein1 sidePolynomial(const BezierPatch<double>& F, const BezierPatch<double>& E, int side) {
  Bernstein1 b;
  if (side < 2) {
    const int i = side == 0 ? 0 : F.du;
    b.a = F.v0;
    b.b = F.v1;
    for (int j = 0; j <= F.dv; ++j) {
      b.c.push_back(F.at(i, j));
      b.err.push_back(E.at(i, j));
    }
  } else {
    const int j = side == 2 ? 0 : F.dv;
    b.a = F.u0;
    b.b = F.u1;
    for (int i = 0; i <= F.du; ++i) {
      b.c.push_back(F.at(i, j));
      b.err.push_back(E.at(i, j));
    }
  }
  return b;
}

/// F restricted to the line v = const: a polynomial in u (de Casteljau along v per row i).
Bernstein1 lineAtV(const BezierPatch<double>& F, double v) {
  Bernstein1 b;
  b.a = F.u0;
  b.b = F.u1;
  const double t = (v - F.v0) / (F.v1 - F.v0);
  std::vector<double> row(F.dv + 1);
  for (int i = 0; i <= F.du; ++i) {
    for (int j = 0; j <= F.dv; ++j) row[j] = F.at(i, j);
    for (int r = 1; r <= F.dv; ++r)
      for (int j = 0; j + r <= F.dv; ++j) row[j] = (1 - t) * row[j] + t * row[j + 1];
    b.c.push_back(row[0]);
  }
  b.err.assign(b.c.size(), 0.0);
  return b;
}

/// The unique zero of a monotone polynomial on [a, b] (clamped to an end when it has none).
double monotoneRoot(const Bernstein1& f, double stol) {
  const double f0 = f.c.front(), f1 = f.c.back();
  if (f0 == 0) return f.a;
  if (f1 == 0) return f.b;
  if ((f0 < 0) == (f1 < 0)) return std::abs(f0) < std::abs(f1) ? f.a : f.b;
  double lo = 0, hi = 1, s = f0 / (f0 - f1);
  for (int it = 0; it < 100 && hi - lo > stol; ++it) {
    const double y = f.evalLocal(s);
    if (y == 0) break;
    if ((y < 0) == (f0 < 0)) lo = s;
    else hi = s;
    const double d = f.derivLocal(s);
    double next = d != 0 ? s - y / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - s) < 0.25 * stol;
    s = next;
    if (done) break;
  }
  return f.a + s * (f.b - f.a);
}

/// Trace the pieces of a leaf on which F is monotone in u: each piece is u = f(v). When
/// `transposed`, the patch was transposed and points are swapped back on output.
void traceLeaf(const BezierPatch<double>& F, const BezierPatch<double>& E, bool transposed, Work& w) {
  const Bernstein1 A = sidePolynomial(F, E, 0), B = sidePolynomial(F, E, 1);
  const double vt = w.opt.rootTolRel;
  std::vector<double> brk{F.v0};
  for (double r : signChangeRoots(A, vt)) brk.push_back(r);
  for (double r : signChangeRoots(B, vt)) brk.push_back(r);
  brk.push_back(F.v1);
  std::sort(brk.begin(), brk.end());
  // Valid intervals: A and B of opposite signs (or zero) at the midpoint.
  auto valid = [&](double v) {
    const double a = A.eval(v), b = B.eval(v);
    return (a <= 0 && b >= 0) || (a >= 0 && b <= 0);
  };
  size_t k = 0;
  const size_t nb = brk.size();
  while (k + 1 < nb) {
    if (brk[k + 1] - brk[k] <= 0 || !valid(0.5 * (brk[k] + brk[k + 1]))) {
      ++k;
      continue;
    }
    size_t e = k + 1;
    while (e + 1 < nb && (brk[e + 1] - brk[e] <= 0 || valid(0.5 * (brk[e] + brk[e + 1])))) ++e;
    const double va = brk[k], vb = brk[e];
    // Samples (v, u(v)) of the graph, in increasing v.
    std::vector<glm::dvec2> g;
    const int m = w.opt.samplesPerPiece;
    for (int s = 0; s <= m + 1; ++s) {
      // Chebyshev–Lobatto spacing: denser near the ends, where pieces meet their neighbours.
      const double x = 0.5 * (1 - std::cos(M_PI * s / (m + 1)));
      const double v = (s == 0) ? va : (s == m + 1 ? vb : va + x * (vb - va));
      g.emplace_back(v, monotoneRoot(lineAtV(F, v), vt));
    }
    // Refine where the polygon strays from the curve: the fitter projects across this polygon
    // (silhouette.cpp), which keeps the order of the data along the curve only where the
    // polygon is close to it; a sharply turning piece (a U-turn inside one leaf) sampled at a
    // few points is not. The piece is a graph u(v), so the midpoint of every interval lies
    // between its ends along the curve.
    for (size_t i = 0; i + 1 < g.size() && g.size() < static_cast<size_t>(w.opt.maxSamplesPerPiece);) {
      const glm::dvec2 a = g[i], b = g[i + 1];
      const double vm = 0.5 * (a.x + b.x);
      if (!(vm > a.x && vm < b.x)) {
        ++i;
        continue;
      }
      const glm::dvec2 mid(vm, monotoneRoot(lineAtV(F, vm), vt));
      if (std::abs(mid.y - 0.5 * (a.y + b.y)) > w.opt.traceFlatRel * glm::length(b - a)) g.insert(g.begin() + i + 1, mid);
      else ++i;
    }
    ZeroPiece piece;
    for (const auto& q : g) piece.pts.push_back(transposed ? q : glm::dvec2(q.y, q.x));
    w.out.pieces.push_back(std::move(piece));
    k = e;
  }
  ++w.out.leaves;
}

template <class T>
std::pair<BezierPatch<T>, BezierPatch<T>> splitDir(const BezierPatch<T>& F, bool alongU) {
  return alongU ? splitU(F, kSplit) : splitV(F, kSplit);
}

void subdivide(const BezierPatch<double>& F, const BezierPatch<double>& E, Work& w) {
  if (!w.out.finished) return;
  if (++w.out.visited > w.opt.maxPatches || stopRequested(w.opt.cancel) ||
      ((w.out.visited & 1023) == 0 && w.opt.deadline && std::chrono::steady_clock::now() > *w.opt.deadline)) {
    w.out.finished = false;
    return;
  }
  // Pruning: all coefficients certainly of one sign, so F has no zero here (convex hull).
  if (w.opt.prune && (certainlyPositive(F, E) || certainlyNegative(F, E))) {
    ++w.out.pruned;
    return;
  }
  // Leaf: F monotone in u (pieces are graphs over v) or in v; trace along the steeper one.
  const double mu = monotoneMarginU(F, E);
  const BezierPatch<double> Ft = transposePatch(F), Et = transposePatch(E);
  const double mv = monotoneMarginU(Ft, Et);
  if (mu > 0 || mv > 0) {
    if (!w.opt.prune && (certainlyPositive(F, E) || certainlyNegative(F, E))) {
      ++w.out.leaves;  // without pruning the sign test happens only here, after subdividing
      return;
    }
    if (mu * (F.u1 - F.u0) >= mv * (F.v1 - F.v0)) traceLeaf(F, E, false, w);
    else traceLeaf(Ft, Et, true, w);
    return;
  }
  // Too small to resolve: a singular point of F (crossing branches or an isolated zero).
  const bool smallU = (F.u1 - F.u0) <= w.opt.minPatchU, smallV = (F.v1 - F.v0) <= w.opt.minPatchV;
  if (smallU && smallV) {
    w.out.singularBoxes.emplace_back(F.u0, F.v0, F.u1, F.v1);
    return;
  }
  // Subdivide along the direction that is larger relative to its resolution limit.
  // Split across the direction in which the coefficients vary far more (the field's
  // structure lies there): a patch thin in one direction would otherwise be split along its
  // long side over and over without resolving anything.
  double varU = 0, varV = 0;
  for (int i = 0; i <= F.du; ++i)
    for (int j = 0; j <= F.dv; ++j) {
      if (i < F.du) varU = std::max(varU, std::abs(F.at(i + 1, j) - F.at(i, j)));
      if (j < F.dv) varV = std::max(varV, std::abs(F.at(i, j + 1) - F.at(i, j)));
    }
  varU *= F.du;
  varV *= F.dv;
  // Otherwise split the side that is longer relative to its resolution limit.
  bool alongU = !smallU && (smallV || (F.u1 - F.u0) / w.opt.minPatchU >= (F.v1 - F.v0) / w.opt.minPatchV);
  if (alongU && !smallV && varU < kVariationSwitch * varV) alongU = false;
  if (!alongU && !smallU && varV < kVariationSwitch * varU) alongU = true;
  auto [F0, F1] = splitDir(F, alongU);
  auto [E0, E1] = splitDir(E, alongU);
  // The halves' coefficients carry the parent's bound plus the rounding of de Casteljau.
  auto widen = [](BezierPatch<double>& Eh, const BezierPatch<double>& Fh) {
    for (size_t k = 0; k < Eh.c.size(); ++k) Eh.c[k] += kSplitRound * std::abs(Fh.c[k]);
  };
  widen(E0, F0);
  widen(E1, F1);
  subdivide(F0, E0, w);
  subdivide(F1, E1, w);
}

bool sideIsZero(const BezierPatch<double>& F, const BezierPatch<double>& E, int side) {
  auto z = [&](int i, int j) { return std::abs(F.at(i, j)) <= E.at(i, j); };
  if (side < 2) {
    const int i = side == 0 ? 0 : F.du;
    if (F.du == 0) return false;
    for (int j = 0; j <= F.dv; ++j)
      if (!z(i, j)) return false;
  } else {
    const int j = side == 2 ? 0 : F.dv;
    if (F.dv == 0) return false;
    for (int i = 0; i <= F.du; ++i)
      if (!z(i, j)) return false;
  }
  return true;
}

/// Divide out the factor that vanishes on a side: F = s·G (side u0), (1−s)·G (side u1), etc.
/// In Bernstein form s·B_{i−1}^{n−1} = (i/n)·B_i^n, so G's coefficients are c_i·n/i (exact up
/// to one rounding). The sign of F inside the patch is the sign of G.
void deflate(BezierPatch<double>& F, int side) {
  const bool u = side < 2;
  const int n = u ? F.du : F.dv;
  BezierPatch<double> G = u ? BezierPatch<double>(n - 1, F.dv) : BezierPatch<double>(F.du, n - 1);
  G.setDomain(F.u0, F.u1, F.v0, F.v1);
  for (int i = 0; i <= G.du; ++i)
    for (int j = 0; j <= G.dv; ++j) {
      if (side == 0) G.at(i, j) = F.at(i + 1, j) * n / (i + 1);
      else if (side == 1) G.at(i, j) = F.at(i, j) * n / (n - i);
      else if (side == 2) G.at(i, j) = F.at(i, j + 1) * n / (j + 1);
      else G.at(i, j) = F.at(i, j) * n / (n - j);
    }
  F = G;
}

/// Silhouettes along C0 knot lines: where F just left of the line and F just right of it have
/// opposite signs (Eq. 5 with the two sides of the crease as the two faces).
void creasePieces(const std::vector<FieldPatch>& patches, const ZeroSetOptions& opt, ZeroSetResult& out) {
  std::map<std::pair<int, int>, const FieldPatch*> grid;
  for (const auto& fp : patches) grid[{fp.gridU, fp.gridV}] = &fp;
  for (const auto& fp : patches) {
    for (int side : {1, 3}) {
      if (!fp.crease[side]) continue;
      const auto it = grid.find(side == 1 ? std::make_pair(fp.gridU + 1, fp.gridV) : std::make_pair(fp.gridU, fp.gridV + 1));
      if (it == grid.end()) continue;
      const FieldPatch& nb = *it->second;
      // A side where F vanishes identically is handled by deflation instead.
      if (sideIsZero(fp.F, fp.E, side) || sideIsZero(nb.F, nb.E, side - 1)) continue;
      const Bernstein1 a = sidePolynomial(fp.F, fp.E, side), b = sidePolynomial(nb.F, nb.E, side - 1);
      std::vector<double> brk{a.a};
      for (double r : signChangeRoots(a, opt.rootTolRel)) brk.push_back(r);
      for (double r : signChangeRoots(b, opt.rootTolRel)) brk.push_back(r);
      brk.push_back(a.b);
      std::sort(brk.begin(), brk.end());
      auto opposite = [&](double t) { return (a.eval(t) < 0) != (b.eval(t) < 0) && a.eval(t) != 0 && b.eval(t) != 0; };
      size_t k = 0;
      while (k + 1 < brk.size()) {
        if (!(brk[k + 1] > brk[k]) || !opposite(0.5 * (brk[k] + brk[k + 1]))) {
          ++k;
          continue;
        }
        size_t e = k + 1;
        while (e + 1 < brk.size() && (!(brk[e + 1] > brk[e]) || opposite(0.5 * (brk[e] + brk[e + 1])))) ++e;
        ZeroPiece piece;
        piece.iso = side == 1 ? 0 : 1;
        const double line = side == 1 ? fp.F.u1 : fp.F.v1;
        const int m = opt.samplesPerPiece + 1;
        for (int sI = 0; sI <= m; ++sI) {
          const double t = brk[k] + (brk[e] - brk[k]) * sI / m;
          piece.pts.push_back(side == 1 ? glm::dvec2(line, t) : glm::dvec2(t, line));
        }
        out.pieces.push_back(std::move(piece));
        k = e;
      }
    }
  }
}

}  // namespace

ZeroSetResult zeroSet(const std::vector<FieldPatch>& patches, const ZeroSetOptions& opt) {
  ZeroSetResult out;
  Work w{opt, out};
  for (const FieldPatch& fp : patches) {
    BezierPatch<double> F = fp.F, E = fp.E;
    // A patch where F ≡ 0 within rounding (edge-on) holds no interior silhouette.
    bool allZero = true;
    for (size_t k = 0; k < F.c.size(); ++k) allZero = allZero && std::abs(F.c[k]) <= E.c[k];
    if (allZero) {
      ++out.zeroPatches;
      continue;
    }
    // Sides where F vanishes identically: a pole (collapsed side) or a silhouette lying exactly
    // on the knot line / boundary. Divide the factor out; an odd multiplicity on a
    // non-collapsed side means F changes sign across it: emit the side itself as a piece
    // (once: from the upper/right patch side, or from any side on the domain boundary).
    for (int side = 0; side < 4; ++side) {
      int mult = 0;
      while (sideIsZero(F, E, side) && mult < 64) {
        deflate(F, side);
        deflate(E, side);
        for (double& e : E.c) e *= 2;  // one more rounding per deflation
        ++mult;
      }
      out.deflated += mult;
      if (mult % 2 == 1 && !fp.collapsed[side] && (side == 1 || side == 3 || fp.onDomainBoundary[side])) {
        ZeroPiece piece;
        const int m = opt.samplesPerPiece + 1;
        for (int s = 0; s <= m; ++s) {
          const double x = static_cast<double>(s) / m;
          if (side < 2) piece.pts.emplace_back(side == 0 ? F.u0 : F.u1, F.v0 + x * (F.v1 - F.v0));
          else piece.pts.emplace_back(F.u0 + x * (F.u1 - F.u0), side == 2 ? F.v0 : F.v1);
        }
        piece.iso = side < 2 ? 0 : 1;
        out.pieces.push_back(std::move(piece));
      }
    }
    subdivide(F, E, w);
    if (!out.finished) break;
  }
  creasePieces(patches, opt, out);
  return out;
}

}  // namespace sv
