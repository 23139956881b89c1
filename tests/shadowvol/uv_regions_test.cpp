// The arrangement of cut curves in a face's (u, v) domain (issue #16): hand-built faces whose
// regions have areas known in closed form (polygons, discs, cylinder strips, spherical zones).
// Oracles are analytic; the code under test is never its own reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analytic_surfaces.h"
#include "random_surfaces.h"
#include "shadowvol/uv_regions.h"

namespace sv {
namespace {

using P2 = glm::dvec2;
constexpr double kPi = 3.14159265358979323846;
/// The tilted plane S(u, v) = (2u, 3v, u + v): |Su × Sv| = |(−3, −2, 6)| = 7 everywhere.
constexpr double kJ = 7;

BSplineSurface tiltedPlane() {
  return BSplineSurface::fromPoles(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2,
                                   {{0, 0, 0}, {0, 3, 1}, {2, 0, 1}, {2, 3, 2}});
}

Curve2 line(P2 a, P2 b) { return Curve2::fromPoles(1, {0, 0, 1, 1}, {a, b}); }

Curve2 polyline(const std::vector<P2>& p) {
  std::vector<double> U{0};
  for (size_t i = 0; i < p.size(); ++i) U.push_back(static_cast<double>(i) / (p.size() - 1));
  U.push_back(1);
  return Curve2::fromPoles(1, U, p);
}

/// The full circle as a rational quadratic with 9 poles (NURBS Book §7.5), counter-clockwise.
Curve2 circle(P2 c, double r) {
  const double s = std::sqrt(0.5);
  const double cx[9] = {1, 1, 0, -1, -1, -1, 0, 1, 1}, cy[9] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
  std::vector<P2> p;
  for (int i = 0; i < 9; ++i) p.push_back(c + r * P2(cx[i], cy[i]));
  return Curve2::fromPoles(2, {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1}, p, {1, s, 1, s, 1, s, 1, s, 1});
}

/// Append a loop of co-edges (one edge each, on the pcurve's range) to face f.
void addLoop(Model& m, int f, const std::vector<Curve2>& pcurves, bool outer, bool reversed = false) {
  Loop loop;
  loop.outer = outer;
  for (const Curve2& c : pcurves) {
    Edge e;
    e.t0 = c.firstParam(), e.t1 = c.lastParam();
    e.coedges.push_back(static_cast<int>(m.coedges.size()));
    CoEdge ce;
    ce.edge = static_cast<int>(m.edges.size());
    ce.face = f;
    ce.pcurve = c;
    ce.reversed = reversed;
    loop.coedges.push_back(static_cast<int>(m.coedges.size()));
    m.coedges.push_back(ce);
    m.edges.push_back(e);
  }
  m.faces[f].loops.push_back(loop);
}

/// The rectangle [u0, u1] × [v0, v1] as four co-edges, counter-clockwise.
std::vector<Curve2> rectangle(double u0, double u1, double v0, double v1) {
  const P2 a(u0, v0), b(u1, v0), c(u1, v1), d(u0, v1);
  return {line(a, b), line(b, c), line(c, d), line(d, a)};
}

Model faceModel(const BSplineSurface& s, double u0 = 0, double u1 = 1, double v0 = 0, double v1 = 1) {
  Model m;
  m.faces.push_back({});
  m.faces[0].surface = s;
  addLoop(m, 0, rectangle(u0, u1, v0, v1), true);
  return m;
}

double sumAreas(const UvRegions& r) {
  double s = 0;
  for (const UvRegion& g : r.regions) s += g.area;
  return s;
}

/// Checks every split must pass: Σ = face area, loops closed, interior point with clearance.
void commonChecks(const UvRegions& r, double faceArea) {
  EXPECT_TRUE(r.problems.empty()) << (r.problems.empty() ? "" : r.problems.front());
  EXPECT_NEAR(r.faceArea, faceArea, 1e-11 * faceArea);
  EXPECT_NEAR(sumAreas(r), faceArea, 1e-9 * faceArea);
  for (const UvRegion& g : r.regions) {
    EXPECT_GT(g.area, 0);
    EXPECT_GT(g.uvArea, 0);
    EXPECT_GT(g.clearance, 0);
    ASSERT_FALSE(g.loops.empty());
    EXPECT_TRUE(g.loops[0].outer);
    for (const UvLoop& l : g.loops)
      for (size_t k = 0; k < l.stretches.size(); ++k) {
        const Curve2& a = l.stretches[k].curve;
        const Curve2& b = l.stretches[(k + 1) % l.stretches.size()].curve;
        EXPECT_LT(glm::length(a.eval(a.lastParam()) - b.eval(b.firstParam())), 1e-6);
      }
  }
}

/// The region containing point p (by its interior point being on the same side: the region
/// whose interior is nearest p among those listed), for matching regions to oracles.
const UvRegion* regionWith(const UvRegions& r, P2 p) {
  const UvRegion* best = nullptr;
  for (const UvRegion& g : r.regions)
    if (!best || glm::length(g.interior - p) < glm::length(best->interior - p)) best = &g;
  return best;
}

TEST(UvRegions, SquareSplitByALine) {
  const Model m = faceModel(tiltedPlane());
  // x(y) = 0.225 + 0.25 y across the square, running past both sides: left area 0.35.
  const UvRegions r = splitFaceUv(m, 0, {{line({0.2, -0.1}, {0.5, 1.1}), 42}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  EXPECT_NEAR(r.regions[0].uvArea, 0.35, 1e-13);
  EXPECT_NEAR(r.regions[0].area, 0.35 * kJ, 1e-12);
  EXPECT_NEAR(r.regions[1].area, 0.65 * kJ, 1e-12);
  EXPECT_EQ(r.cutsUsed, 1);
  EXPECT_EQ(r.cutsDangling, 0);
  // The interior points lie on their sides of the line, well away from it.
  EXPECT_LT(r.regions[0].interior.x, 0.225 + 0.25 * r.regions[0].interior.y - 0.05);
  EXPECT_GT(r.regions[1].interior.x, 0.225 + 0.25 * r.regions[1].interior.y + 0.05);
  for (const UvRegion& g : r.regions) {
    int cutStretches = 0;
    for (const UvStretch& s : g.loops[0].stretches)
      if (s.source == UvStretch::Source::Cut) {
        ++cutStretches;
        EXPECT_EQ(s.tag, 42);
      }
    EXPECT_EQ(cutStretches, 1);
  }
  EXPECT_NEAR(trimmedFaceArea(m, 0), kJ, 1e-12);
}

TEST(UvRegions, SquareSplitByACircleInside) {
  const Model m = faceModel(tiltedPlane());
  const double rr = 0.2;
  const UvRegions r = splitFaceUv(m, 0, {{circle({0.4, 0.55}, rr), 1}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  const UvRegion* disc = regionWith(r, {0.4, 0.55});
  const UvRegion* rest = disc == &r.regions[0] ? &r.regions[1] : &r.regions[0];
  EXPECT_NEAR(disc->area, kJ * kPi * rr * rr, 1e-11);
  EXPECT_NEAR(rest->area, kJ * (1 - kPi * rr * rr), 1e-11);
  EXPECT_EQ(disc->loops.size(), 1u);
  EXPECT_EQ(rest->loops.size(), 2u);  // the square with the circle as a hole
  EXPECT_NEAR(glm::length(disc->interior - P2(0.4, 0.55)), 0, 2e-3 * rr);
  EXPECT_NEAR(disc->clearance, rr, 3e-3 * rr);
}

TEST(UvRegions, TwoCrossingLines) {
  const Model m = faceModel(tiltedPlane());
  // y = 0.3 + 0.2 x and x = 0.6 meet at (0.6, 0.42).
  const UvRegions r = splitFaceUv(m, 0, {{line({-0.5, 0.2}, {1.5, 0.6}), 0}, {line({0.6, -1}, {0.6, 2}), 1}});
  ASSERT_EQ(r.regions.size(), 4u);
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.3, 0.1})->area, kJ * 0.216, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.8, 0.1})->area, kJ * 0.184, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.3, 0.9})->area, kJ * 0.384, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.8, 0.9})->area, kJ * 0.216, 1e-12);
}

