/// \file surface_area.cpp
/// Surface area by Green's theorem on exact (u, v) boundary curves (see surface_area.h); the
/// idea of occ_bridge/src/face_area.cpp on the project's own types.
#include "surface_area.h"
#include "shadowvol/segment_bands.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "shadowvol/knots.h"
#include "shadowvol/uv_regions.h"

namespace sv::detail {
/// Samples per Bézier span of a loop's polygon (only used to decide the nesting of loops).
constexpr int kNestingSamples = 32;
namespace {

/// Recursion depth limit of the adaptive rule (2^-kMaxDepth of an interval): a safety net,
/// the absolute floors end the recursion long before on smooth integrands.
constexpr int kMaxDepth = 20;
/// Relative accuracy and absolute floor (× the curve's box size × its largest coordinate) of
/// the (u, v) area ∮ u dv, whose integrand is a polynomial or rational of low degree.
constexpr double kUvAreaRel = 1e-14;
constexpr double kUvAreaFloorRel = 1e-14;
/// Samples per Bézier span and bisection steps when looking for where a boundary curve
/// crosses a knot line of the surface.
constexpr int kCrossingSamples = 16;
constexpr int kCrossingBisections = 60;
/// Absolute floor of the adaptive rule, relative to (rel × the domain's area scale): keeps
/// the rule from chasing round-off on pieces that contribute nothing.
constexpr double kAbsFloorRel = 1e-3;
/// Scratch size of de Casteljau on the iso-lines: surfaces of a degree this high or higher
/// are integrated with the B-spline basis instead.
constexpr int kMaxCasteljau = 32;
/// Newton steps for the roots of the Legendre polynomials (quadratic from Tricomi's start).
constexpr int kLegendreNewton = 100;

// Gauss–Kronrod 7/15 nodes and weights on [−1, 1] (Kronrod nodes x[0..7], x[1,3,5] are Gauss).
constexpr std::array<double, 8> kX{0.991455371120812639, 0.949107912342758525, 0.864864423359769073, 0.741531185599394440,
                                   0.586087235467691130, 0.405845151377397167, 0.207784955007898468, 0.0};
constexpr std::array<double, 8> kWK{0.022935322010529225, 0.063092092629978553, 0.104790010322250184, 0.140653259715525919,
                                    0.169004726639267903, 0.190350578064785410, 0.204432940075298892, 0.209482141084727828};
constexpr std::array<double, 4> kWG{0.129484966168869693, 0.279705391489276668, 0.381830050505118945, 0.417959183673469388};

/// An integrand's value, and the size of the terms it is made of (for its rounding).
struct Term {
  double value, size;
};
inline Term term(double v) { return {v, std::abs(v)}; }
inline Term term(Term t) { return t; }

/// The error is asked within eps of ∫ size (QUADPACK's resabs with the integrand's own scale),
/// not of |∫f|: a boundary curve running along an iso-line has v' made of rounding, so
/// f = G·v' is noise far above eps·|∫f|, and a test relative to the result subdivides down
/// to kMaxDepth (2^20 intervals: minutes on one trim curve of a real part). The curve terms'
/// size is |G|·(|u'| + |v'|): the error is then bounded by eps × G × the curve's length in
/// (u, v), of the order of eps × the face's area.
template <class F>
double adapt(const F& f, double a, double b, double eps, double absEps, int depth = 0) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const Term fc = term(f(c));
  double k = kWK[7] * fc.value, g = kWG[3] * fc.value, kAbs = kWK[7] * fc.size;
  for (int i = 0; i < 7; ++i) {
    const Term f0 = term(f(c - h * kX[i])), f1 = term(f(c + h * kX[i]));
    const double s = f0.value + f1.value;
    k += kWK[i] * s;
    kAbs += kWK[i] * (f0.size + f1.size);
    if (i % 2 == 1) g += kWG[i / 2] * s;
  }
  k *= h;
  g *= h;
  kAbs *= std::abs(h);
  if (std::abs(k - g) <= eps * kAbs + absEps || depth >= kMaxDepth || !(std::abs(h) > 0)) return k;
  return adapt(f, a, c, eps, 0.5 * absEps, depth + 1) + adapt(f, c, b, eps, 0.5 * absEps, depth + 1);
}

/// a, the values of ks strictly between a and b, b (in the direction from a to b).
std::vector<double> breaks(double a, double b, const std::vector<double>& ks) {
  std::vector<double> out{a};
  for (double k : ks)
    if (k > std::min(a, b) && k < std::max(a, b)) out.push_back(k);
  if (b < a) std::sort(out.begin() + 1, out.end(), std::greater<double>());
  out.push_back(b);
  return out;
}

template <class F>
double overBreaks(const F& f, const std::vector<double>& b, double eps, double absEps) {
  double sum = 0;
  for (size_t i = 0; i + 1 < b.size(); ++i)
    if (b[i] != b[i + 1]) sum += adapt(f, b[i], b[i + 1], eps, absEps / static_cast<double>(b.size()));
  return sum;
}

}  // namespace

