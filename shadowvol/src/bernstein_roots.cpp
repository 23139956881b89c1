#include "shadowvol/bernstein_roots.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sv {

namespace {

/// Split ratio off the middle, so that roots at "nice" parameters (0.5, knots) never fall
/// exactly on a split point and vanish from both halves.
constexpr double kSplitRatio = 0.5123456789;
constexpr int kMaxNewton = 80;
/// Subdivision depth and total steps of one isolation (work bounds; the undecided rest is
/// resolved by the signs around it).
constexpr int kMaxDepth = 200;
constexpr long kMaxIsolationSteps = 20000;

/// Scratch of de Casteljau's triangle: on the stack up to this many coefficients (the
/// polynomials of the renderer's crossings and most of the solver's), else on the heap.
constexpr size_t kStackCoefficients = 64;

/// de Casteljau on c[0..n) at s, the triangle built in t (n entries, overwritten).
double deCasteljauIn(const double* c, size_t n, double s, double* t) {
  std::copy(c, c + n, t);
  for (size_t r = 1; r < n; ++r)
    for (size_t i = 0; i + r < n; ++i) t[i] = (1 - s) * t[i] + s * t[i + 1];
  return t[0];
}

double deCasteljau(const std::vector<double>& c, double s) {
  if (c.size() <= kStackCoefficients) {
    double t[kStackCoefficients];
    return deCasteljauIn(c.data(), c.size(), s, t);
  }
  std::vector<double> t(c.size());
  return deCasteljauIn(c.data(), c.size(), s, t.data());
}

double deCasteljauDeriv(const std::vector<double>& c, double s) {
  const int n = static_cast<int>(c.size()) - 1;
  if (n == 0) return 0.0;
  if (static_cast<size_t>(n) <= kStackCoefficients) {
    double d[kStackCoefficients], t[kStackCoefficients];
    for (int i = 0; i < n; ++i) d[i] = n * (c[i + 1] - c[i]);
    return deCasteljauIn(d, n, s, t);
  }
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = n * (c[i + 1] - c[i]);
  return deCasteljau(d, s);
}

void split(const std::vector<double>& c, double s, std::vector<double>& L, std::vector<double>& R) {
  const size_t n = c.size();
  thread_local std::vector<double> t;
  t.assign(c.begin(), c.end());
  L.resize(n);
  R.resize(n);
  L[0] = t[0];
  R[n - 1] = t[n - 1];
  for (size_t r = 1; r < n; ++r) {
    for (size_t i = 0; i + r < n; ++i) t[i] = (1 - s) * t[i] + s * t[i + 1];
    L[r] = t[0];
    R[n - 1 - r] = t[n - 1 - r];
  }
}

/// The single root of c on [0, 1] (c(0), c(1) of opposite strict sign) by Newton safeguarded
/// with bisection.
double bracketedRoot(const std::vector<double>& c, double stol) {
  double lo = 0, hi = 1;
  const double flo = c.front();
  double s = flo / (flo - c.back());  // secant start
  for (int it = 0; it < kMaxNewton && hi - lo > stol; ++it) {
    const double f = deCasteljau(c, s);
    if (f == 0) return s;
    if ((f < 0) == (flo < 0)) lo = s;
    else hi = s;
    const double d = deCasteljauDeriv(c, s);
    double next = (d != 0) ? s - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) < 0.25 * stol) return next;
    s = next;
  }
  return 0.5 * (lo + hi);
}

struct Isolation {
  double ptol = 0;
  std::vector<double> roots;
  std::vector<std::pair<double, double>> undecided;  ///< intervals where f is within its error of 0
  long budget = 0;
};

