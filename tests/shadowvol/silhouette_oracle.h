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

/// Dense polyline of a 3D curve: n + 1 evenly spaced parameters plus every distinct interior
/// knot, so that the curve's corners are vertices. A silhouette has genuine corners where it
/// turns from the interior onto a crease (a C0 knot line) or crosses a knot line on which the
/// normal is only C0 (a simple knot of a degree-2 direction); the output curves have a knot of
/// full multiplicity there. Evenly spaced samples alone cut such a corner by up to
/// spacing·sin(angle)/2: zero-set points next to it, within 1e-7·diag of the curve, measured
/// 1.05e-5 to 4.1e-5·diag from the polyline (seeds 149, 187, 188, 220, 335, 359, 431, 457, 758,
/// 880, 923, 952 of SilhouetteStress.ThousandSeededFaces). Between vertices the polyline lies
/// inside the curve's chords, so it can only overstate distances to the curve.
inline std::vector<glm::dvec3> densePolyline(const Curve3& c, int n) {
  const double a = c.firstParam(), b = c.lastParam();
  std::vector<double> t;
  for (int k = 0; k <= n; ++k) t.push_back(a + (b - a) * k / n);
  for (double k : c.knots)
    if (k > a && k < b) t.push_back(k);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  std::vector<glm::dvec3> p;
  for (double x : t) p.push_back(c.eval(x));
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

/// Levenberg–Marquardt damping of the foot's Gauss–Newton steps, relative to |Su|² + |Sv|².
inline constexpr double kFootDamping = 1e-6;

/// Distance from a point X (with a starting guess uv for its foot) to the true zero set: the
/// foot is found by a damped Gauss–Newton closest point on the surface, then Newton with a
/// finite-difference gradient walks along the surface onto V̂·n̂ = 0. Independent of the solver.
/// The damping matters where the face nearly folds (Su nearly ∥ Sv): random seed 837 of
/// SilhouetteStress has |n| = 6e-5·|Su||Sv| near its curve, where undamped steps slid the foot
/// 4e-6 along (u, v) while moving S by 7e-12, and curve points within 1e-10·diag of the zero
/// set of V·n (Newton on it from their own (u, v)) measured 3e-7 to 0.045·diag.
inline double distanceToZeroSet(const BSplineSurface& s, const Light& L, const glm::dvec3& X, glm::dvec2 uv) {
  auto clampUV = [&](glm::dvec2 p) {
    return glm::dvec2(std::clamp(p.x, s.u0(), s.u1()), std::clamp(p.y, s.v0(), s.v1()));
  };
  uv = clampUV(uv);
  for (int it = 0; it < 20; ++it) {  // foot: minimise |S(uv) − X|²
    const SurfaceDerivs D = s.derivs(uv.x, uv.y);
    const glm::dvec3 r = D.S - X;
    // Levenberg–Marquardt damping: the same closest point where it is well defined, but
    // where the face folds (Su nearly ∥ Sv) X is about as close to S along a whole stretch
    // of (u, v), and an undamped step slides along it far from the start.
    const double lm = kFootDamping * (glm::dot(D.Su, D.Su) + glm::dot(D.Sv, D.Sv));
    const double a = glm::dot(D.Su, D.Su) + lm, b = glm::dot(D.Su, D.Sv), c = glm::dot(D.Sv, D.Sv) + lm;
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