TEST(UvRegions, CutsEndingJustShortOfOrPastTheBoundaryAreJoined) {
  const Model m = faceModel(tiltedPlane());
  const UvRegions r = splitFaceUv(m, 0,
                                  {{line({0.3, 1e-9}, {0.3, 1 - 1e-9}), 0},      // 1e-9 short at both ends
                                   {line({0.6, -1e-9}, {0.6, 1 + 1e-9}), 1}});  // 1e-9 past
  ASSERT_EQ(r.regions.size(), 3u);
  commonChecks(r, kJ);
  EXPECT_NEAR(r.regions[0].area, kJ * 0.3, 1e-12);
  EXPECT_NEAR(r.regions[1].area, kJ * 0.3, 1e-12);
  EXPECT_NEAR(r.regions[2].area, kJ * 0.4, 1e-12);
  EXPECT_EQ(r.cutsDangling, 0);
}

TEST(UvRegions, ACutAlongTheBoundaryIsThatBoundary) {
  const Model m = faceModel(tiltedPlane());
  // A closed polyline whose bottom side runs along the face's bottom edge (exactly, then 1e-9
  // inside it): two regions, no zero-width sliver.
  for (double off : {0.0, 1e-9}) {
    const UvRegions r = splitFaceUv(
        m, 0, {{polyline({{0.25, 0.5}, {0.25, off}, {0.5, off}, {0.75, off}, {0.75, 0.5}, {0.25, 0.5}}), 0}});
    ASSERT_EQ(r.regions.size(), 2u) << off;
    commonChecks(r, kJ);
    const UvRegion* box = regionWith(r, {0.5, 0.25});
    EXPECT_NEAR(box->area, kJ * 0.25, 1e-8);
    EXPECT_GT(box->clearance, 0.2);
  }
}