double gaussKronrod(const std::function<double(double)>& f, double a, double b, double eps, double absEps) {
  return adapt(f, a, b, eps, absEps);
}

GreenArea::GreenArea(const BSplineSurface& s, double rel) : s_(s), rel_(rel) {
  uk_ = distinctKnots(s.knotsU);
  vk_ = distinctKnots(s.knotsV);
  // The inner integral runs along the direction with fewer spans (fewer pieces per call).
  alongU_ = uk_.size() <= vk_.size();
  const double um = 0.5 * (s.u0() + s.u1()), vm = 0.5 * (s.v0() + s.v1());
  scale_ = std::max(jac(um, vm), 1e-300) * (s.u1() - s.u0()) * (s.v1() - s.v0());
}

double GreenArea::jac(double u, double v) const { return glm::length(s_.normal(u, v)); }

/// The surface on one iso-line (v fixed when alongU, else u fixed): the poles contracted with
/// the fixed direction's basis and its derivative once, so that each point of the inner
/// integral only evaluates the running direction's basis (the same |Su × Sv| as
/// BSplineSurface::normal, summed in the same order when alongU).
class IsoLine {
 public:
  IsoLine(const BSplineSurface& s, bool alongU, double fixed) : s_(s), alongU_(alongU) {
    // Step 1: the fixed direction's span and basis (value and first derivative).
    const int p = alongU ? s.degreeV : s.degreeU, n = alongU ? s.nv : s.nu;
    const std::vector<double>& K = alongU ? s.knotsV : s.knotsU;
    fixed = std::clamp(fixed, alongU ? s.v0() : s.u0(), alongU ? s.v1() : s.u1());
    const int k = findSpan(n - 1, p, fixed, K);
    std::vector<double> N;
    basisDerivs(k, fixed, p, 1, K, N);
    // Step 2: per pole of the running direction, Σ N P and Σ N' P over the fixed one.
    const int m = alongU ? s.nu : s.nv;
    r0_.assign(static_cast<size_t>(m), glm::dvec4(0.0));
    r1_.assign(static_cast<size_t>(m), glm::dvec4(0.0));
    for (int a = 0; a < m; ++a)
      for (int b = 0; b <= p; ++b) {
        const glm::dvec4& P = alongU ? s.hpole(a, k - p + b) : s.hpole(k - p + b, a);
        r0_[a] += N[b] * P;
        r1_[a] += N[static_cast<size_t>(p + 1) + b] * P;
      }
  }
  /// |Su × Sv| at the running parameter t: the span's Bézier coefficients of the contracted
  /// poles (extracted on first use) by de Casteljau, value and derivative.
  double jac(double t) {
    const int p = alongU_ ? s_.degreeU : s_.degreeV, n = alongU_ ? s_.nu : s_.nv;
    const std::vector<double>& K = alongU_ ? s_.knotsU : s_.knotsV;
    t = std::clamp(t, alongU_ ? s_.u0() : s_.v0(), alongU_ ? s_.u1() : s_.v1());
    const int k = findSpan(n - 1, p, t, K);
    if (bez_.empty()) bez_.resize(static_cast<size_t>(n));
    std::vector<glm::dvec4>& B = bez_[static_cast<size_t>(k)];
    if (B.empty()) B = extract(k, p, K);
    // A00 = S·w, Ar = ∂/∂running, Af = ∂/∂fixed (homogeneous).
    const double a = K[k], h = K[k + 1] - K[k], x = (t - a) / h;
    glm::dvec4 A00(0.0), Ar(0.0), Af(0.0);
    casteljau(B.data(), p, x, &A00, &Ar);
    casteljau(B.data() + p + 1, p, x, &Af, nullptr);
    Ar /= h;
    const double w = A00.w;
    const glm::dvec3 S = glm::dvec3(A00) / w;
    const glm::dvec3 Sr = (glm::dvec3(Ar) - Ar.w * S) / w, Sf = (glm::dvec3(Af) - Af.w * S) / w;
    return glm::length(alongU_ ? glm::cross(Sr, Sf) : glm::cross(Sf, Sr));
  }

