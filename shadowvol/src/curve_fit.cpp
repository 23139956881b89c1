#include "shadowvol/curve_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shadowvol/knots.h"

namespace sv {

std::vector<double> averagedKnots(const std::vector<double>& t, int p, int n) {
  const int m = static_cast<int>(t.size()) - 1;
  std::vector<double> U(p + 1, t.front());
  const int inner = n - p - 1;
  if (inner > 0) {
    if (n == m + 1) {
      // Interpolation: averaging of p consecutive parameters (Eq. 9.8).
      for (int j = 1; j <= inner; ++j) {
        double s = 0;
        for (int i = j; i < j + p; ++i) s += t[i];
        U.push_back(s / p);
      }
    } else {
      const double d = static_cast<double>(m + 1) / (n - p);
      for (int j = 1; j <= inner; ++j) {
        const int i = static_cast<int>(j * d);
        const double a = j * d - i;
        U.push_back((1 - a) * t[i - 1] + a * t[i]);
      }
    }
  }
  U.insert(U.end(), p + 1, t.back());
  return U;
}

namespace {

/// Solve the symmetric positive definite band system M x = b (lower band of half-width w
/// stored as M[i][k] = M(i, i−k)), by band Cholesky. Each right-hand side column separately.
template <class V>
void solveBand(std::vector<std::vector<double>>& M, int w, std::vector<V>& b) {
  const int n = static_cast<int>(M.size());
  for (int i = 0; i < n; ++i) {
    for (int k = std::min(w, i); k >= 0; --k) {
      const int j = i - k;  // entry (i, j)
      double s = M[i][k];
      for (int l = 1; l <= w; ++l) {
        const int c = j - l;
        if (c < 0 || i - c > w) continue;
        s -= M[i][i - c] * M[j][j - c];
      }
      if (k == 0) {
        M[i][0] = std::sqrt(std::max(s, 1e-300));
      } else {
        M[i][k] = s / M[j][0];
      }
    }
  }
  // Forward: L y = b.
  for (int i = 0; i < n; ++i) {
    V s = b[i];
    for (int k = 1; k <= std::min(w, i); ++k) s -= M[i][k] * b[i - k];
    b[i] = s / M[i][0];
  }
  // Back: Lᵀ x = y.
  for (int i = n - 1; i >= 0; --i) {
    V s = b[i];
    for (int k = 1; k <= w && i + k < n; ++k) s -= M[i + k][k] * b[i + k];
    b[i] = s / M[i][0];
  }
}

}  // namespace

template <class Pt>
std::vector<Pt> fitLeastSquaresPoles(const std::vector<Pt>& pts, const std::vector<double>& t, int p,
                                     const std::vector<double>& U, const std::vector<double>& rowWeight) {
  const int n = static_cast<int>(U.size()) - p - 1;  // poles
  const int m = static_cast<int>(pts.size()) - 1;
  if (n < 2 || n > m + 1) throw std::invalid_argument("fitLeastSquares: bad pole count");
  std::vector<Pt> P(n);
  P[0] = pts.front();
  P[n - 1] = pts.back();
  if (n > 2) {
    // Normal equations for the inner poles 1..n−2 (NURBS Book Eq. 9.63–9.67), each data row
    // weighted by rowWeight[k]².
    const int ni = n - 2;
    std::vector<std::vector<double>> M(ni, std::vector<double>(p + 1, 0.0));
    std::vector<Pt> rhs(ni, pts[0] * 0.0);
    std::vector<double> N;
    for (int k = 1; k < m; ++k) {
      const int span = findSpan(n - 1, p, t[k], U);
      basisDerivs(span, t[k], p, 0, U, N);
      const double w2 = rowWeight.empty() ? 1.0 : rowWeight[k] * rowWeight[k];
      // Residual of the data after the fixed end poles.
      Pt r = pts[k];
      for (int j = 0; j <= p; ++j) {
        const int idx = span - p + j;
        if (idx == 0) r -= N[j] * P[0];
        if (idx == n - 1) r -= N[j] * P[n - 1];
      }
      for (int a = 0; a <= p; ++a) {
        const int ia = span - p + a - 1;  // inner index
        if (ia < 0 || ia >= ni) continue;
        rhs[ia] += (w2 * N[a]) * r;
        for (int b = 0; b <= a; ++b) {
          const int ib = span - p + b - 1;
          if (ib < 0 || ib >= ni) continue;
          M[ia][ia - ib] += w2 * N[a] * N[b];
        }
      }
    }
    solveBand(M, p, rhs);
    for (int i = 0; i < ni; ++i) P[i + 1] = rhs[i];
  }
  return P;
}

template <int Dim>
BSplineCurve<Dim> fitLeastSquares(const std::vector<glm::vec<Dim, double>>& pts, const std::vector<double>& t, int p,
                                  const std::vector<double>& U) {
  return BSplineCurve<Dim>::fromPoles(p, U, fitLeastSquaresPoles(pts, t, p, U));
}

template <int Dim>
std::vector<double> chordParams(const std::vector<glm::vec<Dim, double>>& pts) {
  std::vector<double> t(pts.size(), 0.0);
  for (size_t k = 1; k < pts.size(); ++k) t[k] = t[k - 1] + glm::length(pts[k] - pts[k - 1]);
  const double L = t.back();
  for (size_t k = 0; k < t.size(); ++k) t[k] = (L > 0) ? t[k] / L : static_cast<double>(k) / std::max<size_t>(1, t.size() - 1);
  t.back() = 1.0;
  return t;
}

template BSplineCurve<2> fitLeastSquares<2>(const std::vector<glm::dvec2>&, const std::vector<double>&, int, const std::vector<double>&);
template BSplineCurve<3> fitLeastSquares<3>(const std::vector<glm::dvec3>&, const std::vector<double>&, int, const std::vector<double>&);
template std::vector<glm::dvec4> fitLeastSquaresPoles<glm::dvec4>(const std::vector<glm::dvec4>&, const std::vector<double>&, int, const std::vector<double>&, const std::vector<double>&);
template std::vector<double> chordParams<2>(const std::vector<glm::dvec2>&);
template std::vector<double> chordParams<3>(const std::vector<glm::dvec3>&);

}  // namespace sv