TEST(UvRegions, TwoCopiesOfACutAlongTheBoundaryJoinedAtTheirOwnVertices) {
  const Model m = faceModel(tiltedPlane());
  // One closed polyline whose bottom side runs along the face's bottom edge, given twice: once
  // on the edge, once 1e-9 inside it and with its bottom side split at other vertices (as a
  // silhouette and a shadow trace of one curve come out). The trim is cut at the vertices of
  // both copies, so neither copy's bottom edge is one trim edge: still two regions, no
  // zero-width sliver between the copies and the trim.
  const UvRegions r = splitFaceUv(
      m, 0,
      {{polyline({{0.25, 0.5}, {0.25, 0.0}, {0.4, 0.0}, {0.75, 0.0}, {0.75, 0.5}, {0.25, 0.5}}), 0},
       {polyline({{0.25, 0.5}, {0.25, 1e-9}, {0.6, 1e-9}, {0.75, 1e-9}, {0.75, 0.5}, {0.25, 0.5}}), 1}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  const UvRegion* box = regionWith(r, {0.5, 0.25});
  EXPECT_NEAR(box->area, kJ * 0.25, 1e-8);
  EXPECT_GT(box->clearance, 0.2);
  for (const UvRegion& g : r.regions) EXPECT_GT(g.area, 0.2 * kJ);
}

TEST(UvRegions, DanglingCutsAreDropped) {
  const Model m = faceModel(tiltedPlane());
  const UvRegions free = splitFaceUv(m, 0, {{line({0.5, 0.5}, {0.7, 0.6}), 0}});
  ASSERT_EQ(free.regions.size(), 1u);
  commonChecks(free, kJ);
  EXPECT_EQ(free.cutsDangling, 1);
  EXPECT_EQ(free.cutsUsed, 0);
  EXPECT_NEAR(free.regions[0].area, kJ, 1e-12);
  // A spur off a cut that splits: the spur goes, the split stays.
  const UvRegions spur = splitFaceUv(m, 0, {{line({0.5, -0.2}, {0.5, 1.2}), 0}, {line({0.5, 0.5}, {0.8, 0.55}), 1}});
  ASSERT_EQ(spur.regions.size(), 2u);
  commonChecks(spur, kJ);
  EXPECT_EQ(spur.cutsDangling, 1);
  EXPECT_EQ(spur.cutsUsed, 1);
  EXPECT_NEAR(spur.regions[0].area, kJ * 0.5, 1e-12);
}

TEST(UvRegions, FaceWithAHole) {
  const double rr = 0.2;
  for (bool holeCw : {true, false}) {
    Model m = faceModel(tiltedPlane());
    Curve2 hole = circle({0.5, 0.5}, rr);
    addLoop(m, 0, {hole}, false, holeCw);  // clockwise as holes should be, or (wrongly) not
    const double A = kJ * (1 - kPi * rr * rr);
    EXPECT_NEAR(trimmedFaceArea(m, 0), A, 1e-11);
    const UvRegions whole = splitFaceUv(m, 0, {});
    ASSERT_EQ(whole.regions.size(), 1u);
    commonChecks(whole, A);
    EXPECT_EQ(whole.regions[0].loops.size(), 2u);
    // A horizontal line through the hole: two halves.
    const UvRegions r = splitFaceUv(m, 0, {{line({-0.1, 0.5}, {1.1, 0.5}), 0}});
    ASSERT_EQ(r.regions.size(), 2u);
    commonChecks(r, A);
    for (const UvRegion& g : r.regions) {
      EXPECT_NEAR(g.area, 0.5 * A, 1e-11);
      EXPECT_EQ(g.loops.size(), 1u);
    }
  }
}

/// The area of the circular segment of a circle of radius r beyond a chord at distance h from
/// its centre.
double segmentArea(double r, double h) { return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h); }

/// A disc with a hole touching its boundary at one point (ec_turbine-A.stp face 2: a hole
/// whose loop starts at a vertex of the outer loop and is tangent to it there). The loops
/// are tangent at the touch, so their chords cross there within the tolerance and the edges'
/// directions at the node differ only at second order; the even–odd rule at the hole's first
/// point, which lies on the outer loop, decides nothing. Oracle: the areas of discs and
/// circular segments.
TEST(UvRegions, AHoleTouchingTheOuterLoop) {
  const P2 c(0.5, 0.5);
  const double R = 0.4, rr = 0.15;
  // The touch at a vertex of both loops (each circle starts at angle 0), and at a point of
  // the outer loop that is none of its vertices (the top), the hole starting elsewhere.
  for (const P2 hc : {c + P2(R - rr, 0), c + P2(0, R - rr)}) {
    Model m;
    m.faces.push_back({});
    m.faces[0].surface = tiltedPlane();
    addLoop(m, 0, {circle(c, R)}, true);
    addLoop(m, 0, {circle(hc, rr)}, false, true);
    const double A = kJ * kPi * (R * R - rr * rr);
    EXPECT_NEAR(trimmedFaceArea(m, 0), A, 1e-11) << hc.x;
    const UvRegions whole = splitFaceUv(m, 0, {});
    ASSERT_EQ(whole.regions.size(), 1u) << hc.x;
    commonChecks(whole, A);
    EXPECT_NEAR(whole.regions[0].uvArea, A / kJ, 1e-11) << hc.x;
    EXPECT_GT(glm::length(whole.regions[0].interior - hc), rr) << "interior point in the hole";
    // A line u = 0.3 across the disc, missing the hole: the segment left of it and the rest.
    const UvRegions r = splitFaceUv(m, 0, {{line({0.3, -0.1}, {0.3, 1.1}), 0}});
    ASSERT_EQ(r.regions.size(), 2u) << hc.x;
    commonChecks(r, A);
    const double left = kJ * segmentArea(R, c.x - 0.3);
    const double small = std::min(r.regions[0].area, r.regions[1].area);
    EXPECT_NEAR(small, left, 1e-11) << hc.x;
    EXPECT_NEAR(r.regions[0].area + r.regions[1].area - small, A - left, 1e-11) << hc.x;
  }
}

TEST(UvRegions, CylinderPatchStrips) {
  // Cylinder r = 2, h = 3; the face is the quarter u ∈ [0, 0.25] (90°); z = h v.
  const double R = 2, h = 3;
  const Model m = faceModel(test::cylinder(R, h), 0, 0.25, 0, 1);
  const double A = 0.5 * kPi * R * h;
  const UvRegions r = splitFaceUv(m, 0, {{line({-0.1, 0.4}, {0.3, 0.4}), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, A);
  EXPECT_NEAR(r.regions[0].area, 0.4 * A, 1e-11 * A);
  EXPECT_NEAR(r.regions[1].area, 0.6 * A, 1e-11 * A);
}

TEST(UvRegions, SphereZones) {
  // Full sphere: seam at u = 0 ≡ 1, poles at v = 0 and 1 (degenerate edges, lines in uv).
  // v = 0.25 is 45° below the equator (the middle of the rational quarter arc), v = 0.5 the
  // equator; zones have area 2π r Δz (Archimedes).
  const double R = 1.5;
  const Model m = faceModel(test::sphere(R));
  const double A = 4 * kPi * R * R;
  const UvRegions r = splitFaceUv(m, 0, {{line({0, 0.25}, {1, 0.25}), 0}, {line({-0.2, 0.5}, {0.8, 0.5}), 1}});
  ASSERT_EQ(r.regions.size(), 3u);
  commonChecks(r, A);
  const double z = R / std::sqrt(2.0);
  EXPECT_NEAR(r.regions[0].area, 2 * kPi * R * (R - z), 1e-11 * A);
  EXPECT_NEAR(r.regions[1].area, 2 * kPi * R * z, 1e-11 * A);
  EXPECT_NEAR(r.regions[2].area, 2 * kPi * R * R, 1e-11 * A);
}

TEST(UvRegions, PeriodicCylinderCutAcrossTheSeam) {
  // On the revolved circle the quarter knots are at multiples of 90°, and within a quarter the
  // mean angle is the middle one (the arc is symmetric), so a cut linear in u within each
  // quarter has ∫ v dθ = (π/2)(v_a + v_b)/2 per quarter: the area below is r h Σ of those.
  const double R = 2, h = 3;
  const Model m = faceModel(test::cylinder(R, h));
  const double A = 2 * kPi * R * h;
  // A closed cut unwrapped from u = 0.5 to 1.5, crossing the seam at v = 0.45.
  const UvRegions r = splitFaceUv(m, 0, {{polyline({{0.5, 0.3}, {0.75, 0.5}, {1.25, 0.4}, {1.5, 0.3}}), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, A);
  const double below = R * h * 0.5 * kPi * ((0.3 + 0.5) + (0.5 + 0.45) + (0.45 + 0.4) + (0.4 + 0.3)) / 2;
  EXPECT_NEAR(regionWith(r, {0.5, 0.05})->area, below, 1e-11 * A);
  EXPECT_NEAR(regionWith(r, {0.5, 0.95})->area, A - below, 1e-11 * A);
  // A helix from the bottom to the top, crossing the seam at (1, 0.5): three uv regions.
  const UvRegions hx = splitFaceUv(m, 0, {{line({0.75, 0}, {1.25, 1}), 0}});
  ASSERT_EQ(hx.regions.size(), 3u);
  commonChecks(hx, A);
  const double lowerRight = R * h * 0.5 * kPi * (0 + 0.5) / 2, upperLeft = R * h * 0.5 * kPi * 0.25;
  EXPECT_NEAR(regionWith(hx, {0.95, 0.1})->area, lowerRight, 1e-11 * A);
  EXPECT_NEAR(regionWith(hx, {0.05, 0.9})->area, upperLeft, 1e-11 * A);
  EXPECT_NEAR(regionWith(hx, {0.5, 0.5})->area, A - lowerRight - upperLeft, 1e-11 * A);
}

TEST(UvRegions, ACutCrossingTheSeamAtOneOfItsSamples) {
  // The torus_sphere sample along +x: a fitted silhouette passed through the seam u = 0 exactly
  // at one of the points it is sampled at (its middle a little before the seam), and the piece
  // after the seam was lost (its region merged with the next). A helix-like polyline with a
  // vertex on the seam, run both ways: three regions, the one above its upper piece (linear in
  // u over the first quarter, see PeriodicCylinderCutAcrossTheSeam) r·h·(π/2)·0.25.
  const double R = 2, h = 3;
  const Model m = faceModel(test::cylinder(R, h));
  const double A = 2 * kPi * R * h;
  for (const bool up : {true, false}) {
    std::vector<P2> pts{{-0.3, 0}, {-0.1, 0.3}, {0, 0.5}, {0.25, 1}};
    if (!up) std::reverse(pts.begin(), pts.end());
    const UvRegions hx = splitFaceUv(m, 0, {{polyline(pts), 0}});
    ASSERT_EQ(hx.regions.size(), 3u) << (up ? "increasing u" : "decreasing u");
    commonChecks(hx, A);
    EXPECT_NEAR(regionWith(hx, {0.05, 0.9})->area, R * h * 0.5 * kPi * 0.25, 1e-11 * A);
  }
}

TEST(UvRegions, FourArmsEndingShortOfTheirCrossing) {
  // Silhouette branches end short of the singular point where they cross (a torus across its
  // axis: four iso-lines meeting in fours, their ends about the solver's tolerance apart). Four
  // arms of a cross each stopping 3e-7 (about 9 uv tolerances) short of the centre still make
  // four quadrants.
  const Model m = faceModel(tiltedPlane());
  const double gap = 3e-7;
  const UvRegions r = splitFaceUv(m, 0,
                                  {{line({-0.1, 0.5}, {0.5 - gap, 0.5}), 0},
                                   {line({0.5 + gap, 0.5}, {1.1, 0.5}), 1},
                                   {line({0.5, -0.1}, {0.5, 0.5 - gap}), 2},
                                   {line({0.5, 0.5 + gap}, {0.5, 1.1}), 3}});
  ASSERT_EQ(r.regions.size(), 4u);
  commonChecks(r, kJ);
  for (const P2 q : {P2(0.25, 0.25), P2(0.75, 0.25), P2(0.25, 0.75), P2(0.75, 0.75)})
    EXPECT_NEAR(regionWith(r, q)->area, 0.25 * kJ, 1e-6 * kJ) << q.x << "," << q.y;
}

/// Four arms of a cross meeting at a singular point in two nodes a little apart (the teapot
/// mug's handle under −z): the left and lower arms end at the centre together, the right and
/// upper ones start 4e-7 off it (more than the tolerance from the other two, within the
/// end-snapping reach of each other). Alone they leave a gap between the nodes through which
/// two opposite quadrants are one; the solver's box around the singular point (a point here)
/// makes every end in it one node. Oracle: the quadrants' areas.
TEST(UvRegions, AJunctionBoxOnTheSeamJoinsEndsOnOneSideOfItOnly) {
  // A periodic cylinder: a circle v = 0.5 all round, a meridian on the seam u = 1 and one at
  // u = 0.5 above it, and a singular point's box on the seam where they meet (the silhouettes
  // of a torus fillet under a light across its axis: ec_turbine-A face 9 under ±y). The box is
  // met at u = 0 by the circle's start and at u = 1 by its end and the seam meridian; one node
  // for all of them joined both sides of the domain, and the face was one region. Oracle: the
  // rectangles' areas (the cylinder's area is linear in u and v).
  const double R = 2, h = 3;
  const Model m = faceModel(test::cylinder(R, h));
  const double A = 2 * kPi * R * h;
  UvRegionOptions o;
  o.junctions.push_back({0, 0.5, 0, 0.5});
  const UvRegions r = splitFaceUv(m, 0, {{line({0, 0.5}, {1, 0.5}), 0}, {line({1, 0.5}, {1, 1}), 1}, {line({0.5, 0.5}, {0.5, 1}), 2}}, o);
  ASSERT_EQ(r.regions.size(), 3u);
  commonChecks(r, A);
  EXPECT_NEAR(regionWith(r, {0.5, 0.25})->area, 0.5 * A, 1e-9 * A);
  EXPECT_NEAR(regionWith(r, {0.25, 0.75})->area, 0.25 * A, 1e-9 * A);
  EXPECT_NEAR(regionWith(r, {0.75, 0.75})->area, 0.25 * A, 1e-9 * A);
}

TEST(UvRegions, ArmsEndingInTheBoxOfTheirSingularPointAreOneNode) {
  const Model m = faceModel(tiltedPlane());
  const double off = 4e-7;
  const std::vector<UvCut> cuts{{line({-0.1, 0.5}, {0.5, 0.5}), 0},
                                {line({0.5, -0.1}, {0.5, 0.5}), 1},
                                {line({0.5 + off, 0.5}, {1.1, 0.5}), 2},
                                {line({0.5 + off, 0.5 + 0.5 * off}, {0.5 + off, 1.1}), 3}};
  EXPECT_LT(splitFaceUv(m, 0, cuts).regions.size(), 4u) << "the case no longer needs the junction";
  UvRegionOptions o;
  o.junctions.push_back({0.5, 0.5, 0.5, 0.5});
  const UvRegions r = splitFaceUv(m, 0, cuts, o);
  ASSERT_EQ(r.regions.size(), 4u);
  commonChecks(r, kJ);
  for (const UvRegion& g : r.regions) EXPECT_NEAR(g.area, 0.25 * kJ, 1e-5 * kJ);
}

TEST(UvRegions, AnEndRunningPastACrossingIsASpur) {
  // A traced run overshoots the curve it ends on by about its own accuracy (here 12 uv
  // tolerances, within the loose-end reach): it crosses that curve, and the bit past the
  // crossing is a spur — not a loose end to snap onto the curve, which closed a triangle of
  // that size with the crossing (the pawn's shadow on its slab under (0.3, 0.5, −0.8)).
  const Model m = faceModel(tiltedPlane());
  const UvRegions r = splitFaceUv(m, 0, {{line({-0.1, 0.5}, {1.1, 0.5}), 0}, {line({-0.1, 0.3}, {0.5, 0.5 + 4e-7}), 1}});
  ASSERT_EQ(r.regions.size(), 3u);
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.5, 0.75})->area, 0.5 * kJ, 1e-6 * kJ);
  // Above the run (y = 1/3 + x/3), below the line, 0 < x < 1/2: 1/12 − 1/24.
  EXPECT_NEAR(regionWith(r, {0.3, 0.45})->area, kJ / 24, 1e-6 * kJ);
  for (const UvRegion& g : r.regions) EXPECT_GT(g.area, 0.01 * kJ);
}

TEST(UvRegions, ACutCrossingAnotherTwiceWithinTheTolerancesIsOneWithIt) {
  // A run that crosses another twice within a few dozen tolerances (two traced runs nearly
  // coincident: the pawn's body under (−0.6, 0.2, −0.75)) bounds a triangle below the cuts'
  // resolution, whose fitted curves cross each other: no such region, its neighbours one.
  const Model m = faceModel(tiltedPlane());
  const UvRegions r = splitFaceUv(m, 0, {{line({-0.1, 0.5}, {1.1, 0.5}), 0},
                                         {polyline({{0.3, -0.1}, {0.5, 0.5 + 4e-7}, {0.7, -0.1}}), 1}});
  ASSERT_EQ(r.regions.size(), 4u);  // above the line; left of, inside and right of the V
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.5, 0.75})->area, 0.5 * kJ, 1e-6 * kJ);
  EXPECT_NEAR(regionWith(r, {0.5, 0.1})->area, kJ / 12, 1e-6 * kJ);  // the V below the line: (1/3)·(1/2)/2
  for (const UvRegion& g : r.regions) EXPECT_GT(g.area, 0.05 * kJ);
}

