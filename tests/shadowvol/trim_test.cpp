// Tests of trim.h against loops whose inside is known in closed form: the unit square face
// (a bilinear plane) with a circular hole of radius 0.25 about (0.5, 0.5) — an exact rational
// quadratic circle as its pcurve — classifies a point as inside iff it is in the square and at
// least 0.25 from the centre (up to the polygon's chord error, kept away from by the samples);
// the nearest boundary point of a point is at |distance to the centre − 0.25|; a periodic
// surface's parameters wrap by whole periods.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shadowvol/model.h"
#include "shadowvol/trim.h"

namespace sv {
namespace {

constexpr double kR = 0.25;
constexpr double kBand = 1e-3;  // samples this close to the circle are not classified (chords)

BSplineSurface unitPlane() {
  return BSplineSurface::fromPoles(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}});
}

/// The full circle about (0.5, 0.5) as four rational quadratic quarters, on t ∈ [0, 4]
/// (counter-clockwise; reversed for a hole).
Curve2 circle() {
  const double w = std::sqrt(0.5), c = 0.5, r = kR;
  return Curve2::fromPoles(2, {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4},
                           {{c + r, c}, {c + r, c + r}, {c, c + r}, {c - r, c + r}, {c - r, c}, {c - r, c - r},
                            {c, c - r}, {c + r, c - r}, {c + r, c}},
                           {1, w, 1, w, 1, w, 1, w, 1});
}

Curve2 segment(glm::dvec2 a, glm::dvec2 b) { return Curve2::fromPoles(1, {0, 0, 1, 1}, {a, b}); }

/// The square face with the hole: an outer loop of four segments and the circle, reversed.
Model squareWithHole() {
  Model m;
  Face f;
  f.surface = unitPlane();
  const glm::dvec2 q[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Loop outer;
  outer.outer = true;
  for (int k = 0; k < 4; ++k) {
    Edge e;
    e.t0 = 0, e.t1 = 1;
    m.edges.push_back(e);
    CoEdge ce;
    ce.edge = k, ce.face = 0, ce.pcurve = segment(q[k], q[(k + 1) % 4]);
    m.coedges.push_back(ce);
    outer.coedges.push_back(k);
  }
  Edge e;
  e.t0 = 0, e.t1 = 4;
  m.edges.push_back(e);
  CoEdge hole;
  hole.edge = 4, hole.face = 0, hole.pcurve = circle(), hole.reversed = true;
  m.coedges.push_back(hole);
  Loop inner;
  inner.coedges.push_back(4);
  f.loops = {outer, inner};
  m.faces.push_back(f);
  return m;
}

TEST(Trim, SquareWithACircularHole) {
  const Model m = squareWithHole();
  const TrimRegion trim(m.faces[0], m);
  EXPECT_FALSE(trim.wholeDomain());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int tested = 0;
  for (int k = 0; k < 4000; ++k) {
    const glm::dvec2 p(U(rng), U(rng));
    const double d = glm::length(p - glm::dvec2(0.5, 0.5));
    if (std::abs(d - kR) < kBand) continue;
    ++tested;
    EXPECT_EQ(trim.inside(p), d > kR) << "seed 7 point " << p.x << ", " << p.y;
  }
  EXPECT_GT(tested, 3900);
}

TEST(Trim, NearestBoundaryOfTheHole) {
  const Model m = squareWithHole();
  const TrimRegion trim(m.faces[0], m);
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16, rho = 0.1 + 0.008 * k;  // inside the hole, off its centre
    const glm::dvec2 p(0.5 + rho * std::cos(a), 0.5 + rho * std::sin(a));
    const TrimRegion::Nearest n = trim.nearestBoundary(p);
    EXPECT_EQ(n.coedge, 4) << "k " << k;
    EXPECT_NEAR(n.distance, kR - rho, 1e-4) << "k " << k;  // the polygon's chords are within 1e-4
    // The pcurve at the reported parameter is that nearest point of the circle, to within one
    // chord of the polygon (64 per quarter): the parameter is interpolated linearly along it.
    const double chord = 2 * kR * std::sin(M_PI / 4 / 64);
    const glm::dvec2 q = m.coedges[4].pcurve.eval(n.t);
    EXPECT_LT(glm::length(q - (glm::dvec2(0.5, 0.5) + kR * glm::normalize(p - glm::dvec2(0.5, 0.5)))), chord) << "k " << k;
  }
}

TEST(Trim, RectangleOutsideOnlyWhenItIsInTheHole) {
  const Model m = squareWithHole();
  const TrimRegion trim(m.faces[0], m);
  EXPECT_TRUE(trim.rectangleOutside({0.45, 0.45}, {0.55, 0.55}, 1e-3));   // within the hole
  EXPECT_FALSE(trim.rectangleOutside({0.05, 0.05}, {0.15, 0.15}, 1e-3));  // in the material
  EXPECT_FALSE(trim.rectangleOutside({0.3, 0.3}, {0.7, 0.7}, 1e-3));      // contains the circle
  EXPECT_FALSE(TrimRegion(unitPlane()).rectangleOutside({0.45, 0.45}, {0.55, 0.55}, 1e-3));
}

TEST(Trim, WholeDomainAndPeriodicWrapping) {
  const TrimRegion whole(unitPlane());
  EXPECT_TRUE(whole.wholeDomain());
  EXPECT_TRUE(whole.inside({0.5, 0.5}));
  // A surface closed in u (its first and last pole columns coincide): a degree-1 "tube" of
  // four columns around a square, the first repeated at the end.
  const std::vector<glm::dvec3> pts{{1, 0, 0}, {1, 0, 1}, {0, 1, 0}, {0, 1, 1}, {-1, 0, 0}, {-1, 0, 1},
                                    {0, -1, 0}, {0, -1, 1}, {1, 0, 0}, {1, 0, 1}};
  const BSplineSurface tube = BSplineSurface::fromPoles(1, 1, {0, 0, 1, 2, 3, 4, 4}, {0, 0, 1, 1}, 5, 2, pts);
  EXPECT_TRUE(closedInU(tube));
  EXPECT_FALSE(closedInV(tube));
  EXPECT_FALSE(closedInU(unitPlane()));
  const glm::dvec2 w = wrapIntoDomain(tube, true, false, {9.5, 0.25});
  EXPECT_NEAR(w.x, 1.5, 1e-12);
  EXPECT_EQ(w.y, 0.25);
  EXPECT_NEAR(wrapIntoDomain(tube, true, false, {-0.5, 0.25}).x, 3.5, 1e-12);
  EXPECT_LT(glm::length(tube.eval(w.x, w.y) - tube.eval(1.5, 0.25)), 1e-12);
}

}  // namespace
}  // namespace sv
