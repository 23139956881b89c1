#include "shadowvol/normal_field.h"

#include "shadowvol/tolerances.h"

#include <cmath>

namespace sv {

namespace {

BezierPatch<glm::dvec3> cartesianPart(const BezierPatch<glm::dvec4>& Sw) {
  BezierPatch<glm::dvec3> P(Sw.du, Sw.dv);
  P.setDomain(Sw.u0, Sw.u1, Sw.v0, Sw.v1);
  for (size_t k = 0; k < Sw.c.size(); ++k) P.c[k] = glm::dvec3(Sw.c[k]);
  return P;
}

}  // namespace

bool hasConstantWeight(const BezierPatch<glm::dvec4>& Sw) {
  for (const auto& c : Sw.c)
    if (c.w != Sw.c[0].w) return false;
  return true;
}

BezierPatch<glm::dvec3> normalNumerator(const BezierPatch<glm::dvec4>& Sw) {
  const BezierPatch<glm::dvec3> P = cartesianPart(Sw);
  const BezierPatch<glm::dvec3> Pu = derivU(P), Pv = derivV(P);
  if (hasConstantWeight(Sw)) return cross(Pu, Pv);  // Eq. 1 with S = P / w, w constant > 0
  // Rational: Su = (w Pu − wu P)/w², Sv = (w Pv − wv P)/w²; expanding the cross product and
  // dropping P × P = 0 gives Su × Sv = [w (Pu×Pv) + wv (P×Pu) + wu (Pv×P)] / w³.
  const BezierPatch<double> w = component(Sw, 3);
  const BezierPatch<double> wu = derivU(w), wv = derivV(w);
  BezierPatch<glm::dvec3> N = scale(w, cross(Pu, Pv));
  N = add(N, scale(wv, cross(P, Pu)));
  N = add(N, scale(wu, cross(Pv, P)));
  return N;
}

BezierPatch<double> silhouetteField(const BezierPatch<glm::dvec4>& Sw, const Light& light) {
  const BezierPatch<glm::dvec3> N = normalNumerator(Sw);
  if (light.kind == Light::Kind::Directional) {
    // Eq. 2: V·n, V constant.
    BezierPatch<double> F(N.du, N.dv);
    F.setDomain(N.u0, N.u1, N.v0, N.v1);
    for (size_t k = 0; k < N.c.size(); ++k) F.c[k] = glm::dot(light.v, N.c[k]);
    return F;
  }
  // Eq. 4: (S − l)·n with S − l = (P − l w)/w.
  BezierPatch<glm::dvec3> D = cartesianPart(Sw);
  for (size_t k = 0; k < D.c.size(); ++k) D.c[k] -= light.v * Sw.c[k].w;
  return dot(D, N);
}

namespace {

// Absolute-value counterparts of the symbolic operations: each gives, per coefficient, the sum
// of the absolute values of the terms the exact operation adds up.
template <class T>
BezierPatch<T> absDerivU(const BezierPatch<T>& F) {
  BezierPatch<T> D = derivU(F);
  if (F.du == 0) return D;
  const double k = F.du / (F.u1 - F.u0);
  for (int i = 0; i < F.du; ++i)
    for (int j = 0; j <= F.dv; ++j) D.at(i, j) = k * (F.at(i + 1, j) + F.at(i, j));
  return D;
}
template <class T>
BezierPatch<T> absDerivV(const BezierPatch<T>& F) {
  BezierPatch<T> D = derivV(F);
  if (F.dv == 0) return D;
  const double k = F.dv / (F.v1 - F.v0);
  for (int i = 0; i <= F.du; ++i)
    for (int j = 0; j < F.dv; ++j) D.at(i, j) = k * (F.at(i, j + 1) + F.at(i, j));
  return D;
}
BezierPatch<glm::dvec3> absCross(const BezierPatch<glm::dvec3>& a, const BezierPatch<glm::dvec3>& b) {
  return product(a, b, [](const glm::dvec3& x, const glm::dvec3& y) {
    return glm::dvec3(x.y * y.z + x.z * y.y, x.z * y.x + x.x * y.z, x.x * y.y + x.y * y.x);
  });
}

}  // namespace

namespace {
BezierPatch<double> absField(const BezierPatch<glm::dvec4>& Sw, const Light& light, double inputAbs);
BezierPatch<glm::dvec3> absNormal(const BezierPatch<glm::dvec4>& Sw, double inputAbs, BezierPatch<glm::dvec3>* Pout);
}

BezierPatch<double> silhouetteFieldBound(const BezierPatch<glm::dvec4>& Sw, const Light& light, double inputAbs) {
  BezierPatch<double> A = absField(Sw, light, 0.0);
  // Roundings along the longest chain: inputs, derivatives, two products, sums of up to
  // (degree+1)² terms per product. gamma(K) with K = 16 + 4(du + dv) covers it generously.
  const double g = tol::gamma(16 + 4 * (A.du + A.dv));
  for (double& c : A.c) c *= g;
  if (inputAbs > 0) {
    const BezierPatch<double> B = absField(Sw, light, inputAbs), A0 = absField(Sw, light, 0.0);
    for (size_t k = 0; k < A.c.size(); ++k) A.c[k] += (B.c[k] - A0.c[k]) * (1 + g);
  }
  return A;
}

BezierPatch<double> isoclineField(const BezierPatch<glm::dvec4>& Sw, const glm::dvec3& V, double sine) {
  // G = (V·N)² − sin²A |V|² (N·N): zero where |V̂·n̂| = sin A (N has the direction of n).
  const BezierPatch<glm::dvec3> N = normalNumerator(Sw);
  BezierPatch<double> F(N.du, N.dv);
  F.setDomain(N.u0, N.u1, N.v0, N.v1);
  for (size_t k = 0; k < N.c.size(); ++k) F.c[k] = glm::dot(V, N.c[k]);
  return add(multiply(F, F), dot(N, N), -sine * sine * glm::dot(V, V));
}

BezierPatch<double> isoclineFieldBound(const BezierPatch<glm::dvec4>& Sw, const glm::dvec3& V, double sine,
                                       double inputAbs) {
  // With F = V·N known to E_F (silhouetteFieldBound) and N to γ·|N| per coefficient:
  // |G − Ĝ| ≤ 2|F|E_F + E_F² + s²|V|²·2γ(|N|·|N|) + γ'·(|F|² + s²|V|²(|N|·|N|)) for the
  // products and the difference themselves (Bernstein products have positive weights, so
  // products of coefficient bounds bound the product's coefficients).
  const Light light = Light::directional(V);
  const BezierPatch<double> Fa = absField(Sw, light, inputAbs), EF = silhouetteFieldBound(Sw, light, inputAbs);
  const BezierPatch<glm::dvec3> Na = absNormal(Sw, inputAbs, nullptr);
  const double g = tol::gamma(16 + 4 * (Na.du + Na.dv)), g2 = tol::gamma(8 + 2 * (Na.du + Na.dv));
  const double s2 = sine * sine * glm::dot(V, V);
  const BezierPatch<double> FF = multiply(Fa, Fa), NN = dot(Na, Na);
  BezierPatch<double> E = add(multiply(Fa, EF), multiply(EF, EF), 0.5);
  for (size_t k = 0; k < E.c.size(); ++k) E.c[k] = 2 * E.c[k] + s2 * 2 * g * NN.c[k] + g2 * (FF.c[k] + s2 * NN.c[k]);
  return E;
}

namespace {

/// The absolute-value counterpart of normalNumerator (inputs widened by inputAbs).
BezierPatch<glm::dvec3> absNormal(const BezierPatch<glm::dvec4>& Sw, double inputAbs, BezierPatch<glm::dvec3>* Pout) {
  // Absolute values of the inputs.
  BezierPatch<glm::dvec3> P(Sw.du, Sw.dv);
  P.setDomain(Sw.u0, Sw.u1, Sw.v0, Sw.v1);
  BezierPatch<double> w(Sw.du, Sw.dv);
  w.setDomain(Sw.u0, Sw.u1, Sw.v0, Sw.v1);
  for (size_t k = 0; k < Sw.c.size(); ++k) {
    P.c[k] = glm::abs(glm::dvec3(Sw.c[k])) + glm::dvec3(inputAbs * std::abs(Sw.c[k].w));
    w.c[k] = std::abs(Sw.c[k].w);
  }
  // The same expression as normalNumerator / silhouetteField, on absolute values.
  const BezierPatch<glm::dvec3> Pu = absDerivU(P), Pv = absDerivV(P);
  BezierPatch<glm::dvec3> N;
  if (hasConstantWeight(Sw)) {
    N = absCross(Pu, Pv);
  } else {
    const BezierPatch<double> wu = absDerivU(w), wv = absDerivV(w);
    N = scale(w, absCross(Pu, Pv));
    N = add(N, scale(wv, absCross(P, Pu)));
    N = add(N, scale(wu, absCross(Pv, P)));
  }
  if (Pout) *Pout = P;
  return N;
}

BezierPatch<double> absField(const BezierPatch<glm::dvec4>& Sw, const Light& light, double inputAbs) {
  BezierPatch<glm::dvec3> P;
  const BezierPatch<glm::dvec3> N = absNormal(Sw, inputAbs, &P);
  BezierPatch<double> w(Sw.du, Sw.dv);
  w.setDomain(Sw.u0, Sw.u1, Sw.v0, Sw.v1);
  for (size_t k = 0; k < Sw.c.size(); ++k) w.c[k] = std::abs(Sw.c[k].w);
  BezierPatch<double> A;
  if (light.kind == Light::Kind::Directional) {
    A = BezierPatch<double>(N.du, N.dv);
    A.setDomain(N.u0, N.u1, N.v0, N.v1);
    const glm::dvec3 Va = glm::abs(light.v);
    for (size_t k = 0; k < N.c.size(); ++k) A.c[k] = glm::dot(Va, N.c[k]);
  } else {
    BezierPatch<glm::dvec3> D = P;
    const glm::dvec3 la = glm::abs(light.v);
    for (size_t k = 0; k < D.c.size(); ++k) D.c[k] += la * w.c[k];
    A = dot(D, N);
  }
  return A;
}

}  // namespace

}  // namespace sv