TEST(UvRegions, ACutEndingWhereTheFaceEndsMeetsATrimStrayingByItsTolerance) {
  // A file's pcurve may lie outside its surface's domain by its edge's tolerance (wrenchnut.stp:
  // a side 3e-3 out): a silhouette ends on the domain boundary u = 1, short of that trim by more
  // than the loose-end reach but within the edge's tolerance — it still ends there.
  const double out = 2e-6;  // uv: 4.5e-6 model units along u (|Su| = √5), 63 uv tolerances
  Model m;
  m.faces.push_back({});
  m.faces[0].surface = tiltedPlane();
  addLoop(m, 0, rectangle(0, 1 + out, 0, 1), true);
  m.edges[1].tolerance = 1e-5;  // the right side's
  const UvRegions r = splitFaceUv(m, 0, {{line({-0.1, 0.5}, {1.0, 0.5}), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.cutsDangling, 0);
  EXPECT_NEAR(regionWith(r, {0.5, 0.25})->area, 0.5 * kJ * (1 + out), 1e-6 * kJ);
}

TEST(UvRegions, TwoCutsCrossingJustOffATrimStillReachIt) {
  // Two cuts cross 3 uv tolerances short of the trim u = 1 and end on it: the bits from the
  // crossing to the trim lie within the duplicate reach (4 tolerances) of the trim all along,
  // yet they are connectors, not copies of it — dropped, both cuts dangled from the crossing
  // and the face above and below them was one region (ec_turbine-A face 29 under
  // (0.45, −0.7, 0.55): two traces nearly coincident, crossing 1.5e-4 in u from the trim).
  // Oracle: the polygons' areas (shoelace) on the plane of constant Jacobian.
  const double tolUv = 1e-7 / std::sqrt(10.0);  // the default model tolerance over |Sv|
  const double d = 3 * tolUv;
  const P2 P(1 - d, 0.5), a0(0, 0.3), b0(0, 0.7);
  const P2 a1 = P + (P - a0) * (d / (1 - d)), b1 = P + (P - b0) * (d / (1 - d));  // on u = 1
  const Model m = faceModel(tiltedPlane());
  const UvRegions r = splitFaceUv(m, 0, {{line(a0 - 0.1 * (P - a0), a1), 0}, {line(b0 - 0.1 * (P - b0), b1), 1}});
  ASSERT_GE(r.regions.size(), 3u);
  commonChecks(r, kJ);
  auto polygonArea = [](const std::vector<P2>& q) {
    double a = 0;
    for (size_t i = 0; i < q.size(); ++i) a += q[i].x * q[(i + 1) % q.size()].y - q[(i + 1) % q.size()].x * q[i].y;
    return 0.5 * a;
  };
  EXPECT_NEAR(regionWith(r, {0.5, 0.1})->area, kJ * polygonArea({{0, 0}, {1, 0}, b1, P, a0}), 1e-9 * kJ);
  EXPECT_NEAR(regionWith(r, {0.5, 0.9})->area, kJ * polygonArea({b0, P, a1, {1, 1}, {0, 1}}), 1e-9 * kJ);
  EXPECT_NEAR(regionWith(r, {0.2, 0.5})->area, kJ * polygonArea({a0, P, b0}), 1e-9 * kJ);
  EXPECT_EQ(r.cutsDangling, 0);
}

TEST(UvRegions, CutsRunningAlongATrimToACrossingJustOffItStayJoinedToIt) {
  // Two cuts leave the trim u = 0 running nearly along it and cross 1.1 uv tolerances off it;
  // one ends inside the face (dangling), the other goes on to the far side. Their first
  // stretches lie within the duplicate reach of the trim all along, but the crossing is none
  // of the trim's nodes and other edges meet there: they join the rest to the trim and stay
  // (ec_turbine-A face 19 under +z, where the face was one region without them). Oracle: the
  // area below the through cut, a polygon (shoelace), up to the tolerances' slivers.
  const double tolUv = 1e-7 / std::sqrt(10.0);
  const P2 P(1.1 * tolUv, 0.5), end(1, 0.2);
  const Model m = faceModel(tiltedPlane());
  const UvRegions r = splitFaceUv(m, 0, {{polyline({{0, 0.3}, P, {0.5, 0.9}}), 0}, {polyline({{0, 0.7}, P, end}), 1}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  const double below = 0.5 * (0.5 + 0.2);  // the trapezoid under the line from (0, 0.5) to (1, 0.2)
  EXPECT_NEAR(regionWith(r, {0.5, 0.1})->area, kJ * below, 1e-6 * kJ);
}

TEST(UvRegions, PolylineCutOf500Points) {
  const Model m = faceModel(tiltedPlane());
  std::vector<P2> p;
  const int n = 500;
  for (int i = 0; i < n; ++i) {
    const double x = -0.01 + 1.02 * i / (n - 1);
    p.push_back({x, 0.5 + 0.3 * std::sin(6 * kPi * x) + 0.01 * std::sin(97.0 * x)});
  }
  // The oracle: the area under the polyline over [0, 1] by the trapezoid rule on its pieces.
  double below = 0;
  for (int i = 0; i + 1 < n; ++i) {
    const double a = std::max(p[i].x, 0.0), b = std::min(p[i + 1].x, 1.0);
    if (!(a < b)) continue;
    auto y = [&](double x) { return p[i].y + (p[i + 1].y - p[i].y) * (x - p[i].x) / (p[i + 1].x - p[i].x); };
    below += 0.5 * (y(a) + y(b)) * (b - a);
  }
  const UvRegions r = splitFaceUv(m, 0, {{polyline(p), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.5, 0.02})->area, kJ * below, 1e-11);
  EXPECT_NEAR(regionWith(r, {0.5, 0.98})->area, kJ * (1 - below), 1e-11);
}

TEST(UvRegions, ReversedFaceWithClockwiseLoops) {
  Model m;
  m.faces.push_back({});
  m.faces[0].surface = tiltedPlane();
  m.faces[0].reversed = true;
  // The outer loop clockwise (pcurves along the square clockwise), the hole counter-clockwise.
  const P2 a(0, 0), b(1, 0), c(1, 1), d(0, 1);
  addLoop(m, 0, {line(a, d), line(d, c), line(c, b), line(b, a)}, true);
  addLoop(m, 0, {circle({0.7, 0.3}, 0.1)}, false);
  const double A = kJ * (1 - kPi * 0.01);
  EXPECT_NEAR(trimmedFaceArea(m, 0), A, 1e-11);
  const UvRegions r = splitFaceUv(m, 0, {{line({0.2, -0.1}, {0.5, 1.1}), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, A);
  EXPECT_NEAR(r.regions[0].area, 0.35 * kJ, 1e-12);
  EXPECT_NEAR(r.regions[1].area, 0.65 * kJ - kJ * kPi * 0.01, 1e-11);
  EXPECT_EQ(r.regions[1].loops.size(), 2u);
  // The same loop clockwise through co-edges flagged reversed (traversed against pcurves that
  // run counter-clockwise): a → d → c → b → a.
  Model m2;
  m2.faces.push_back({});
  m2.faces[0].surface = tiltedPlane();
  m2.faces[0].reversed = true;
  addLoop(m2, 0, {line(d, a), line(c, d), line(b, c), line(a, b)}, true, true);
  const UvRegions r2 = splitFaceUv(m2, 0, {{line({0.2, -0.1}, {0.5, 1.1}), 0}});
  ASSERT_EQ(r2.regions.size(), 2u);
  commonChecks(r2, kJ);
  EXPECT_NEAR(r2.regions[0].area, 0.35 * kJ, 1e-12);
}

TEST(UvRegions, FaceWithoutLoopsIsTheWholeDomain) {
  Model m;
  m.faces.push_back({});
  m.faces[0].surface = tiltedPlane();
  EXPECT_NEAR(trimmedFaceArea(m, 0), kJ, 1e-12);
  const UvRegions r = splitFaceUv(m, 0, {{line({0.2, -0.1}, {0.5, 1.1}), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  EXPECT_NEAR(r.regions[0].area, 0.35 * kJ, 1e-12);
  for (const UvStretch& s : r.regions[0].loops[0].stretches) EXPECT_NE(s.source, UvStretch::Source::Trim);
}

/// Area of the convex polygon: the square clipped by the half-planes side·((p − a) × d) ≥ 0.
double clippedSquareArea(const std::vector<std::pair<P2, P2>>& lines, const std::vector<int>& side) {
  std::vector<P2> poly{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (size_t l = 0; l < lines.size(); ++l) {
    const P2 a = lines[l].first, d = lines[l].second - a;
    auto f = [&](P2 p) { return side[l] * ((p.x - a.x) * d.y - (p.y - a.y) * d.x); };
    std::vector<P2> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const P2 p = poly[i], q = poly[(i + 1) % poly.size()];
      const double fp = f(p), fq = f(q);
      if (fp >= 0) out.push_back(p);
      if ((fp >= 0) != (fq >= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
    }
    poly = out;
    if (poly.empty()) return 0;
  }
  double A = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2 p = poly[i], q = poly[(i + 1) % poly.size()];
    A += p.x * q.y - p.y * q.x;
  }
  return 0.5 * A;
}

TEST(UvRegions, SeededRandomLinesAgainstPolygonAreas) {
  const Model m = faceModel(tiltedPlane());
  double worst = 0, worstSum = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(-0.2, 1.2);
    const int n = 1 + static_cast<int>(seed % 7);
    std::vector<std::pair<P2, P2>> lines;
    std::vector<UvCut> cuts;
    for (int i = 0; i < n; ++i) {
      // Through two random points of the square, extended well past its sides.
      const P2 a(U(rng), U(rng)), b(U(rng), U(rng));
      const P2 d = glm::normalize(b - a);
      lines.push_back({a, b});
      cuts.push_back({line(a - 3.0 * d, a + 3.0 * d), i});
    }
    const UvRegions r = splitFaceUv(m, 0, cuts);
    SCOPED_TRACE("seed " + std::to_string(seed));
    commonChecks(r, kJ);
    worstSum = std::max(worstSum, std::abs(sumAreas(r) - kJ) / kJ);
    // Each region is the cell of the signs of its interior point.
    double cellsArea = 0;
    for (const UvRegion& g : r.regions) {
      std::vector<int> side;
      for (const auto& [a, b] : lines) {
        const P2 d = b - a, p = g.interior;
        side.push_back((p.x - a.x) * d.y - (p.y - a.y) * d.x >= 0 ? 1 : -1);
      }
      const double exact = kJ * clippedSquareArea(lines, side);
      cellsArea += exact;
      EXPECT_NEAR(g.area, exact, 1e-12 + 1e-10 * exact);
      worst = std::max(worst, std::abs(g.area - exact) / exact);
    }
    // No cell missed or counted twice.
    EXPECT_NEAR(cellsArea, kJ, 1e-10);
  }
  std::printf("random lines: worst region relative error %.3g, worst sum error %.3g\n", worst, worstSum);
}

TEST(UvRegions, ThreeLinesThroughOnePointAndTwoCorners) {
  const Model m = faceModel(tiltedPlane());
  // x = 0.5, y = 0.5 and the diagonal through (0, 0), (0.5, 0.5), (1, 1).
  const UvRegions r = splitFaceUv(m, 0, {{line({0.5, -0.3}, {0.5, 1.3}), 0}, {line({-0.3, 0.5}, {1.3, 0.5}), 1},
                                         {line({-0.1, -0.1}, {1.1, 1.1}), 2}});
  ASSERT_EQ(r.regions.size(), 6u);
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.35, 0.15})->area, kJ * 0.125, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.15, 0.35})->area, kJ * 0.125, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.85, 0.65})->area, kJ * 0.125, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.65, 0.85})->area, kJ * 0.125, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.75, 0.25})->area, kJ * 0.25, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.25, 0.75})->area, kJ * 0.25, 1e-12);
}

