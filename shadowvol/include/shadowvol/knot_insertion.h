#pragma once
/// \file knot_insertion.h
/// Knot insertion on a sequence of homogeneous control points of any type (NURBS Book A5.1),
/// shared by curves (one sequence) and surfaces (one sequence per row or column).
#include <vector>

#include "shadowvol/knots.h"

namespace sv {

/// Insert the knot t r times into the degree-p sequence (U, Pw), in place. The caller guarantees
/// that t lies strictly inside [U.front(), U.back()] and that its multiplicity after insertion
/// does not exceed p. Works on homogeneous points, so it is exact for rational curves too.
template <class P>
void insertKnotSequence(int p, std::vector<double>& U, std::vector<P>& Pw, double t, int r) {
  if (r <= 0) return;
  const int np = static_cast<int>(Pw.size()) - 1;
  const int k = findSpan(np, p, t, U);
  const int s = knotMultiplicity(U, t);
  // The span search returns the span right of an existing knot; A5.1 wants k with U[k] <= t < U[k+1].
  std::vector<double> UQ(U.size() + r);
  std::vector<P> Q(Pw.size() + r);
  // Load the new knot vector (A5.1).
  for (int i = 0; i <= k; ++i) UQ[i] = U[i];
  for (int i = 1; i <= r; ++i) UQ[k + i] = t;
  for (int i = k + 1; i < static_cast<int>(U.size()); ++i) UQ[i + r] = U[i];
  // Save the unaltered control points.
  for (int i = 0; i <= k - p; ++i) Q[i] = Pw[i];
  for (int i = k - s; i <= np; ++i) Q[i + r] = Pw[i];
  std::vector<P> R(p + 1);
  for (int i = 0; i <= p - s; ++i) R[i] = Pw[k - p + i];
  // Insert the knot r times, updating the affected points.
  int L = 0;
  for (int j = 1; j <= r; ++j) {
    L = k - p + j;
    for (int i = 0; i <= p - j - s; ++i) {
      const double alpha = (t - U[L + i]) / (U[i + k + 1] - U[L + i]);
      R[i] = alpha * R[i + 1] + (1.0 - alpha) * R[i];
    }
    Q[L] = R[0];
    Q[k + r - j - s] = R[p - j - s];
  }
  for (int i = L + 1; i < k - s; ++i) Q[i] = R[i - L];
  U.swap(UQ);
  Pw.swap(Q);
}

}  // namespace sv

#include <algorithm>
#include <cmath>

namespace sv {

namespace detail {
template <class P>
double pointDistance(const P& a, const P& b) {
  double s = 0;
  for (int k = 0; k < static_cast<int>(a.length()); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}
inline double pointDistance(double a, double b) { return std::abs(a - b); }
}  // namespace detail

/// Remove the knot u up to num times from (U, Pw) where that leaves the curve unchanged within
/// a relative rounding tolerance (NURBS Book A5.8). Used after degree elevation, where the
/// removal is exact in exact arithmetic. Returns how many times it was removed.
template <class P>
int removeKnotSequence(int p, std::vector<double>& U, std::vector<P>& Pw, double u, int num) {
  if (num <= 0) return 0;
  const int n = static_cast<int>(Pw.size()) - 1;
  const int m = n + p + 1;
  // r = last index of u, s = its multiplicity.
  int r = -1, s = 0;
  for (int i = 0; i <= m; ++i)
    if (U[i] == u) {
      r = i;
      ++s;
    }
  if (r < 0) return 0;
  double scale = 0;
  for (const auto& q : Pw) scale = std::max(scale, detail::pointDistance(q, q * 0.0));
  const double TOL = 1e-10 * std::max(1.0, scale);
  const int ord = p + 1;
  const int fout = (2 * r - s - p) / 2;
  int last = r - s, first = r - p;
  std::vector<P> temp(2 * p + 1);
  int t = 0;
  for (t = 0; t < num; ++t) {
    const int off = first - 1;
    temp[0] = Pw[off];
    temp[last + 1 - off] = Pw[last + 1];
    int i = first, j = last, ii = 1, jj = last - off;
    bool remflag = false;
    while (j - i > t) {
      const double alfi = (u - U[i]) / (U[i + ord + t] - U[i]);
      const double alfj = (u - U[j - t]) / (U[j + ord] - U[j - t]);
      temp[ii] = (Pw[i] - (1.0 - alfi) * temp[ii - 1]) / alfi;
      temp[jj] = (Pw[j] - alfj * temp[jj + 1]) / (1.0 - alfj);
      ++i;
      ++ii;
      --j;
      --jj;
    }
    if (j - i < t) {
      remflag = detail::pointDistance(temp[ii - 1], temp[jj + 1]) <= TOL;
    } else {
      const double alfi = (u - U[i]) / (U[i + ord + t] - U[i]);
      remflag = detail::pointDistance(Pw[i], alfi * temp[ii + t + 1] + (1.0 - alfi) * temp[ii - 1]) <= TOL;
    }
    if (!remflag) break;
    i = first;
    j = last;
    while (j - i > t) {
      Pw[i] = temp[i - off];
      Pw[j] = temp[j - off];
      ++i;
      --j;
    }
    --first;
    ++last;
  }
  if (t == 0) return 0;
  for (int k = r + 1; k <= m; ++k) U[k - t] = U[k];
  int j = fout, i = j;
  for (int k = 1; k < t; ++k) {
    if (k % 2 == 1) ++i;
    else --j;
  }
  for (int k = i + 1; k <= n; ++k) {
    Pw[j] = Pw[k];
    ++j;
  }
  U.resize(U.size() - t);
  Pw.resize(Pw.size() - t);
  return t;
}

}  // namespace sv
