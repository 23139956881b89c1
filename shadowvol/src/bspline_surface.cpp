#include "shadowvol/bspline_surface.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shadowvol/bezier_elevate.h"
#include "shadowvol/bspline_curve.h"
#include "shadowvol/knot_insertion.h"
#include "shadowvol/knots.h"
#include "shadowvol/tolerances.h"

namespace sv {

BSplineSurface BSplineSurface::fromPoles(int pu, int pv, std::vector<double> U, std::vector<double> V, int nu_, int nv_,
                                         const std::vector<glm::dvec3>& points, const std::vector<double>& weights) {
  BSplineSurface s;
  s.degreeU = pu;
  s.degreeV = pv;
  s.knotsU = std::move(U);
  s.knotsV = std::move(V);
  s.nu = nu_;
  s.nv = nv_;
  s.rational = !weights.empty();
  s.poles.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    s.poles[i] = glm::dvec4(points[i] * w, w);
  }
  return s;
}

glm::dvec3 BSplineSurface::pole(int i, int j) const {
  const glm::dvec4& P = hpole(i, j);
  return glm::dvec3(P) / P.w;
}

bool BSplineSurface::isValid() const {
  if (static_cast<int>(poles.size()) != nu * nv) return false;
  if (!isClampedKnotVector(knotsU, degreeU, nu) || !isClampedKnotVector(knotsV, degreeV, nv)) return false;
  for (const auto& P : poles) {
    if (!std::isfinite(P.x) || !std::isfinite(P.y) || !std::isfinite(P.z) || !std::isfinite(P.w)) return false;
    if (!(P.w > 0)) return false;
  }
  return true;
}

glm::dvec3 BSplineSurface::eval(double u, double v) const {
  const glm::dvec4 Sw = evalHomogeneous(u, v);
  return glm::dvec3(Sw) / Sw.w;
}

glm::dvec4 BSplineSurface::evalHomogeneous(double u, double v) const {
  // Homogeneous point by A3.5, then the projection.
  u = std::clamp(u, u0(), u1());
  v = std::clamp(v, v0(), v1());
  const int ku = findSpan(nu - 1, degreeU, u, knotsU), kv = findSpan(nv - 1, degreeV, v, knotsV);
  static thread_local std::vector<double> Nu, Nv;
  basisDerivs(ku, u, degreeU, 0, knotsU, Nu);
  basisDerivs(kv, v, degreeV, 0, knotsV, Nv);
  glm::dvec4 Sw(0.0);
  for (int a = 0; a <= degreeU; ++a) {
    glm::dvec4 row(0.0);
    for (int b = 0; b <= degreeV; ++b) row += Nv[b] * hpole(ku - degreeU + a, kv - degreeV + b);
    Sw += Nu[a] * row;
  }
  return Sw;
}

SurfaceDerivs BSplineSurface::derivs(double u, double v) const {
  // Homogeneous derivatives SKLw (A3.6), then the rational quotient rule (A4.4).
  constexpr int d = 2;
  u = std::clamp(u, u0(), u1());
  v = std::clamp(v, v0(), v1());
  const int ku = findSpan(nu - 1, degreeU, u, knotsU), kv = findSpan(nv - 1, degreeV, v, knotsV);
  static thread_local std::vector<double> Nu, Nv;
  basisDerivs(ku, u, degreeU, d, knotsU, Nu);
  basisDerivs(kv, v, degreeV, d, knotsV, Nv);
  glm::dvec4 Aw[d + 1][d + 1];
  for (int k = 0; k <= d; ++k)
    for (int l = 0; l <= d - k; ++l) {
      glm::dvec4 acc(0.0);
      for (int a = 0; a <= degreeU; ++a) {
        glm::dvec4 row(0.0);
        for (int b = 0; b <= degreeV; ++b)
          row += Nv[static_cast<size_t>(l) * (degreeV + 1) + b] * hpole(ku - degreeU + a, kv - degreeV + b);
        acc += Nu[static_cast<size_t>(k) * (degreeU + 1) + a] * row;
      }
      Aw[k][l] = acc;
    }
  glm::dvec3 SKL[d + 1][d + 1];
  const double w = Aw[0][0].w;
  for (int k = 0; k <= d; ++k)
    for (int l = 0; l <= d - k; ++l) {
      glm::dvec3 v3 = glm::dvec3(Aw[k][l]);
      for (int j = 1; j <= l; ++j) v3 -= binomial(l, j) * Aw[0][j].w * SKL[k][l - j];
      for (int i = 1; i <= k; ++i) {
        v3 -= binomial(k, i) * Aw[i][0].w * SKL[k - i][l];
        glm::dvec3 v2(0.0);
        for (int j = 1; j <= l; ++j) v2 += binomial(l, j) * Aw[i][j].w * SKL[k - i][l - j];
        v3 -= binomial(k, i) * v2;
      }
      SKL[k][l] = v3 / w;
    }
  return {SKL[0][0], SKL[1][0], SKL[0][1], SKL[2][0], SKL[1][1], SKL[0][2]};
}