TEST(UvRegions, ACircleTangentToTheBoundary) {
  const Model m = faceModel(tiltedPlane());
  const double rr = 0.2;
  const UvRegions r = splitFaceUv(m, 0, {{circle({0.5, rr}, rr), 0}});
  ASSERT_EQ(r.regions.size(), 2u);
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.5, rr})->area, kJ * kPi * rr * rr, 1e-11);
  EXPECT_NEAR(regionWith(r, {0.5, 0.8})->area, kJ * (1 - kPi * rr * rr), 1e-11);
}

TEST(UvRegions, ACutOnAHoleIsTheHole) {
  const double rr = 0.2;
  for (double off : {0.0, 1e-9}) {
    Model m = faceModel(tiltedPlane());
    addLoop(m, 0, {circle({0.5, 0.5}, rr)}, false, true);
    const UvRegions r = splitFaceUv(m, 0, {{circle({0.5 + off, 0.5}, rr), 0}});
    ASSERT_EQ(r.regions.size(), 1u) << off;
    commonChecks(r, kJ * (1 - kPi * rr * rr));
    EXPECT_EQ(r.regions[0].loops.size(), 2u);
    EXPECT_EQ(r.cutsUsed, 0);
  }
}

TEST(UvRegions, ATJunctionJustShortOfAnotherCut) {
  const Model m = faceModel(tiltedPlane());
  const UvRegions r = splitFaceUv(m, 0, {{line({0.5, -0.3}, {0.5, 1.3}), 0}, {line({0.5 + 1e-9, 0.3}, {1.2, 0.3}), 1}});
  ASSERT_EQ(r.regions.size(), 3u);
  commonChecks(r, kJ);
  EXPECT_NEAR(regionWith(r, {0.25, 0.5})->area, kJ * 0.5, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.75, 0.15})->area, kJ * 0.15, 1e-12);
  EXPECT_NEAR(regionWith(r, {0.75, 0.65})->area, kJ * 0.35, 1e-12);
  EXPECT_EQ(r.cutsDangling, 0);
}

