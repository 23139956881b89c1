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

/// A vertical wall x = 0, 0 ≤ y, z ≤ 1 (S(u, v) = (0, u, v), outward normal +x) as a sheet with
/// four free edges; the bottom one's 3D curve runs along +y or, with `reversedBottom`, along −y
/// (its co-edge then traversed against it).
Model wallSheet(bool reversedBottom) {
  Model m;
  Face f;
  f.surface = BSplineSurface::fromPoles(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2, {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 1}});
  m.faces.push_back(f);
  const glm::dvec2 c[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Loop loop;
  loop.outer = true;
  for (int k = 0; k < 4; ++k) {
    glm::dvec2 a = c[k], b = c[(k + 1) % 4];
    const bool rev = reversedBottom && k == 0;
    if (rev) std::swap(a, b);
    Edge e;
    e.kind = EdgeKind::Free;
    e.t0 = 0, e.t1 = 1;
    e.curve = Curve3::fromPoles(1, {0, 0, 1, 1}, {glm::dvec3(0, a.x, a.y), glm::dvec3(0, b.x, b.y)});
    e.coedges.push_back(k);
    CoEdge ce;
    ce.edge = k, ce.face = 0, ce.reversed = rev;
    ce.pcurve = Curve2::fromPoles(1, {0, 0, 1, 1}, {a, b});
    m.edges.push_back(e);
    m.coedges.push_back(ce);
    loop.coedges.push_back(k);
  }
  m.faces[0].loops.push_back(loop);
  m.box.add(glm::dvec3(0, 0, 0));
  m.box.add(glm::dvec3(0, 1, 1));
  return m;
}

/// A free edge of a face that runs along the light at every order (the wall under a light
/// along z: its inside is along V from the edge, and a step inside too) has no side on the face
/// that decides; the shadow lies behind the wall, so C' × V must point along the outward normal
/// (+x), whichever way the edge's curve runs (ec_turbine-A's open hub wall under +z had its
/// lower edge's rulings on the material side). Oracle: the wall's normal, analytic.
TEST(Contours, AFreeEdgeOfAWallAlongTheLightIsOrientedOutOfItsMaterial) {
  for (bool reversedBottom : {false, true})
    for (double vz : {1.0, -1.0}) {
      const Model m = wallSheet(reversedBottom);
      const glm::dvec3 V(0, 0, vz);
      const LightContours lc = modelContours(m, Light::directional(V));
      int across = 0;
      for (const Contour& c : lc.contours) {
        if (c.kind != ContourKind::Boundary) continue;
        const double tm = 0.5 * (c.xyz.firstParam() + c.xyz.lastParam());
        const auto d = c.xyz.derivs(tm, 1);
        if (std::abs(d[1].z) > 0.5 * glm::length(d[1])) continue;  // a vertical side: along V
        ++across;
        EXPECT_GT(glm::cross(d[1], V).x, 0.0) << "bottom reversed " << reversedBottom << ", V.z " << vz << ", edge at z " << d[0].z;
      }
      EXPECT_EQ(across, 2) << reversedBottom << " " << vz;  // the bottom and the top
    }
}

}  // namespace
}  // namespace sv