void isolate(const std::vector<double>& c, const std::vector<double>& e, double lo, double hi, int depth, Isolation& iso) {
  // All coefficients certainly of one sign: no root (convex hull property).
  bool pos = true, neg = true, zero = true;
  for (size_t i = 0; i < c.size(); ++i) {
    pos = pos && c[i] > e[i];
    neg = neg && c[i] < -e[i];
    zero = zero && std::abs(c[i]) <= e[i];
  }
  if (pos || neg) return;
  // Every coefficient within its error of zero: f is indistinguishable from 0 here. Subdividing
  // would not tell more (and would never end on a flat stretch); the signs beyond decide.
  if (zero || --iso.budget <= 0) {
    iso.undecided.emplace_back(lo, hi);
    return;
  }
  const double f0 = c.front(), f1 = c.back();
  // Count sign variations of the coefficients (Descartes' rule in Bernstein form).
  int var = 0;
  double prev = 0;
  for (double x : c) {
    if (x == 0) continue;
    if (prev != 0 && (x < 0) != (prev < 0)) ++var;
    prev = x;
  }
  const bool opposite = (f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0);
  if (var == 1 && opposite) {
    iso.roots.push_back(lo + (hi - lo) * bracketedRoot(c, iso.ptol / (hi - lo)));
    return;
  }
  if (hi - lo <= iso.ptol || depth > kMaxDepth) {
    if (opposite) iso.roots.push_back(0.5 * (lo + hi));
    return;
  }
  std::vector<double> L, R, EL, ER;
  split(c, kSplitRatio, L, R);
  split(e, kSplitRatio, EL, ER);
  const double mid = lo + kSplitRatio * (hi - lo);
  isolate(L, EL, lo, mid, depth + 1, iso);
  isolate(R, ER, mid, hi, depth + 1, iso);
}

}  // namespace

double Bernstein1::evalLocal(double s) const { return deCasteljau(c, s); }
double Bernstein1::derivLocal(double s) const { return deCasteljauDeriv(c, s); }

std::vector<double> signChangeRoots(const Bernstein1& f, double paramTol) {
  if (f.c.empty()) return {};
  std::vector<double> e = f.err;
  e.resize(f.c.size(), 0.0);
  Isolation iso;
  iso.ptol = paramTol;
  iso.budget = kMaxIsolationSteps;
  isolate(f.c, e, 0.0, 1.0, 0, iso);
  // Undecided stretches, merged where they touch: a sign change across one (the signs of f
  // just beyond it differ) is one root, at its middle.
  std::sort(iso.undecided.begin(), iso.undecided.end());
  const double emax = *std::max_element(e.begin(), e.end());
  auto signAt = [&](double s) {
    const double v = deCasteljau(f.c, s);
    return v > emax ? 1 : v < -emax ? -1 : 0;
  };
  for (size_t k = 0; k < iso.undecided.size();) {
    double a = iso.undecided[k].first, b = iso.undecided[k].second;
    size_t m = k + 1;
    while (m < iso.undecided.size() && iso.undecided[m].first <= b + paramTol) b = std::max(b, iso.undecided[m++].second);
    k = m;
    if (a <= 0 || b >= 1) continue;  // a stretch at an end changes no interior sign
    // The nearest decided signs on either side, looking outward in growing steps.
    int sl = 0, sr = 0;
    for (double d = std::max(b - a, paramTol); sl == 0 && a - d > -d; d *= 2) sl = signAt(std::max(a - d, 0.0));
    for (double d = std::max(b - a, paramTol); sr == 0 && b + d < 1 + d; d *= 2) sr = signAt(std::min(b + d, 1.0));
    if (sl != 0 && sr != 0 && sl != sr) iso.roots.push_back(0.5 * (a + b));
  }
  std::sort(iso.roots.begin(), iso.roots.end());
  std::vector<double> out;
  for (double t : iso.roots) out.push_back(f.a + t * (f.b - f.a));
  return out;
}

std::vector<double> bernsteinProduct(const std::vector<double>& a, const std::vector<double>& b) {
  // C(n, 0..n) by the multiplicative recurrence (exact to rounding; finite up to n ≈ 1000).
  auto row = [](int n) {
    std::vector<double> r(static_cast<size_t>(n) + 1, 1.0);
    for (int k = 0; k < n; ++k) r[k + 1] = r[k] * (n - k) / (k + 1);
    return r;
  };
  const int m = static_cast<int>(a.size()) - 1, n = static_cast<int>(b.size()) - 1;
  const std::vector<double> Cm = row(m), Cn = row(n), Cmn = row(m + n);
  std::vector<double> ai(a.size()), c(static_cast<size_t>(m + n + 1), 0.0);
  for (int i = 0; i <= m; ++i) ai[i] = Cm[i] * a[i];
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) c[i + j] += ai[i] * (Cn[j] * b[j]);
  for (int k = 0; k <= m + n; ++k) c[k] /= Cmn[k];
  return c;
}

}  // namespace sv