TEST(UvRegions, SeededOverlappingCirclesAgainstTheLensArea) {
  const Model m = faceModel(tiltedPlane());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> Rd(0.1, 0.25), C(0.3, 0.7);
  int done = 0;
  while (done < 20) {
    const double r1 = Rd(rng), r2 = Rd(rng);
    const P2 c1(C(rng), C(rng)), c2(C(rng), C(rng));
    const double d = glm::length(c2 - c1);
    if (!(d > std::abs(r1 - r2) + 0.02 && d < r1 + r2 - 0.02)) continue;
    ++done;
    const double lens = r1 * r1 * std::acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1)) +
                        r2 * r2 * std::acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2)) -
                        0.5 * std::sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2));
    const UvRegions r = splitFaceUv(m, 0, {{circle(c1, r1), 0}, {circle(c2, r2), 1}});
    SCOPED_TRACE("circles " + std::to_string(done));
    ASSERT_EQ(r.regions.size(), 4u);
    commonChecks(r, kJ);
    for (const UvRegion& g : r.regions) {
      const bool in1 = glm::length(g.interior - c1) < r1, in2 = glm::length(g.interior - c2) < r2;
      const double exact = in1 && in2 ? lens
                           : in1      ? kPi * r1 * r1 - lens
                           : in2      ? kPi * r2 * r2 - lens
                                      : 1 - kPi * (r1 * r1 + r2 * r2) + lens;
      EXPECT_NEAR(g.area, kJ * exact, 1e-11);
    }
  }
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n; independent of the code tested).
std::pair<std::vector<double>, std::vector<double>> gaussLegendre(int n) {
  std::vector<double> x(n), w(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z, w[i] = 2 / ((1 - z * z) * dp * dp);
  }
  return {x, w};
}

