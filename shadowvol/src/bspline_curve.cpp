#include "shadowvol/bspline_curve.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shadowvol/bezier_elevate.h"
#include "shadowvol/knot_insertion.h"
#include "shadowvol/knots.h"
#include "shadowvol/tolerances.h"

namespace sv {

template <int Dim>
BSplineCurve<Dim> BSplineCurve<Dim>::fromPoles(int deg, std::vector<double> U, const std::vector<Point>& points,
                                               const std::vector<double>& weights) {
  BSplineCurve c;
  c.degree = deg;
  c.knots = std::move(U);
  c.poles.resize(points.size());
  c.rational = !weights.empty();
  for (size_t i = 0; i < points.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    c.poles[i] = HPoint(points[i] * w, w);
  }
  return c;
}

template <int Dim>
typename BSplineCurve<Dim>::Point BSplineCurve<Dim>::pole(int i) const {
  return Point(poles[i]) / poles[i][Dim];
}

template <int Dim>
bool BSplineCurve<Dim>::isValid() const {
  if (!isClampedKnotVector(knots, degree, poleCount())) return false;
  for (const auto& P : poles) {
    for (int k = 0; k <= Dim; ++k)
      if (!std::isfinite(P[k])) return false;
    if (!(P[Dim] > 0)) return false;
  }
  return true;
}

template <int Dim>
typename BSplineCurve<Dim>::Point BSplineCurve<Dim>::eval(double t) const {
  return derivs(t, 0)[0];
}

template <int Dim>
std::vector<typename BSplineCurve<Dim>::Point> BSplineCurve<Dim>::derivs(double t, int d) const {
  // Homogeneous derivatives (A3.2), then the rational quotient rule (A4.2).
  const int n = poleCount() - 1;
  t = std::clamp(t, firstParam(), lastParam());
  const int k = findSpan(n, degree, t, knots);
  std::vector<double> N;
  basisDerivs(k, t, degree, d, knots, N);
  std::vector<HPoint> Aw(d + 1, HPoint(0.0));
  for (int r = 0; r <= d; ++r)
    for (int j = 0; j <= degree; ++j) Aw[r] += N[static_cast<size_t>(r) * (degree + 1) + j] * poles[k - degree + j];
  std::vector<Point> C(d + 1);
  for (int r = 0; r <= d; ++r) {
    Point v = Point(Aw[r]);
    for (int i = 1; i <= r; ++i) v -= binomial(r, i) * Aw[i][Dim] * C[r - i];
    C[r] = v / Aw[0][Dim];
  }
  return C;
}

template <int Dim>
BSplineCurve<Dim> insertKnot(const BSplineCurve<Dim>& c, double t, int r) {
  BSplineCurve<Dim> out = c;
  t = snapToKnot(c.knots, t);
  const int s = knotMultiplicity(c.knots, t);
  r = std::min(r, c.degree - s);
  if (t <= c.firstParam() || t >= c.lastParam()) throw std::invalid_argument("insertKnot: parameter outside the open range");
  insertKnotSequence(c.degree, out.knots, out.poles, t, r);
  return out;
}

template <int Dim>
BSplineCurve<Dim> restrictCurve(const BSplineCurve<Dim>& c, double a, double b) {
  // Insert a and b to full multiplicity p, then keep the poles and knots between them.
  BSplineCurve<Dim> out = c;
  const int p = c.degree;
  a = std::max(a, c.firstParam());
  b = std::min(b, c.lastParam());
  if (!(a < b)) throw std::invalid_argument("restrictCurve: empty range");
  for (double t : {a, b}) {
    if (t > out.firstParam() && t < out.lastParam()) {
      t = snapToKnot(out.knots, t);
      const int s = knotMultiplicity(out.knots, t);
      if (s < p) insertKnotSequence(p, out.knots, out.poles, t, p - s);
    }
  }
  a = snapToKnot(out.knots, a);
  b = snapToKnot(out.knots, b);
  // Knots: a repeated p+1 times, the refined knots strictly inside (a, b), b repeated p+1 times.
  // The first pole is the one whose index is (last index of knot a) − p.
  const long lastA = static_cast<long>(std::upper_bound(out.knots.begin(), out.knots.end(), a) - out.knots.begin()) - 1;
  BSplineCurve<Dim> r;
  r.degree = p;
  r.rational = c.rational;
  r.knots.assign(p + 1, a);
  for (double k : out.knots)
    if (k > a && k < b) r.knots.push_back(k);
  r.knots.insert(r.knots.end(), p + 1, b);
  const long nPoles = static_cast<long>(r.knots.size()) - p - 1;
  for (long j = 0; j < nPoles; ++j) r.poles.push_back(out.poles[lastA - p + j]);
  return r;
}

template <int Dim>
std::pair<BSplineCurve<Dim>, BSplineCurve<Dim>> splitCurve(const BSplineCurve<Dim>& c, double t) {
  if (!(t > c.firstParam() && t < c.lastParam())) throw std::invalid_argument("splitCurve: parameter outside the open range");
  return {restrictCurve(c, c.firstParam(), t), restrictCurve(c, t, c.lastParam())};
}

template <int Dim>
std::vector<BSplineCurve<Dim>> bezierSegments(const BSplineCurve<Dim>& c) {
  const auto ks = distinctKnots(c.knots);
  std::vector<BSplineCurve<Dim>> out;
  for (size_t i = 0; i + 1 < ks.size(); ++i) out.push_back(restrictCurve(c, ks[i], ks[i + 1]));
  return out;
}

template <int Dim>
BSplineCurve<Dim> elevateDegree(const BSplineCurve<Dim>& c, int t) {
  if (t <= 0) return c;
  // Elevate every Bézier segment (NURBS Book Eq. 5.36) and join them in C0 form (interior
  // knots of multiplicity p + t); the curve keeps its continuity, so each interior knot can
  // then be removed down to multiplicity m + t, m its original multiplicity (A5.8).
  const auto segs = bezierSegments(c);
  const int p = c.degree + t;
  BSplineCurve<Dim> r;
  r.degree = p;
  r.rational = c.rational;
  const auto ks = distinctKnots(c.knots);
  for (int i = 0; i <= p; ++i) r.knots.push_back(ks.front());
  for (size_t s = 0; s < segs.size(); ++s) {
    const auto e = elevateBezier(segs[s].poles, t);
    const size_t start = (s == 0) ? 0 : 1;  // shared end pole with the previous segment
    for (size_t i = start; i < e.size(); ++i) r.poles.push_back(e[i]);
    const int mult = (s + 1 < segs.size()) ? p : p + 1;
    for (int i = 0; i < mult; ++i) r.knots.push_back(ks[s + 1]);
  }
  // Remove interior knots down to multiplicity m + t (exact up to rounding: NURBS Book A5.8).
  for (size_t s = 1; s + 1 < ks.size(); ++s) {
    const int m = knotMultiplicity(c.knots, ks[s]);
    removeKnotSequence(p, r.knots, r.poles, ks[s], p - (m + t));
  }
  return r;
}

template <int Dim>
BSplineCurve<Dim> joinCurves(const std::vector<BSplineCurve<Dim>>& parts, const std::vector<double>& b) {
  BSplineCurve<Dim> r;
  r.degree = parts[0].degree;
  const int p = r.degree;
  r.knots.assign(p + 1, b.front());
  for (size_t k = 0; k < parts.size(); ++k) {
    const auto& c = parts[k];
    const double c0 = c.firstParam(), c1 = c.lastParam();
    for (size_t i = p + 1; i + p + 1 < c.knots.size(); ++i)
      r.knots.push_back(b[k] + (b[k + 1] - b[k]) * (c.knots[i] - c0) / (c1 - c0));
    r.knots.insert(r.knots.end(), k + 1 < parts.size() ? p : p + 1, b[k + 1]);
    const double scale = k == 0 ? 1.0 : r.poles.back()[Dim] / c.poles.front()[Dim];
    for (size_t i = (k == 0 ? 0 : 1); i < c.poles.size(); ++i) r.poles.push_back(c.poles[i] * scale);
    r.rational = r.rational || c.rational;
  }
  return r;
}

template <int Dim>
BSplineCurve<Dim> reparameterize(const BSplineCurve<Dim>& c, double a, double b) {
  BSplineCurve<Dim> r = c;
  const double t0 = c.firstParam(), t1 = c.lastParam();
  for (auto& k : r.knots) k = a + (k - t0) * (b - a) / (t1 - t0);
  r.knots.front() = a;
  r.knots.back() = b;
  for (int i = 0; i <= c.degree; ++i) {
    r.knots[i] = a;
    r.knots[r.knots.size() - 1 - i] = b;
  }
  return r;
}

template <int Dim>
BSplineCurve<Dim> reverseCurve(const BSplineCurve<Dim>& c) {
  BSplineCurve<Dim> r = c;
  std::reverse(r.poles.begin(), r.poles.end());
  const double s = c.firstParam() + c.lastParam();
  for (size_t i = 0; i < c.knots.size(); ++i) r.knots[i] = s - c.knots[c.knots.size() - 1 - i];
  return r;
}

#define SV_INSTANTIATE_CURVE(D)                                                                          \
  template struct BSplineCurve<D>;                                                                       \
  template BSplineCurve<D> insertKnot(const BSplineCurve<D>&, double, int);                              \
  template std::pair<BSplineCurve<D>, BSplineCurve<D>> splitCurve(const BSplineCurve<D>&, double);       \
  template std::vector<BSplineCurve<D>> bezierSegments(const BSplineCurve<D>&);                          \
  template BSplineCurve<D> elevateDegree(const BSplineCurve<D>&, int);                                   \
  template BSplineCurve<D> restrictCurve(const BSplineCurve<D>&, double, double);                        \
  template BSplineCurve<D> reparameterize(const BSplineCurve<D>&, double, double);                       \
  template BSplineCurve<D> reverseCurve(const BSplineCurve<D>&);                                         \
  template BSplineCurve<D> joinCurves(const std::vector<BSplineCurve<D>>&, const std::vector<double>&);
SV_INSTANTIATE_CURVE(1)
SV_INSTANTIATE_CURVE(2)
SV_INSTANTIATE_CURVE(3)
#undef SV_INSTANTIATE_CURVE

}  // namespace sv