SurfaceDerivs BSplineSurface::firstDerivs(double u, double v) const {
  // First derivatives only (A3.6 with d = 1, then A4.4's first-order quotient rule): the same
  // S, Su, Sv as derivs() gives, at a third of its cost.
  u = std::clamp(u, u0(), u1());
  v = std::clamp(v, v0(), v1());
  const int ku = findSpan(nu - 1, degreeU, u, knotsU), kv = findSpan(nv - 1, degreeV, v, knotsV);
  static thread_local std::vector<double> Nu, Nv;
  basisDerivs(ku, u, degreeU, 1, knotsU, Nu);
  basisDerivs(kv, v, degreeV, 1, knotsV, Nv);
  glm::dvec4 A00(0.0), A10(0.0), A01(0.0);
  for (int a = 0; a <= degreeU; ++a) {
    glm::dvec4 row0(0.0), row1(0.0);
    for (int b = 0; b <= degreeV; ++b) {
      const glm::dvec4& P = hpole(ku - degreeU + a, kv - degreeV + b);
      row0 += Nv[b] * P;
      row1 += Nv[static_cast<size_t>(degreeV + 1) + b] * P;
    }
    A00 += Nu[a] * row0;
    A10 += Nu[static_cast<size_t>(degreeU + 1) + a] * row0;
    A01 += Nu[a] * row1;
  }
  const double w = A00.w;
  SurfaceDerivs D{};
  D.S = glm::dvec3(A00) / w;
  D.Su = (glm::dvec3(A10) - A10.w * D.S) / w;
  D.Sv = (glm::dvec3(A01) - A01.w * D.S) / w;
  return D;
}

glm::dvec3 BSplineSurface::normal(double u, double v) const {
  const SurfaceDerivs D = firstDerivs(u, v);  // the area integrals call this most
  return glm::cross(D.Su, D.Sv);  // Eq. 1
}

Box BSplineSurface::poleBox() const {
  Box b;
  for (const auto& P : poles) b.add(glm::dvec3(P) / P.w);
  return b;
}

namespace {

/// Apply a curve operation to every column (sequences along u, one per v index).
template <class Op>
BSplineSurface mapAlongU(const BSplineSurface& s, Op op) {
  BSplineSurface r = s;
  std::vector<std::vector<glm::dvec4>> cols(s.nv);
  std::vector<double> U;
  int p = s.degreeU;
  for (int j = 0; j < s.nv; ++j) {
    std::vector<glm::dvec4> seq(s.nu);
    for (int i = 0; i < s.nu; ++i) seq[i] = s.hpole(i, j);
    U = s.knotsU;
    p = s.degreeU;
    op(p, U, seq);
    cols[j] = std::move(seq);
  }
  r.degreeU = p;
  r.knotsU = U;
  r.nu = static_cast<int>(cols[0].size());
  r.poles.assign(static_cast<size_t>(r.nu) * r.nv, glm::dvec4(0.0));
  for (int i = 0; i < r.nu; ++i)
    for (int j = 0; j < r.nv; ++j) r.hpole(i, j) = cols[j][i];
  return r;
}


}  // namespace

