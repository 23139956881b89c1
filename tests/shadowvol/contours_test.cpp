// Tests of contours.h on a sphere, whose contour under a directional light is known: the great
// circle ⟂ V̂, of length 2πr, an interior silhouette of occlusion count 2; and the orientation
// of Definition 2 — the shadow is the inside of the cylinder of rulings C(t) + s·V, so the
// shadow surface's normal C'(t) × V must point away from its axis, (C' × V)·(C − c) > 0 — for
// directional and point lights (for a point light the rulings form a cone from l).
#include <gtest/gtest.h>

#include <cmath>

#include "analytic_surfaces.h"
#include "shadowvol/contours.h"

namespace sv {
namespace {

constexpr double kR = 1.5;
const glm::dvec3 kCentre(0.5, -1.0, 2.0);

Model sphereModel() {
  Model m;
  Face f;
  f.surface = test::sphere(kR, kCentre);
  m.faces.push_back(f);
  m.box.add(kCentre - glm::dvec3(kR));
  m.box.add(kCentre + glm::dvec3(kR));
  return m;
}

/// Calls f(point, tangent) at 33 parameters of every contour (all silhouettes of count 2) and
/// returns the contours' total length.
template <class F>
double forContourPoints(const LightContours& lc, F&& f) {
  double length = 0;
  for (const Contour& c : lc.contours) {
    EXPECT_EQ(c.kind, ContourKind::Silhouette);
    EXPECT_EQ(c.occlusion, 2);
    length += c.length;
    for (int k = 0; k <= 32; ++k) {
      const auto d = c.xyz.derivs(c.xyz.firstParam() + (c.xyz.lastParam() - c.xyz.firstParam()) * k / 32, 1);
      f(d[0], d[1]);
    }
  }
  return length;
}

TEST(Contours, SphereUnderADirectionalLightGivesItsGreatCircleOutOfTheShadow) {
  const Model m = sphereModel();
  const glm::dvec3 V = glm::normalize(glm::dvec3(0.3, -0.2, -1.0));
  const LightContours lc = modelContours(m, Light::directional(V));
  ASSERT_TRUE(lc.problems.empty()) << lc.problems.front();
  ASSERT_FALSE(lc.contours.empty());
  const double length = forContourPoints(lc, [&](const glm::dvec3& p, const glm::dvec3& dp) {
    const glm::dvec3 r = p - kCentre;
    EXPECT_NEAR(glm::length(r), kR, 1e-6);           // on the sphere (tolerance 1e-7 of the diagonal)
    EXPECT_NEAR(glm::dot(r, V), 0.0, 1e-6);          // on the great circle ⟂ V
    EXPECT_GT(glm::dot(glm::cross(dp, V), r), 0.0);  // out of the shadow
  });
  // Contour::length is a polyline of 256 chords per curve: short by about (π/256)²/6 ≈ 2.5e-5.
  EXPECT_NEAR(length, 2 * M_PI * kR, 1e-4 * 2 * M_PI * kR);
  for (const ContourLoop& l : lc.loops) EXPECT_TRUE(l.closed);  // the loops close
}

TEST(Contours, SphereUnderAPointLightGivesTheCircleOfTangency) {
  // Light at distance D from the centre: the tangent points lie on the circle at distance r²/D
  // from the centre towards l, of radius r·√(1 − r²/D²).
  const Model m = sphereModel();
  const glm::dvec3 l = kCentre + glm::dvec3(1.0, 2.0, 4.0);
  const double D = glm::length(l - kCentre);
  const glm::dvec3 axis = (l - kCentre) / D;
  const LightContours lc = modelContours(m, Light::point(l));
  ASSERT_TRUE(lc.problems.empty()) << lc.problems.front();
  ASSERT_FALSE(lc.contours.empty());
  const double rho = kR * std::sqrt(1 - kR * kR / (D * D));
  const double length = forContourPoints(lc, [&](const glm::dvec3& p, const glm::dvec3& dp) {
    const glm::dvec3 r = p - kCentre;
    EXPECT_NEAR(glm::dot(r, axis), kR * kR / D, 1e-6);
    EXPECT_NEAR(glm::length(r - glm::dot(r, axis) * axis), rho, 1e-6);
    // The cone of rulings from l: its inside (the shadow) holds the axis; the normal C' × (C − l)
    // points away from it.
    EXPECT_GT(glm::dot(glm::cross(dp, p - l), r - glm::dot(r, axis) * axis), 0.0);
  });
  EXPECT_NEAR(length, 2 * M_PI * rho, 1e-4 * 2 * M_PI * rho);  // 256 chords per curve, as above
}

}  // namespace
}  // namespace sv
