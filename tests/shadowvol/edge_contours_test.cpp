// Tests of edge_contours.h's composition of a face's field with a pcurve (the factors of g(t),
// Eq. 5) against a face whose V·n is known in closed form: the graph z = (u − 0.5)² over
// [0, 1]² (a Bézier patch of degree (2, 1)) has n = (−2(u − 0.5), 0, 1), so under the light
// V = (1, 0, −0.3) its field V·n = −2(u − 0.5) − 0.3 changes sign exactly at u = 0.35, and
// under V = (0, 0, −1) it is −1 everywhere.
#include <gtest/gtest.h>

#include <cmath>

#include "shadowvol/edge_contours.h"
#include "shadowvol/model.h"

namespace sv {
namespace {

constexpr double kRootTol = 1e-9;

BSplineSurface parabolicSheet() {
  // x = u, y = v, z = (u − 0.5)²: the Bernstein coefficients of (u − 0.5)² are 0.25, −0.25, 0.25.
  const std::vector<glm::dvec3> pts{{0, 0, 0.25}, {0, 1, 0.25}, {0.5, 0, -0.25}, {0.5, 1, -0.25}, {1, 0, 0.25}, {1, 1, 0.25}};
  return BSplineSurface::fromPoles(2, 1, {0, 0, 0, 1, 1, 1}, {0, 0, 1, 1}, 3, 2, pts);
}

/// One face on the sheet and one co-edge with the given pcurve on t ∈ [0, 1].
Model sheetWithCoEdge(const Curve2& pcurve) {
  Model m;
  Face f;
  f.surface = parabolicSheet();
  m.faces.push_back(f);
  Edge e;
  e.t0 = 0, e.t1 = 1;
  m.edges.push_back(e);
  CoEdge ce;
  ce.edge = 0, ce.face = 0, ce.pcurve = pcurve;
  m.coedges.push_back(ce);
  return m;
}

Curve2 line(glm::dvec2 a, glm::dvec2 b) { return Curve2::fromPoles(1, {0, 0, 1, 1}, {a, b}); }

TEST(EdgeContours, FieldAlongAnEdgeChangesSignWhereVDotNDoes) {
  const Light light = Light::directional({1, 0, -0.3});
  const Model m = sheetWithCoEdge(line({0, 0}, {1, 0}));  // u = t along v = 0
  const FaceField field = faceField(m.faces[0].surface, light, 2.0);
  EXPECT_EQ(field.certainSign, 0);
  const CoEdgeField cf = coedgeField(field, m, 0, 1e-13);
  ASSERT_EQ(cf.roots.size(), 1u);
  EXPECT_NEAR(cf.roots[0], 0.35, kRootTol);
  EXPECT_FALSE(cf.identicallyZero);
  // V·n = −2(u − 0.5) − 0.3: positive before 0.35, negative after.
  EXPECT_EQ(cf.signAt(0.1), 1);
  EXPECT_EQ(cf.signAt(0.9), -1);
}

TEST(EdgeContours, ARationalDiagonalPcurveFindsTheSameRoot) {
  // A rational quadratic pcurve along the diagonal u = v (weights 1, 2, 1: u is not linear in
  // t): the root in t is where its u is 0.35, mapped by the pcurve's own evaluation.
  const Curve2 diag = Curve2::fromPoles(2, {0, 0, 0, 1, 1, 1}, {{0, 0}, {0.5, 0.5}, {1, 1}}, {1, 2, 1});
  const Model m = sheetWithCoEdge(diag);
  const FaceField field = faceField(m.faces[0].surface, Light::directional({1, 0, -0.3}), 2.0);
  const CoEdgeField cf = coedgeField(field, m, 0, 1e-13);
  ASSERT_EQ(cf.roots.size(), 1u);
  EXPECT_NEAR(diag.eval(cf.roots[0]).x, 0.35, kRootTol);
  EXPECT_NEAR(diag.eval(cf.roots[0]).y, 0.35, kRootTol);
}

TEST(EdgeContours, AFaceLitEverywhereHasACertainSign) {
  const Model m = sheetWithCoEdge(line({0, 0.5}, {1, 0.5}));
  const FaceField field = faceField(m.faces[0].surface, Light::directional({0, 0, -1}), 2.0);
  EXPECT_EQ(field.certainSign, -1);  // V·n = −1 < 0 on the whole face
  const CoEdgeField cf = coedgeField(field, m, 0, 1e-13);
  EXPECT_EQ(cf.certainSign, -1);
  EXPECT_TRUE(cf.roots.empty());
  EXPECT_TRUE(cf.pieces.empty());  // decided without composing
  // Composing anyway (decideBySign = false) finds the same: no root, negative everywhere.
  const CoEdgeField all = coedgeField(field, m, 0, 1e-13, false);
  EXPECT_TRUE(all.roots.empty());
  EXPECT_FALSE(all.pieces.empty());
  EXPECT_EQ(all.signAt(0.5), -1);
}

TEST(EdgeContours, PointLightRootInClosedForm) {
  // Point light l = (−1, 0, 0.25) along v = 0: S = (u, 0, (u − 0.5)²), V = S − l (Eq. 4), so
  // V·n = −2(u − 0.5)(u + 1) + (u − 0.5)² − 0.25 = −u² − 2u + 1, whose root in [0, 1] is √2 − 1.
  const Model m = sheetWithCoEdge(line({0, 0}, {1, 0}));
  const FaceField field = faceField(m.faces[0].surface, Light::point({-1, 0, 0.25}), 2.0);
  const CoEdgeField cf = coedgeField(field, m, 0, 1e-13);
  ASSERT_EQ(cf.roots.size(), 1u);
  EXPECT_NEAR(cf.roots[0], std::sqrt(2.0) - 1, kRootTol);
}

}  // namespace
}  // namespace sv