 private:
  /// Bézier coefficients of r0 then r1 on span k: blossoms at (a^(p−j), b^j) by de Boor's scheme.
  std::vector<glm::dvec4> extract(int k, int p, const std::vector<double>& K) const {
    std::vector<glm::dvec4> out(static_cast<size_t>(2 * (p + 1)));
    std::vector<glm::dvec4> d0(static_cast<size_t>(p + 1)), d1(static_cast<size_t>(p + 1));
    for (int j = 0; j <= p; ++j) {
      for (int i = 0; i <= p; ++i) d0[i] = r0_[k - p + i], d1[i] = r1_[k - p + i];
      for (int r = 1; r <= p; ++r) {
        const double tr = r <= p - j ? K[k] : K[k + 1];
        for (int i = p; i >= r; --i) {
          const double lo = K[k - p + i], den = K[k + i + 1 - r] - lo;
          const double al = den > 0 ? (tr - lo) / den : 0.0;
          d0[i] = (1 - al) * d0[i - 1] + al * d0[i];
          d1[i] = (1 - al) * d1[i - 1] + al * d1[i];
        }
      }
      out[j] = d0[p], out[p + 1 + j] = d1[p];
    }
    return out;
  }
  /// De Casteljau at x ∈ [0, 1] of p + 1 coefficients: the value and (if asked) the derivative
  /// with respect to x.
  static void casteljau(const glm::dvec4* b, int p, double x, glm::dvec4* value, glm::dvec4* deriv) {
    glm::dvec4 c[kMaxCasteljau];
    c[0] = b[0];
    for (int i = 1; i <= p; ++i) c[i] = b[i];
    for (int r = 1; r <= p; ++r) {
      if (r == p && deriv) *deriv = static_cast<double>(p) * (c[1] - c[0]);
      for (int i = 0; i + r <= p; ++i) c[i] = (1 - x) * c[i] + x * c[i + 1];
    }
    if (p == 0 && deriv) *deriv = glm::dvec4(0.0);
    *value = c[0];
  }
  std::vector<std::vector<glm::dvec4>> bez_;  ///< per span index: Bézier coefficients of r0, r1

 private:
  const BSplineSurface& s_;
  bool alongU_;
  std::vector<glm::dvec4> r0_, r1_;
};

double GreenArea::inner(double u, double v) const {
  if (std::max(s_.degreeU, s_.degreeV) >= kMaxCasteljau) return innerByBasis(u, v);
  if (alongU_) {
    const double floor = kAbsFloorRel * rel_ * scale_ / (s_.v1() - s_.v0());
    IsoLine line(s_, true, v);
    return overBreaks([&](double s) { return line.jac(s); }, breaks(s_.u0(), u, uk_), rel_, floor);
  }
  const double floor = kAbsFloorRel * rel_ * scale_ / (s_.u1() - s_.u0());
  IsoLine line(s_, false, u);
  return overBreaks([&](double s) { return line.jac(s); }, breaks(s_.v0(), v, vk_), rel_, floor);
}

double GreenArea::innerByBasis(double u, double v) const {
  if (alongU_) {
    const double floor = kAbsFloorRel * rel_ * scale_ / (s_.v1() - s_.v0());
    return overBreaks([&](double s) { return jac(s, v); }, breaks(s_.u0(), u, uk_), rel_, floor);
  }
  const double floor = kAbsFloorRel * rel_ * scale_ / (s_.u1() - s_.u0());
  return overBreaks([&](double s) { return jac(u, s); }, breaks(s_.v0(), v, vk_), rel_, floor);
}

