#pragma once
/// Seeded random B-spline curves and surfaces for property tests (print the seed on failure).
#include <random>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/bspline_surface.h"

namespace sv::test {

/// A clamped knot vector with `spans` non-empty spans (random interior knots, some repeated
/// up to multiplicity p−1 to exercise reduced continuity) on [a, b].
inline std::vector<double> randomKnots(std::mt19937_64& rng, int p, int spans, double a, double b) {
  std::uniform_real_distribution<double> U01(0.0, 1.0);
  std::vector<double> inner;
  for (int i = 1; i < spans; ++i) inner.push_back(a + (b - a) * (i + 0.6 * (U01(rng) - 0.5)) / spans);
  std::vector<double> K(p + 1, a);
  for (double x : inner) {
    const int mult = (p > 1 && U01(rng) < 0.2) ? 2 : 1;
    for (int m = 0; m < std::min(mult, p); ++m) K.push_back(x);
  }
  K.insert(K.end(), p + 1, b);
  return K;
}

/// Random surface of degrees (p, q), with 1–3 spans per direction, rational when asked
/// (weights in [0.3, 3]).
inline BSplineSurface randomSurface(std::mt19937_64& rng, int p, int q, bool rational) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), W(0.3, 3.0);
  std::uniform_int_distribution<int> S(1, 3);
  const auto ku = randomKnots(rng, p, S(rng), 0.0, 1.0);
  const auto kv = randomKnots(rng, q, S(rng), -0.5, 2.0);
  const int nu = static_cast<int>(ku.size()) - p - 1, nv = static_cast<int>(kv.size()) - q - 1;
  std::vector<glm::dvec3> pts;
  std::vector<double> w;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      pts.emplace_back(i + 0.4 * U(rng), j + 0.4 * U(rng), U(rng));
      if (rational) w.push_back(W(rng));
    }
  return BSplineSurface::fromPoles(p, q, ku, kv, nu, nv, pts, w);
}

template <int Dim>
BSplineCurve<Dim> randomCurve(std::mt19937_64& rng, int p, bool rational) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), W(0.3, 3.0);
  std::uniform_int_distribution<int> S(1, 4);
  const auto k = randomKnots(rng, p, S(rng), 0.5, 3.0);
  const int n = static_cast<int>(k.size()) - p - 1;
  std::vector<typename BSplineCurve<Dim>::Point> pts;
  std::vector<double> w;
  for (int i = 0; i < n; ++i) {
    typename BSplineCurve<Dim>::Point P;
    for (int d = 0; d < Dim; ++d) P[d] = U(rng) + (d == 0 ? i : 0);
    pts.push_back(P);
    if (rational) w.push_back(W(rng));
  }
  return BSplineCurve<Dim>::fromPoles(p, k, pts, w);
}

}  // namespace sv::test
