#pragma once
/// Independent oracles for the core: the Cox–de Boor recursion evaluated naively, and
/// central finite differences. Nothing here shares code with the library's evaluators.
#include <cmath>
#include <vector>

#include "shadowvol/bspline_surface.h"

namespace sv::test {

/// N_{i,p}(t) by the Cox–de Boor recursion (half-open spans; t at the very end counts in the last).
inline double coxDeBoor(int i, int p, double t, const std::vector<double>& U) {
  if (p == 0) {
    const double last = U.back();
    if (t == last) {
      // The last non-empty span owns the end point.
      int k = static_cast<int>(U.size()) - 2;
      while (k > 0 && U[k] == last) --k;
      return i == k ? 1.0 : 0.0;
    }
    return (U[i] <= t && t < U[i + 1]) ? 1.0 : 0.0;
  }
  double a = 0, b = 0;
  if (U[i + p] > U[i]) a = (t - U[i]) / (U[i + p] - U[i]) * coxDeBoor(i, p - 1, t, U);
  if (U[i + p + 1] > U[i + 1]) b = (U[i + p + 1] - t) / (U[i + p + 1] - U[i + 1]) * coxDeBoor(i + 1, p - 1, t, U);
  return a + b;
}

/// S(u, v) as Σ N_i(u) N_j(v) w_ij P_ij / Σ N_i(u) N_j(v) w_ij.
inline glm::dvec3 naiveEval(const BSplineSurface& s, double u, double v) {
  glm::dvec4 acc(0.0);
  for (int i = 0; i < s.nu; ++i) {
    const double Ni = coxDeBoor(i, s.degreeU, u, s.knotsU);
    if (Ni == 0) continue;
    for (int j = 0; j < s.nv; ++j) acc += Ni * coxDeBoor(j, s.degreeV, v, s.knotsV) * s.hpole(i, j);
  }
  return glm::dvec3(acc) / acc.w;
}

}  // namespace sv::test