std::vector<double> GreenArea::breaksOf(const Curve2& c) const {
  // The curve's knots, and where it crosses a knot line of the surface: there the inner
  // integral (and the integrand) loses smoothness, which the adaptive rule handles badly.
  std::vector<double> out = distinctKnots(c.knots);
  const size_t spans = out.size() - 1;
  for (size_t k = 0; k < spans; ++k)
    for (int dir = 0; dir < 2; ++dir) {
      const std::vector<double>& ks = dir == 0 ? uk_ : vk_;
      if (ks.size() <= 2) continue;
      for (int i = 0; i < kCrossingSamples; ++i) {
        const double a = out[k] + (out[k + 1] - out[k]) * i / kCrossingSamples;
        const double b = out[k] + (out[k + 1] - out[k]) * (i + 1) / kCrossingSamples;
        const double xa = c.eval(a)[dir], xb = c.eval(b)[dir];
        for (size_t j = 1; j + 1 < ks.size(); ++j) {
          if ((xa - ks[j]) * (xb - ks[j]) >= 0) continue;
          double lo = a, hi = b;
          for (int it = 0; it < kCrossingBisections; ++it) {
            const double m = 0.5 * (lo + hi);
            ((c.eval(m)[dir] - ks[j]) * (xa - ks[j]) > 0 ? lo : hi) = m;
          }
          out.push_back(0.5 * (lo + hi));
        }
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

double GreenArea::curve(const Curve2& c) const {
  auto f = [&](double t) {
    const auto d = c.derivs(t, 1);
    const double w = alongU_ ? d[1].y : -d[1].x;
    if (w == 0) return Term{0.0, 0.0};
    const double G = inner(d[0].x, d[0].y);
    return Term{G * w, std::abs(G) * (std::abs(d[1].x) + std::abs(d[1].y))};
  };
  return overBreaks(f, breaksOf(c), rel_, kAbsFloorRel * rel_ * scale_);
}

double GreenArea::segment(glm::dvec2 a, glm::dvec2 b) const {
  if (a == b) return 0;
  const glm::dvec2 ab = b - a;
  const double w = alongU_ ? ab.y : -ab.x;
  if (w == 0) return 0;
  // Split where the segment crosses knot lines of the surface.
  std::vector<double> br{0.0, 1.0};
  for (int dir = 0; dir < 2; ++dir)
    if (ab[dir] != 0)
      for (double k : dir == 0 ? uk_ : vk_) {
        const double s = (k - a[dir]) / ab[dir];
        if (s > 0 && s < 1) br.push_back(s);
      }
  std::sort(br.begin(), br.end());
  auto f = [&](double s) {
    const double G = inner(a.x + s * ab.x, a.y + s * ab.y);
    return Term{G * w, std::abs(G) * (std::abs(ab.x) + std::abs(ab.y))};
  };
  return overBreaks(f, br, rel_, kAbsFloorRel * rel_ * scale_);
}

std::vector<std::pair<double, double>> gaussLegendre(int n) {
  // Step 1: the roots of P_n by Newton's method from Tricomi's estimates (symmetric halves).
  std::vector<std::pair<double, double>> out(static_cast<size_t>(n));
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < kLegendreNewton; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) <= 1e-17) break;
    }
    // Step 2: the weight 2 / ((1 − x²) P_n'(x)²) and the mirrored node.
    const double w = 2 / ((1 - x * x) * dp * dp);
    out[static_cast<size_t>(i)] = {-x, w};
    out[static_cast<size_t>(n - 1 - i)] = {x, w};
  }
  return out;
}

double GreenArea::uvCurve(const Curve2& c) {
  // A polyline (degree 1, a trace through exact points): ∫ u dv exactly, segment by segment.
  if (c.degree == 1) {
    double a = 0;
    for (int i = 0; i + 1 < c.poleCount(); ++i) {
      const glm::dvec2 p = c.pole(i), q = c.pole(i + 1);
      a += 0.5 * (p.x + q.x) * (q.y - p.y);
    }
    return a;
  }
  auto f = [&](double t) {
    const auto d = c.derivs(t, 1);
    return Term{d[0].x * d[1].y, std::abs(d[0].x) * (std::abs(d[1].x) + std::abs(d[1].y))};
  };
  // A polynomial curve (all weights equal): u·v' has degree 2p − 1 on each span, which the
  // (p + 1)-point Gauss–Legendre rule integrates exactly (up to rounding).
  const bool polynomial = std::all_of(c.poles.begin(), c.poles.end(), [&](const glm::dvec3& P) { return P.z == c.poles[0].z; });
  if (polynomial) {
    const auto rule = gaussLegendre(c.degree + 1);
    const auto ks = distinctKnots(c.knots);
    double sum = 0;
    for (size_t k = 0; k + 1 < ks.size(); ++k) {
      const double m = 0.5 * (ks[k] + ks[k + 1]), h = 0.5 * (ks[k + 1] - ks[k]);
      double s = 0;
      for (const auto& [x, w] : rule) s += w * f(m + h * x).value;
      sum += h * s;
    }
    return sum;
  }
  glm::dvec2 lo(INFINITY), hi(-INFINITY);
  for (int i = 0; i < c.poleCount(); ++i) lo = glm::min(lo, c.pole(i)), hi = glm::max(hi, c.pole(i));
  const double size = glm::length(hi - lo), reach = std::max(glm::length(lo), glm::length(hi));
  return overBreaks(f, distinctKnots(c.knots), kUvAreaRel, kUvAreaFloorRel * size * std::max(size, reach));
}

}  // namespace sv::detail

