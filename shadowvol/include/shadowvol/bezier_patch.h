#pragma once
/// \file bezier_patch.h
/// Tensor-product polynomial fields in Bernstein form, with the exact symbolic operations the
/// silhouette solver needs: derivative, product (scalar, dot, cross), sum, subdivision.
/// T is double (scalar field), glm::dvec3 (vector field) or glm::dvec4 (homogeneous points).
#include <glm/glm.hpp>
#include <cassert>
#include <utility>
#include <vector>

#include "shadowvol/bezier_elevate.h"
#include "shadowvol/knots.h"

namespace sv {

/// A Bézier patch of degrees (du, dv) over the parameter rectangle [u0, u1] × [v0, v1]:
/// F(u, v) = Σ c_ij B_i^du(s) B_j^dv(t), s = (u − u0)/(u1 − u0), t = (v − v0)/(v1 − v0).
template <class T>
struct BezierPatch {
  int du = 0, dv = 0;
  std::vector<T> c;  ///< (du+1)·(dv+1) coefficients, c[i·(dv+1) + j]
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;

  BezierPatch() = default;
  BezierPatch(int du_, int dv_, const T& fill = T(0.0)) : du(du_), dv(dv_), c(static_cast<size_t>(du_ + 1) * (dv_ + 1), fill) {}

  T& at(int i, int j) { return c[static_cast<size_t>(i) * (dv + 1) + j]; }
  const T& at(int i, int j) const { return c[static_cast<size_t>(i) * (dv + 1) + j]; }
  void setDomain(double a, double b, double e, double f) { u0 = a; u1 = b; v0 = e; v1 = f; }

