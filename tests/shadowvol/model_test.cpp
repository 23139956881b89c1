// Tests of model.h: the outward unit normal of a face against the sphere's own normal
// (p − c)/r (the analytic sphere of analytic_surfaces.h), with Face::reversed flipping it, and
// zero at the poles where Su × Sv vanishes; the names written into reports.
#include <gtest/gtest.h>

#include <string>

#include "analytic_surfaces.h"
#include "shadowvol/model.h"

namespace sv {
namespace {

TEST(Model, OutwardUnitNormalOfASphere) {
  const glm::dvec3 c(1, -2, 0.5);
  Face f;
  f.surface = test::sphere(2.0, c);
  double side = 0;  // +1 or −1: the same at every point (one orientation for the whole face)
  for (int i = 1; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const double u = f.surface.u0() + (f.surface.u1() - f.surface.u0()) * j / 8;
      const double v = f.surface.v0() + (f.surface.v1() - f.surface.v0()) * i / 8;
      const glm::dvec3 p = f.surface.eval(u, v);
      const glm::dvec3 radial = (p - c) / 2.0;
      f.reversed = false;
      const glm::dvec3 n = outwardUnitNormal(f, u, v);
      EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
      // The sphere of analytic_surfaces.h is parameterised with Su × Sv along ±radial; which
      // sign is its own business, the reversed face must give the other.
      EXPECT_NEAR(std::abs(glm::dot(n, radial)), 1.0, 1e-9) << u << ", " << v;
      if (side == 0) side = glm::dot(n, radial) > 0 ? 1 : -1;
      EXPECT_GT(side * glm::dot(n, radial), 0.999) << u << ", " << v;
      f.reversed = true;
      EXPECT_LT(glm::length(outwardUnitNormal(f, u, v) + n), 1e-15);
    }
}

TEST(Model, NormalIsZeroWhereTheSurfaceDegenerates) {
  // A bilinear patch whose side v = 0 collapses to one point: Su = 0 there.
  Face f;
  f.surface = BSplineSurface::fromPoles(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2, {{0, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(outwardUnitNormal(f, 0.5, 0.0), glm::dvec3(0.0));
  EXPECT_NEAR(glm::length(outwardUnitNormal(f, 0.5, 0.5)), 1.0, 1e-12);
}

TEST(Model, NamesOfSurfaceTypesAndEdgeKinds) {
  EXPECT_EQ(std::string(toString(SurfaceType::Plane)), "plane");
  EXPECT_EQ(std::string(toString(SurfaceType::Torus)), "torus");
  EXPECT_EQ(std::string(toString(SurfaceType::Other)), "other");
  EXPECT_EQ(std::string(toString(EdgeKind::Shared)), "shared");
  EXPECT_EQ(std::string(toString(EdgeKind::NonManifold)), "non-manifold");
  EXPECT_EQ(std::string(toString(EdgeKind::Degenerate)), "degenerate");
}

}  // namespace
}  // namespace sv
