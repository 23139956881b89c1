#include "shadowvol/bezier_extraction.h"

#include "shadowvol/knots.h"

namespace sv {

PatchGrid<glm::dvec4> bezierPatches(const BSplineSurface& s) {
  // Refine: every interior knot to multiplicity p along u and q along v.
  BSplineSurface r = s;
  const auto ku = distinctKnots(s.knotsU), kv = distinctKnots(s.knotsV);
  for (size_t a = 1; a + 1 < ku.size(); ++a) r = insertKnotU(r, ku[a], s.degreeU);
  for (size_t b = 1; b + 1 < kv.size(); ++b) r = insertKnotV(r, kv[b], s.degreeV);
  // Slice: patch (a, b) owns poles [a·p, a·p + p] × [b·q, b·q + q].
  PatchGrid<glm::dvec4> g;
  g.ubreaks = ku;
  g.vbreaks = kv;
  const int p = s.degreeU, q = s.degreeV;
  for (size_t a = 0; a + 1 < ku.size(); ++a)
    for (size_t b = 0; b + 1 < kv.size(); ++b) {
      BezierPatch<glm::dvec4> P(p, q);
      P.setDomain(ku[a], ku[a + 1], kv[b], kv[b + 1]);
      for (int i = 0; i <= p; ++i)
        for (int j = 0; j <= q; ++j) P.at(i, j) = r.hpole(static_cast<int>(a) * p + i, static_cast<int>(b) * q + j);
      g.patches.push_back(std::move(P));
    }
  return g;
}

}  // namespace sv