  /// Value at local parameters (s, t) ∈ [0,1]² by de Casteljau (stable for high degree).
  T evalLocal(double s, double t) const {
    std::vector<T> row(du + 1), col(dv + 1);
    for (int i = 0; i <= du; ++i) {
      for (int j = 0; j <= dv; ++j) col[j] = at(i, j);
      for (int r = 1; r <= dv; ++r)
        for (int j = 0; j <= dv - r; ++j) col[j] = (1.0 - t) * col[j] + t * col[j + 1];
      row[i] = col[0];
    }
    for (int r = 1; r <= du; ++r)
      for (int i = 0; i <= du - r; ++i) row[i] = (1.0 - s) * row[i] + s * row[i + 1];
    return row[0];
  }
  /// Value at surface parameters (u, v).
  T eval(double u, double v) const { return evalLocal((u - u0) / (u1 - u0), (v - v0) / (v1 - v0)); }
};

/// ∂F/∂u in surface parameters: degree du − 1 (a constant zero patch when du = 0).
template <class T>
BezierPatch<T> derivU(const BezierPatch<T>& F) {
  if (F.du == 0) {
    BezierPatch<T> Z(0, F.dv, F.c[0] * 0.0);
    Z.setDomain(F.u0, F.u1, F.v0, F.v1);
    return Z;
  }
  BezierPatch<T> D(F.du - 1, F.dv);
  D.setDomain(F.u0, F.u1, F.v0, F.v1);
  const double k = F.du / (F.u1 - F.u0);
  for (int i = 0; i < F.du; ++i)
    for (int j = 0; j <= F.dv; ++j) D.at(i, j) = k * (F.at(i + 1, j) - F.at(i, j));
  return D;
}

/// ∂F/∂v in surface parameters.
template <class T>
BezierPatch<T> derivV(const BezierPatch<T>& F) {
  if (F.dv == 0) {
    BezierPatch<T> Z(F.du, 0, F.c[0] * 0.0);
    Z.setDomain(F.u0, F.u1, F.v0, F.v1);
    return Z;
  }
  BezierPatch<T> D(F.du, F.dv - 1);
  D.setDomain(F.u0, F.u1, F.v0, F.v1);
  const double k = F.dv / (F.v1 - F.v0);
  for (int i = 0; i <= F.du; ++i)
    for (int j = 0; j < F.dv; ++j) D.at(i, j) = k * (F.at(i, j + 1) - F.at(i, j));
  return D;
}

/// The same field with degrees raised by (tu, tv) (exact).
template <class T>
BezierPatch<T> elevate(const BezierPatch<T>& F, int tu, int tv) {
  BezierPatch<T> R = F;
  if (tu > 0) {
    BezierPatch<T> E(F.du + tu, F.dv);
    E.setDomain(F.u0, F.u1, F.v0, F.v1);
    std::vector<T> col(F.du + 1);
    for (int j = 0; j <= F.dv; ++j) {
      for (int i = 0; i <= F.du; ++i) col[i] = F.at(i, j);
      const auto e = elevateBezier(col, tu);
      for (int i = 0; i <= E.du; ++i) E.at(i, j) = e[i];
    }
    R = E;
  }
  if (tv > 0) {
    BezierPatch<T> E(R.du, R.dv + tv);
    E.setDomain(R.u0, R.u1, R.v0, R.v1);
    std::vector<T> row(R.dv + 1);
    for (int i = 0; i <= R.du; ++i) {
      for (int j = 0; j <= R.dv; ++j) row[j] = R.at(i, j);
      const auto e = elevateBezier(row, tv);
      for (int j = 0; j <= E.dv; ++j) E.at(i, j) = e[j];
    }
    R = E;
  }
  return R;
}

/// Product of two patches over the same domain with a bilinear operation op (scalar product,
/// dot, cross, scalar × vector): (A ∘ B) has degree (A.du + B.du, A.dv + B.dv) and coefficients
/// c_kl = Σ C(m,i)C(m',k−i)/C(m+m',k) · C(n,j)C(n',l−j)/C(n+n',l) · op(a_ij, b_(k−i)(l−j)).
template <class A, class B, class Op>
auto product(const BezierPatch<A>& Fa, const BezierPatch<B>& Fb, Op op) -> BezierPatch<decltype(op(Fa.c[0], Fb.c[0]))> {
  using R = decltype(op(Fa.c[0], Fb.c[0]));
  const int du = Fa.du + Fb.du, dv = Fa.dv + Fb.dv;
  BezierPatch<R> P(du, dv, op(Fa.c[0], Fb.c[0]) * 0.0);
  P.setDomain(Fa.u0, Fa.u1, Fa.v0, Fa.v1);
  // Binomial weights per direction, computed once.
  std::vector<double> cu(static_cast<size_t>(Fa.du + 1) * (Fb.du + 1)), cv(static_cast<size_t>(Fa.dv + 1) * (Fb.dv + 1));
  for (int i = 0; i <= Fa.du; ++i)
    for (int k = 0; k <= Fb.du; ++k)
      cu[static_cast<size_t>(i) * (Fb.du + 1) + k] = binomial(Fa.du, i) * binomial(Fb.du, k) / binomial(du, i + k);
  for (int j = 0; j <= Fa.dv; ++j)
    for (int l = 0; l <= Fb.dv; ++l)
      cv[static_cast<size_t>(j) * (Fb.dv + 1) + l] = binomial(Fa.dv, j) * binomial(Fb.dv, l) / binomial(dv, j + l);
  for (int i = 0; i <= Fa.du; ++i)
    for (int j = 0; j <= Fa.dv; ++j)
      for (int k = 0; k <= Fb.du; ++k)
        for (int l = 0; l <= Fb.dv; ++l)
          P.at(i + k, j + l) += (cu[static_cast<size_t>(i) * (Fb.du + 1) + k] * cv[static_cast<size_t>(j) * (Fb.dv + 1) + l]) *
                                op(Fa.at(i, j), Fb.at(k, l));
  return P;
}

/// Dot product of vector fields: a scalar field.
inline BezierPatch<double> dot(const BezierPatch<glm::dvec3>& a, const BezierPatch<glm::dvec3>& b) {
  return product(a, b, [](const glm::dvec3& x, const glm::dvec3& y) { return glm::dot(x, y); });
}
/// Cross product of vector fields.
inline BezierPatch<glm::dvec3> cross(const BezierPatch<glm::dvec3>& a, const BezierPatch<glm::dvec3>& b) {
  return product(a, b, [](const glm::dvec3& x, const glm::dvec3& y) { return glm::cross(x, y); });
}
/// Scalar field times vector field.
inline BezierPatch<glm::dvec3> scale(const BezierPatch<double>& a, const BezierPatch<glm::dvec3>& b) {
  return product(a, b, [](double x, const glm::dvec3& y) { return x * y; });
}
/// Product of scalar fields.
inline BezierPatch<double> multiply(const BezierPatch<double>& a, const BezierPatch<double>& b) {
  return product(a, b, [](double x, double y) { return x * y; });
}

/// Sum of two fields over the same domain (the lower-degree one is elevated first).
template <class T>
BezierPatch<T> add(const BezierPatch<T>& a, const BezierPatch<T>& b, double sb = 1.0) {
  const int du = std::max(a.du, b.du), dv = std::max(a.dv, b.dv);
  const BezierPatch<T> A = elevate(a, du - a.du, dv - a.dv), Bp = elevate(b, du - b.du, dv - b.dv);
  BezierPatch<T> R = A;
  for (size_t k = 0; k < R.c.size(); ++k) R.c[k] = A.c[k] + sb * Bp.c[k];
  return R;
}

/// Component k of a vector or homogeneous patch as a scalar field.
template <class T>
BezierPatch<double> component(const BezierPatch<T>& F, int k) {
  BezierPatch<double> R(F.du, F.dv);
  R.setDomain(F.u0, F.u1, F.v0, F.v1);
  for (size_t i = 0; i < F.c.size(); ++i) R.c[i] = F.c[i][k];
  return R;
}

/// Split at local s ∈ (0,1) along u by de Casteljau: the two halves, exact.
template <class T>
std::pair<BezierPatch<T>, BezierPatch<T>> splitU(const BezierPatch<T>& F, double s) {
  BezierPatch<T> L(F.du, F.dv), R(F.du, F.dv);
  const double um = F.u0 + s * (F.u1 - F.u0);
  L.setDomain(F.u0, um, F.v0, F.v1);
  R.setDomain(um, F.u1, F.v0, F.v1);
  std::vector<T> col(F.du + 1);
  for (int j = 0; j <= F.dv; ++j) {
    for (int i = 0; i <= F.du; ++i) col[i] = F.at(i, j);
    L.at(0, j) = col[0];
    R.at(F.du, j) = col[F.du];
    for (int r = 1; r <= F.du; ++r) {
      for (int i = 0; i <= F.du - r; ++i) col[i] = (1.0 - s) * col[i] + s * col[i + 1];
      L.at(r, j) = col[0];
      R.at(F.du - r, j) = col[F.du - r];
    }
  }
  return {L, R};
}

/// Split at local t ∈ (0,1) along v.
template <class T>
std::pair<BezierPatch<T>, BezierPatch<T>> splitV(const BezierPatch<T>& F, double t) {
  BezierPatch<T> L(F.du, F.dv), R(F.du, F.dv);
  const double vm = F.v0 + t * (F.v1 - F.v0);
  L.setDomain(F.u0, F.u1, F.v0, vm);
  R.setDomain(F.u0, F.u1, vm, F.v1);
  std::vector<T> row(F.dv + 1);
  for (int i = 0; i <= F.du; ++i) {
    for (int j = 0; j <= F.dv; ++j) row[j] = F.at(i, j);
    L.at(i, 0) = row[0];
    R.at(i, F.dv) = row[F.dv];
    for (int r = 1; r <= F.dv; ++r) {
      for (int j = 0; j <= F.dv - r; ++j) row[j] = (1.0 - t) * row[j] + t * row[j + 1];
      L.at(i, r) = row[0];
      R.at(i, F.dv - r) = row[F.dv - r];
    }
  }
  return {L, R};
}

/// The piecewise-Bernstein form of a field over a knot grid: one patch per non-empty span.
template <class T>
struct PatchGrid {
  std::vector<double> ubreaks, vbreaks;  ///< distinct knots along u and v
  std::vector<BezierPatch<T>> patches;   ///< patch (a, b) at a·(vbreaks.size()−1) + b
  int spansU() const { return static_cast<int>(ubreaks.size()) - 1; }
  int spansV() const { return static_cast<int>(vbreaks.size()) - 1; }
  const BezierPatch<T>& at(int a, int b) const { return patches[static_cast<size_t>(a) * spansV() + b]; }
};

}  // namespace sv
