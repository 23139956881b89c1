#pragma once
/// \file bezier_elevate.h
/// Degree elevation of a Bézier control polygon (NURBS Book Eq. 5.36), for any point type.
#include <vector>

#include "shadowvol/knots.h"

namespace sv {

/// Control points of the same Bézier curve written with degree p + t, where p = P.size() − 1.
template <class T>
std::vector<T> elevateBezier(const std::vector<T>& P, int t) {
  const int p = static_cast<int>(P.size()) - 1;
  std::vector<T> Q(p + t + 1);
  for (int i = 0; i <= p + t; ++i) {
    T acc = P[0] * 0.0;
    const int jlo = std::max(0, i - t), jhi = std::min(p, i);
    for (int j = jlo; j <= jhi; ++j) acc += (binomial(p, j) * binomial(t, i - j) / binomial(p + t, i)) * P[j];
    Q[i] = acc;
  }
  return Q;
}

}  // namespace sv
