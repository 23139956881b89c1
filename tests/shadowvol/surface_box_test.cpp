// Tests of sv::surfaceBox on seeded random surfaces (degrees 1–4, rational and polynomial)
// over random parameter rectangles: each side of the box against the surface's extreme found
// by evaluation alone (a grid, then grids zoomed around the best point): the box contains
// every evaluated point and exceeds the extreme by no more than its tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "random_surfaces.h"
#include "shadowvol/surface_box.h"

namespace sv {
namespace {

/// Grid of the oracle, its zoom steps (each a kZoomGrid² grid over the cells around the best
/// point), and the box's tolerance relative to the pole box diagonal.
constexpr int kGrid = 120;
constexpr int kZoomGrid = 16;
constexpr int kZooms = 16;
constexpr double kToleranceRel = 1e-10;
/// Evaluation is exact to about this (relative to the pole box diagonal).
constexpr double kEvalRel = 1e-12;
constexpr int kSeeds = 40;

// The least of sign · S_k over [u0, u1] × [v0, v1] by evaluation: the best of a kGrid² grid,
// then kZooms kZoomGrid² grids over the two cells around the best point so far.
double sampledExtreme(const BSplineSurface& s, int k, double sign, double u0, double u1, double v0, double v1) {
  double best = std::numeric_limits<double>::infinity(), bu = u0, bv = v0;
  double a0 = u0, a1 = u1, b0 = v0, b1 = v1;
  for (int z = 0; z <= kZooms; ++z) {
    const int n = z == 0 ? kGrid : kZoomGrid;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double u = a0 + (a1 - a0) * i / n, v = b0 + (b1 - b0) * j / n;
        const double x = sign * s.eval(u, v)[k];
        if (x < best) best = x, bu = u, bv = v;
      }
    const double hu = 2 * (a1 - a0) / n, hv = 2 * (b1 - b0) / n;
    a0 = std::max(u0, bu - hu), a1 = std::min(u1, bu + hu);
    b0 = std::max(v0, bv - hv), b1 = std::min(v1, bv + hv);
  }
  return best;
}

TEST(SurfaceBox, BracketsTheSurfacesExtremes) {
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(1000 + seed);
    const int p = 1 + seed % 4, q = 1 + (seed / 4) % 4;
    const BSplineSurface s = test::randomSurface(rng, p, q, seed % 2 == 1);
    std::uniform_real_distribution<double> U(s.u0(), s.u1()), V(s.v0(), s.v1());
    double u0 = U(rng), u1 = U(rng), v0 = V(rng), v1 = V(rng);
    if (u0 > u1) std::swap(u0, u1);
    if (v0 > v1) std::swap(v0, v1);
    if (seed % 5 == 0) u0 = s.u0(), u1 = s.u1(), v0 = s.v0(), v1 = s.v1();
    const double scale = s.poleBox().diagonal(), tolerance = kToleranceRel * scale;
    const Box box = surfaceBox(s, u0, u1, v0, v1, tolerance);
    for (int k = 0; k < 3; ++k) {
      const double lo = sampledExtreme(s, k, 1.0, u0, u1, v0, v1);
      const double hi = -sampledExtreme(s, k, -1.0, u0, u1, v0, v1);
      EXPECT_LE(box.lo[k], lo + kEvalRel * scale) << "coordinate " << k;
      EXPECT_GE(box.hi[k], hi - kEvalRel * scale) << "coordinate " << k;
      EXPECT_GE(box.lo[k], lo - tolerance - kEvalRel * scale) << "coordinate " << k;
      EXPECT_LE(box.hi[k], hi + tolerance + kEvalRel * scale) << "coordinate " << k;
    }
  }
}

}  // namespace
}  // namespace sv
