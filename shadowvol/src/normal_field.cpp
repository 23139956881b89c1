#include "shadowvol/normal_field.h"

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

}  // namespace sv