namespace sv {
namespace {

/// One trimming loop as oriented exact curves (restricted to the edge range, traversal order).
std::vector<Curve2> loopCurves(const Model& model, const Loop& loop) {
  std::vector<Curve2> out;
  for (int ci : loop.coedges) {
    const CoEdge& ce = model.coedges[ci];
    const Edge& ed = model.edges[ce.edge];
    const double a = std::max(std::min(ed.t0, ed.t1), ce.pcurve.firstParam());
    const double b = std::min(std::max(ed.t0, ed.t1), ce.pcurve.lastParam());
    if (!(a < b)) continue;
    Curve2 c = restrictCurve(ce.pcurve, a, b);
    out.push_back(ce.reversed ? reverseCurve(c) : c);
  }
  return out;
}

std::vector<glm::dvec2> polygonOf(const std::vector<Curve2>& cs) {
  std::vector<glm::dvec2> poly;
  for (const Curve2& c : cs) {
    const auto ks = distinctKnots(c.knots);
    for (size_t k = 0; k + 1 < ks.size(); ++k)
      for (int s = 0; s < detail::kNestingSamples; ++s)
        poly.push_back(c.eval(ks[k] + (ks[k + 1] - ks[k]) * s / detail::kNestingSamples));
  }
  return poly;
}

}  // namespace

double trimmedFaceArea(const Model& model, int face, double areaRel) {
  const Face& F = model.faces[face];
  const BSplineSurface& S = F.surface;
  const detail::GreenArea green(S, areaRel);
  // Step 1: each loop's Green integral and its signed (u, v) area, gaps between consecutive
  // co-edges closed by straight segments (edges meet at vertices within their tolerance).
  std::vector<double> area, uv;
  std::vector<std::vector<glm::dvec2>> polys;
  for (const Loop& loop : F.loops) {
    const std::vector<Curve2> cs = loopCurves(model, loop);
    if (cs.empty()) continue;
    double a = 0, u = 0;
    for (size_t k = 0; k < cs.size(); ++k) {
      const glm::dvec2 end = cs[k].eval(cs[k].lastParam());
      const glm::dvec2 next = cs[(k + 1) % cs.size()].eval(cs[(k + 1) % cs.size()].firstParam());
      a += green.curve(cs[k]) + green.segment(end, next);
      u += detail::GreenArea::uvCurve(cs[k]) + detail::GreenArea::uvSegment(end, next);
    }
    area.push_back(a);
    uv.push_back(u);
    polys.push_back(polygonOf(cs));
  }
  // Step 2: no loops: the whole domain.
  if (area.empty()) {
    const glm::dvec2 c[4] = {{S.u0(), S.v0()}, {S.u1(), S.v0()}, {S.u1(), S.v1()}, {S.u0(), S.v1()}};
    double a = 0;
    for (int k = 0; k < 4; ++k) a += green.segment(c[k], c[(k + 1) % 4]);
    return a;
  }
  // Step 3: orientation by the signed (u, v) area, not by convention; a loop nested in an odd
  // number of others is a hole.
  double total = 0;
  for (size_t k = 0; k < area.size(); ++k) {
    int depth = 0;
    for (size_t j = 0; j < area.size(); ++j)
      if (j != k && insidePolygon(polys[j], polys[k])) ++depth;
    const double enclosed = uv[k] < 0 ? -area[k] : area[k];
    total += depth % 2 == 0 ? enclosed : -enclosed;
  }
  return total;
}

}  // namespace sv