/// ∬ |Su × Sv| over a convex polygon of the domain, directly: u split at the polygon's vertices
/// and the knots, v between the polygon's lower and upper chains split at the knots, 24-point
/// Gauss–Legendre on six parts of every piece (the integrand is smooth on each).
double directArea(const BSplineSurface& S, const std::vector<P2>& poly) {
  static const auto gl = gaussLegendre(24);
  // Pieces between knots, each in kSub parts (the rational integrand varies strongly).
  constexpr int kSub = 6;
  auto pieces = [](double a, double b, const std::vector<double>& knots) {
    std::vector<double> ends{a};
    for (double k : knots)
      if (k > a && k < b && k != ends.back()) ends.push_back(k);
    ends.push_back(b);
    std::vector<double> out{a};
    for (size_t i = 0; i + 1 < ends.size(); ++i)
      for (int j = 1; j <= kSub; ++j) out.push_back(ends[i] + (ends[i + 1] - ends[i]) * j / kSub);
    return out;
  };
  // u breaks: the vertices, and where an edge crosses a v knot line (the inner integral's
  // split point moves with u there, so its smoothness in u breaks).
  std::vector<double> us;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2 a = poly[i], b = poly[(i + 1) % poly.size()];
    us.push_back(a.x);
    for (double k : S.knotsV)
      if ((a.y - k) * (b.y - k) < 0) us.push_back(a.x + (b.x - a.x) * (k - a.y) / (b.y - a.y));
  }
  std::sort(us.begin(), us.end());
  std::vector<double> ub;
  for (size_t i = 0; i + 1 < us.size(); ++i)
    if (us[i + 1] > us[i])
      for (double u : pieces(us[i], us[i + 1], S.knotsU)) ub.push_back(u);
  auto range = [&](double u) {  // the polygon's v-interval at u (convex)
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < poly.size(); ++i) {
      const P2 a = poly[i], b = poly[(i + 1) % poly.size()];
      if ((a.x - u) * (b.x - u) > 0 || a.x == b.x) continue;
      const double v = a.y + (b.y - a.y) * (u - a.x) / (b.x - a.x);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    return std::pair<double, double>(lo, hi);
  };
  double total = 0;
  for (size_t i = 0; i + 1 < ub.size(); ++i) {
    const double a = ub[i], b = ub[i + 1];
    if (!(b > a)) continue;
    for (int k = 0; k < 24; ++k) {
      const double u = 0.5 * (a + b) + 0.5 * (b - a) * gl.first[k];
      const auto [v0, v1] = range(u);
      if (!(v1 > v0)) continue;
      double inner = 0;
      const auto vb = pieces(v0, v1, S.knotsV);
      for (size_t j = 0; j + 1 < vb.size(); ++j)
        for (int l = 0; l < 24; ++l) {
          const double v = 0.5 * (vb[j] + vb[j + 1]) + 0.5 * (vb[j + 1] - vb[j]) * gl.first[l];
          inner += 0.5 * (vb[j + 1] - vb[j]) * gl.second[l] * glm::length(S.normal(u, v));
        }
      total += 0.5 * (b - a) * gl.second[k] * inner;
    }
  }
  return total;
}

