#pragma once
/// The dense-sampling oracle for silhouettes, independent of the solver: sign changes of
/// V̂·n̂ (per-point unit vectors, from the surface evaluator only) on a grid, refined by
/// bisection; and the distance of a 3D point to the true zero set.
#include <algorithm>
#include <cmath>
#include <vector>

#include "shadowvol/bspline_surface.h"
#include "shadowvol/normal_field.h"
#include "shadowvol/silhouette.h"

namespace sv::test {

/// Signed V̂·n̂ at (u, v); NaN where the normal vanishes (poles).
inline double signedResidual(const BSplineSurface& s, const Light& L, double u, double v) {
  const SurfaceDerivs D = s.derivs(u, v);
  const glm::dvec3 n = glm::cross(D.Su, D.Sv);
  const double ln = glm::length(n);
  if (ln <= 1e-9 * glm::length(D.Su) * glm::length(D.Sv) || ln == 0) return std::nan("");
  const glm::dvec3 V = L.kind == Light::Kind::Directional ? L.v : D.S - L.v;
  return glm::dot(V, n) / (ln * glm::length(V));
}

/// Oracle points: on every edge of an N×N grid where the sign changes, bisect to the zero.
inline std::vector<glm::dvec3> oraclePoints(const BSplineSurface& s, const Light& L, int N) {
  std::vector<double> f((N + 1) * (N + 1));
  auto U = [&](int i) { return s.u0() + (s.u1() - s.u0()) * i / N; };
  auto V = [&](int j) { return s.v0() + (s.v1() - s.v0()) * j / N; };
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j) f[i * (N + 1) + j] = signedResidual(s, L, U(i), V(j));
  std::vector<glm::dvec3> out;
  auto bisect = [&](glm::dvec2 a, glm::dvec2 b, double fa) {
    for (int it = 0; it < 60; ++it) {
      const glm::dvec2 m = 0.5 * (a + b);
      const double fm = signedResidual(s, L, m.x, m.y);
      if (std::isnan(fm)) return;
      if ((fm < 0) == (fa < 0)) a = m;
      else b = m;
    }
    out.push_back(s.eval(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)));
  };
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j) {
      const double a = f[i * (N + 1) + j];
      if (std::isnan(a)) continue;
      if (i < N) {
        const double b = f[(i + 1) * (N + 1) + j];
        if (!std::isnan(b) && ((a < 0) != (b < 0)) && a != 0 && b != 0) bisect({U(i), V(j)}, {U(i + 1), V(j)}, a);
      }
      if (j < N) {
        const double b = f[i * (N + 1) + j + 1];
        if (!std::isnan(b) && ((a < 0) != (b < 0)) && a != 0 && b != 0) bisect({U(i), V(j)}, {U(i), V(j + 1)}, a);
      }
    }
  return out;
}

/// Dense polyline of a 3D curve.
inline std::vector<glm::dvec3> densePolyline(const Curve3& c, int n) {
  std::vector<glm::dvec3> p;
  for (int k = 0; k <= n; ++k) p.push_back(c.eval(c.firstParam() + (c.lastParam() - c.firstParam()) * k / n));
  return p;
}

inline double distanceToPolyline(const glm::dvec3& x, const std::vector<glm::dvec3>& P) {
  double best = INFINITY;
  for (size_t k = 0; k + 1 < P.size(); ++k) {
    const glm::dvec3 ab = P[k + 1] - P[k];
    const double L2 = glm::dot(ab, ab);
    const double t = L2 > 0 ? std::clamp(glm::dot(x - P[k], ab) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, glm::length(x - (P[k] + t * ab)));
  }
  return best;
}

/// Distance from a point X (with a starting guess uv for its foot) to the true zero set: the
/// foot is found by Gauss–Newton closest point on the surface, then Newton with a
/// finite-difference gradient walks along the surface onto V̂·n̂ = 0. Independent of the solver.
inline double distanceToZeroSet(const BSplineSurface& s, const Light& L, const glm::dvec3& X, glm::dvec2 uv) {
  auto clampUV = [&](glm::dvec2 p) {
    return glm::dvec2(std::clamp(p.x, s.u0(), s.u1()), std::clamp(p.y, s.v0(), s.v1()));
  };
  uv = clampUV(uv);
  for (int it = 0; it < 20; ++it) {  // foot: minimise |S(uv) − X|²
    const SurfaceDerivs D = s.derivs(uv.x, uv.y);
    const glm::dvec3 r = D.S - X;
    const double a = glm::dot(D.Su, D.Su), b = glm::dot(D.Su, D.Sv), c = glm::dot(D.Sv, D.Sv);
    const double gu = glm::dot(r, D.Su), gv = glm::dot(r, D.Sv), det = a * c - b * b;
    if (det <= 0) break;
    uv = clampUV(uv - glm::dvec2((c * gu - b * gv) / det, (a * gv - b * gu) / det));
  }
  const double h = 1e-7 * std::max(s.u1() - s.u0(), s.v1() - s.v0());
  for (int it = 0; it < 30; ++it) {  // onto the zero set
    const double f = signedResidual(s, L, uv.x, uv.y);
    if (std::isnan(f) || f == 0) break;
    const double fu = (signedResidual(s, L, uv.x + h, uv.y) - signedResidual(s, L, uv.x - h, uv.y)) / (2 * h);
    const double fv = (signedResidual(s, L, uv.x, uv.y + h) - signedResidual(s, L, uv.x, uv.y - h)) / (2 * h);
    const double g2 = fu * fu + fv * fv;
    if (!(g2 > 0)) break;
    const glm::dvec2 step = (f / g2) * glm::dvec2(fu, fv);
    uv = clampUV(uv - step);
    if (glm::length(step) < 1e-16) break;
  }
  return glm::length(s.eval(uv.x, uv.y) - X);
}

}  // namespace sv::test
