#include "shadowvol/knots.h"

#include <algorithm>
#include <cmath>

#include "shadowvol/tolerances.h"

namespace sv {

int findSpan(int n, int p, double t, const std::vector<double>& U) {
  // Clamp, and map the end of the range to the last non-empty span (A2.1).
  if (t >= U[n + 1]) {
    int k = n;
    while (k > p && U[k] >= U[n + 1]) --k;
    return k;
  }
  if (t <= U[p]) {
    int k = p;
    while (k < n && U[k + 1] <= U[p]) ++k;
    return k;
  }
  // Binary search for U[k] <= t < U[k+1].
  int lo = p, hi = n + 1;
  int mid = (lo + hi) / 2;
  while (t < U[mid] || t >= U[mid + 1]) {
    if (t < U[mid]) hi = mid;
    else lo = mid;
    mid = (lo + hi) / 2;
  }
  return mid;
}

void basisDerivs(int k, double t, int p, int d, const std::vector<double>& U, std::vector<double>& ders) {
  // NURBS Book A2.3: basis functions and derivatives by the triangular table ndu.
  const int w = p + 1;
  ders.assign(static_cast<size_t>(d + 1) * w, 0.0);
  // Scratch space reused across calls (evaluation is the solver's inner loop).
  static thread_local std::vector<double> ndu, left, right, a;
  ndu.resize(static_cast<size_t>(w) * w);
  left.resize(w);
  right.resize(w);
  a.resize(2 * w);
  auto NDU = [&](int r, int c) -> double& { return ndu[static_cast<size_t>(r) * w + c]; };
  NDU(0, 0) = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[k + 1 - j];
    right[j] = U[k + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      NDU(j, r) = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const double temp = NDU(r, j - 1) / NDU(j, r);
      NDU(r, j) = saved + right[r + 1] * temp;  // upper triangle: basis functions
      saved = left[j - r] * temp;
    }
    NDU(j, j) = saved;
  }
  for (int j = 0; j <= p; ++j) ders[j] = NDU(j, p);
  const int dd = std::min(d, p);
  // Derivatives by the recurrence on differences of lower-degree functions.
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0] = 1.0;
    for (int kk = 1; kk <= dd; ++kk) {
      double dsum = 0.0;
      const int rk = r - kk, pk = p - kk;
      if (r >= kk) {
        a[s2 * w + 0] = a[s1 * w + 0] / NDU(pk + 1, rk);
        dsum = a[s2 * w + 0] * NDU(rk, pk);
      }
      const int j1 = (rk >= -1) ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? kk - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2 * w + j] = (a[s1 * w + j] - a[s1 * w + j - 1]) / NDU(pk + 1, rk + j);
        dsum += a[s2 * w + j] * NDU(rk + j, pk);
      }
      if (r <= pk) {
        a[s2 * w + kk] = -a[s1 * w + kk - 1] / NDU(pk + 1, r);
        dsum += a[s2 * w + kk] * NDU(r, pk);
      }
      ders[static_cast<size_t>(kk) * w + r] = dsum;
      std::swap(s1, s2);
    }
  }
  // Multiply by the factors p!/(p-k)!.
  double f = p;
  for (int kk = 1; kk <= dd; ++kk) {
    for (int j = 0; j <= p; ++j) ders[static_cast<size_t>(kk) * w + j] *= f;
    f *= (p - kk);
  }
}

bool isClampedKnotVector(const std::vector<double>& U, int p, int nPoles) {
  if (p < 0 || nPoles < p + 1) return false;
  if (static_cast<int>(U.size()) != nPoles + p + 1) return false;
  for (double x : U)
    if (!std::isfinite(x)) return false;
  for (size_t i = 1; i < U.size(); ++i)
    if (U[i] < U[i - 1]) return false;
  if (!(U.back() > U.front())) return false;
  for (int i = 1; i <= p; ++i)
    if (U[i] != U[0] || U[U.size() - 1 - i] != U.back()) return false;
  // No interior knot may have multiplicity above p (the basis would break apart).
  for (size_t i = p + 1; i + p + 1 < U.size(); ++i)
    if (U[i] > U.front() && U[i + p] == U[i] && U[i] < U.back()) return false;
  return true;
}

std::vector<double> distinctKnots(const std::vector<double>& U) {
  std::vector<double> out;
  const double eps = tol::kKnotEqual * std::max(1.0, std::abs(U.back() - U.front()));
  for (double x : U)
    if (out.empty() || x - out.back() > eps) out.push_back(x);
  return out;
}

int knotMultiplicity(const std::vector<double>& U, double t) {
  const double eps = tol::kKnotEqual * std::max(1.0, std::abs(U.back() - U.front()));
  int m = 0;
  for (double x : U)
    if (std::abs(x - t) <= eps) ++m;
  return m;
}

double snapToKnot(const std::vector<double>& U, double t) {
  const double eps = tol::kKnotEqual * std::max(1.0, std::abs(U.back() - U.front()));
  for (double x : U)
    if (std::abs(x - t) <= eps) return x;
  return t;
}

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  // Pascal's triangle up to n = 63, built once (the evaluators call this in inner loops).
  constexpr int kTable = 64;
  static const std::vector<double> table = [] {
    std::vector<double> t(kTable * kTable, 0.0);
    for (int a = 0; a < kTable; ++a) {
      t[a * kTable] = 1.0;
      for (int b = 1; b <= a; ++b) t[a * kTable + b] = t[(a - 1) * kTable + b - 1] + (b <= a - 1 ? t[(a - 1) * kTable + b] : 0.0);
    }
    return t;
  }();
  if (n < kTable) return table[n * kTable + k];
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return std::round(r);
}

}  // namespace sv