TEST(UvRegions, SeededRandomLinesOnRandomRationalSurfaces) {
  double worst = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    const BSplineSurface S = test::randomSurface(rng, 2 + static_cast<int>(seed % 2), 2 + static_cast<int>(seed / 2 % 2), true);
    const Model m = faceModel(S, S.u0(), S.u1(), S.v0(), S.v1());
    const P2 lo(S.u0(), S.v0()), size(S.u1() - S.u0(), S.v1() - S.v0());
    std::uniform_real_distribution<double> U(0.1, 0.9);
    std::vector<std::pair<P2, P2>> lines;
    std::vector<UvCut> cuts;
    const int n = 1 + static_cast<int>(seed % 4);
    for (int i = 0; i < n; ++i) {
      const P2 a = lo + size * P2(U(rng), U(rng)), b = lo + size * P2(U(rng), U(rng));
      const P2 d = glm::normalize(b - a) * (size.x + size.y);  // far past the domain
      lines.push_back({a, b});
      cuts.push_back({line(a - 2.0 * d, a + 2.0 * d), i});
    }
    SCOPED_TRACE("seed " + std::to_string(seed));
    const UvRegions r = splitFaceUv(m, 0, cuts);
    const double A = directArea(S, {lo, lo + P2(size.x, 0), lo + size, lo + P2(0, size.y)});
    commonChecks(r, A);
    for (const UvRegion& g : r.regions) {
      // The cell of the interior point's signs, clipped from the domain rectangle.
      std::vector<P2> poly{lo, lo + P2(size.x, 0), lo + size, lo + P2(0, size.y)};
      for (const auto& [a, b] : lines) {
        const P2 d = b - a;
        const double sg = (g.interior.x - a.x) * d.y - (g.interior.y - a.y) * d.x >= 0 ? 1 : -1;
        auto f = [&](P2 p) { return sg * ((p.x - a.x) * d.y - (p.y - a.y) * d.x); };
        std::vector<P2> out;
        for (size_t i = 0; i < poly.size(); ++i) {
          const P2 p = poly[i], q = poly[(i + 1) % poly.size()];
          if (f(p) >= 0) out.push_back(p);
          if ((f(p) >= 0) != (f(q) >= 0)) out.push_back(p + (q - p) * (f(p) / (f(p) - f(q))));
        }
        poly = out;
      }
      const double exact = directArea(S, poly);
      EXPECT_NEAR(g.area, exact, 1e-10 * A);
      worst = std::max(worst, std::abs(g.area - exact) / A);
    }
  }
  std::printf("random surfaces: worst region error %.3g of the face area\n", worst);
}

/// Brute-force oracle: ∬ |Su × Sv| over the rectangle [u0, u1] × [v0, v1] by a dense tensor
/// Gauss–Legendre rule (32 × 32 points on each of 4 × 4 parts of every knot cell).
double tensorOracleArea(const BSplineSurface& S, double u0, double u1, double v0, double v1) {
  constexpr int kParts = 4;
  static const auto gl = gaussLegendre(32);
  auto ends = [](double a, double b, const std::vector<double>& knots) {
    std::vector<double> e{a};
    for (double k : knots)
      if (k > a && k < b && k != e.back()) e.push_back(k);
    e.push_back(b);
    std::vector<double> out{a};
    for (size_t i = 0; i + 1 < e.size(); ++i)
      for (int j = 1; j <= kParts; ++j) out.push_back(e[i] + (e[i + 1] - e[i]) * j / kParts);
    return out;
  };
  const auto ub = ends(u0, u1, S.knotsU), vb = ends(v0, v1, S.knotsV);
  double sum = 0;
  for (size_t i = 0; i + 1 < ub.size(); ++i)
    for (size_t j = 0; j + 1 < vb.size(); ++j) {
      const double hu = 0.5 * (ub[i + 1] - ub[i]), mu = 0.5 * (ub[i + 1] + ub[i]);
      const double hv = 0.5 * (vb[j + 1] - vb[j]), mv = 0.5 * (vb[j + 1] + vb[j]);
      double cell = 0;
      for (size_t a = 0; a < gl.first.size(); ++a)
        for (size_t b = 0; b < gl.first.size(); ++b)
          cell += gl.second[a] * gl.second[b] * glm::length(S.normal(mu + hu * gl.first[a], mv + hv * gl.first[b]));
      sum += hu * hv * cell;
    }
  return sum;
}

/// The Green integration (whole trimmed face and the two regions of an iso-line split, whose
/// stretches cross knot lines) against the dense 2D oracle on seeded random rational surfaces.
TEST(UvRegions, GreenAreaAgainstDenseTensorOracleOnRandomRationalSurfaces) {
  double worst = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed * 7919);
    const BSplineSurface S = test::randomSurface(rng, 2 + static_cast<int>(seed % 3), 2 + static_cast<int>(seed / 3 % 2), true);
    std::uniform_real_distribution<double> F(0.05, 0.3), C(0.35, 0.65);
    const double du = S.u1() - S.u0(), dv = S.v1() - S.v0();
    const double u0 = S.u0() + F(rng) * du, u1 = S.u1() - F(rng) * du, v0 = S.v0() + F(rng) * dv, v1 = S.v1() - F(rng) * dv;
    const Model m = faceModel(S, u0, u1, v0, v1);
    const double whole = tensorOracleArea(S, u0, u1, v0, v1);
    const double face = trimmedFaceArea(m, 0, 1e-11);
    EXPECT_NEAR(face, whole, 1e-11 * whole);
    worst = std::max(worst, std::abs(face - whole) / whole);
    // Split by the iso-line u = c (a cut running past the rectangle, across the v knots).
    const double c = u0 + C(rng) * (u1 - u0);
    const UvRegions r = splitFaceUv(m, 0, {{line(P2(c, v0 - dv), P2(c, v1 + dv)), 0}});
    ASSERT_EQ(r.regions.size(), 2u);
    for (const UvRegion& g : r.regions) {
      const double exact = g.interior.x < c ? tensorOracleArea(S, u0, c, v0, v1) : tensorOracleArea(S, c, u1, v0, v1);
      EXPECT_NEAR(g.area, exact, 1e-11 * whole);
      worst = std::max(worst, std::abs(g.area - exact) / whole);
    }
  }
  std::printf("Green area vs dense tensor oracle: worst %.3g of the face area\n", worst);
}

TEST(UvRegions, Deterministic) {
  const Model m = faceModel(tiltedPlane());
  const std::vector<UvCut> cuts{{circle({0.4, 0.55}, 0.2), 0}, {line({-0.5, 0.2}, {1.5, 0.6}), 1}};
  const UvRegions a = splitFaceUv(m, 0, cuts), b = splitFaceUv(m, 0, cuts);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].area, b.regions[i].area);
    EXPECT_EQ(a.regions[i].interior, b.regions[i].interior);
  }
}

}  // namespace
}  // namespace sv