BSplineSurface transposeSurface(const BSplineSurface& s) {
  BSplineSurface r;
  r.degreeU = s.degreeV;
  r.degreeV = s.degreeU;
  r.knotsU = s.knotsV;
  r.knotsV = s.knotsU;
  r.nu = s.nv;
  r.nv = s.nu;
  r.rational = s.rational;
  r.poles.resize(s.poles.size());
  for (int i = 0; i < s.nu; ++i)
    for (int j = 0; j < s.nv; ++j) r.hpole(j, i) = s.hpole(i, j);
  return r;
}

BSplineSurface insertKnotU(const BSplineSurface& s, double u, int r) {
  u = snapToKnot(s.knotsU, u);
  if (!(u > s.u0() && u < s.u1())) throw std::invalid_argument("insertKnotU: parameter outside the open range");
  r = std::min(r, s.degreeU - knotMultiplicity(s.knotsU, u));
  if (r <= 0) return s;
  return mapAlongU(s, [&](int& p, std::vector<double>& U, std::vector<glm::dvec4>& seq) {
    insertKnotSequence(p, U, seq, u, r);
  });
}

BSplineSurface insertKnotV(const BSplineSurface& s, double v, int r) {
  return transposeSurface(insertKnotU(transposeSurface(s), v, r));
}

std::pair<BSplineSurface, BSplineSurface> splitSurfaceU(const BSplineSurface& s, double u) {
  // Split each column as a curve (the column curves share the knot vector and split alike).
  u = snapToKnot(s.knotsU, u);
  if (!(u > s.u0() && u < s.u1())) throw std::invalid_argument("splitSurfaceU: parameter outside the open range");
  auto half = [&](bool left) {
    return mapAlongU(s, [&](int& p, std::vector<double>& U, std::vector<glm::dvec4>& seq) {
      Curve3 c;
      c.degree = p;
      c.knots = U;
      c.poles = seq;
      const auto parts = splitCurve(c, u);
      const Curve3& h = left ? parts.first : parts.second;
      U = h.knots;
      seq = h.poles;
    });
  };
  return {half(true), half(false)};
}

std::pair<BSplineSurface, BSplineSurface> splitSurfaceV(const BSplineSurface& s, double v) {
  auto pr = splitSurfaceU(transposeSurface(s), v);
  return {transposeSurface(pr.first), transposeSurface(pr.second)};
}

BSplineCurve<3> isoCurveAtU(const BSplineSurface& s, double u) {
  u = std::clamp(snapToKnot(s.knotsU, u), s.u0(), s.u1());
  BSplineSurface r = s;
  if (u > s.u0() && u < s.u1()) r = insertKnotU(s, u, s.degreeU - knotMultiplicity(s.knotsU, u));
  // The column whose basis function is the only one non-zero at u.
  int i = 0;
  if (u >= r.u1()) {
    i = r.nu - 1;
  } else if (u > r.u0()) {
    const long lastU = static_cast<long>(std::upper_bound(r.knotsU.begin(), r.knotsU.end(), u) - r.knotsU.begin()) - 1;
    i = static_cast<int>(lastU - r.degreeU);
  }
  BSplineCurve<3> c;
  c.degree = r.degreeV;
  c.knots = r.knotsV;
  c.rational = r.rational;
  for (int j = 0; j < r.nv; ++j) c.poles.push_back(r.hpole(i, j));
  return c;
}

BSplineCurve<3> isoCurveAtV(const BSplineSurface& s, double v) { return isoCurveAtU(transposeSurface(s), v); }

BSplineSurface elevateDegree(const BSplineSurface& s, int tu, int tv) {
  BSplineSurface r = s;
  if (tu > 0)
    r = mapAlongU(r, [&](int& p, std::vector<double>& U, std::vector<glm::dvec4>& seq) {
      Curve3 c;
      c.degree = p;
      c.knots = U;
      c.poles = seq;
      const Curve3 e = elevateDegree(c, tu);
      p = e.degree;
      U = e.knots;
      seq = e.poles;
    });
  if (tv > 0) r = transposeSurface(elevateDegree(transposeSurface(r), tv, 0));
  return r;
}

}  // namespace sv
