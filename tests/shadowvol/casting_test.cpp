// Tests of casting.h: the shadow surface of a contour against the ruled surface written out
// analytically — R(t, 0) = C(t), R(t, 1) = C(t) + L·V̂ (directional) or on the ray from the
// point light through C(t) (point light), degree 1 in the second parameter — and the clipped
// surfaces ending exactly on the box's planes. The contours are a straight line and an exact
// rational quadratic quarter circle (weights 1, √2/2, 1), whose points are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "shadowvol/casting.h"

namespace sv {
namespace {

constexpr double kExact = 1e-12;  // relative to the model's size (1 here)
constexpr int kSamples = 33;

Curve3 line() { return Curve3::fromPoles(1, {0, 0, 1, 1}, {{-0.5, 0.2, 1.0}, {0.7, -0.1, 1.5}}); }

/// The quarter circle of radius 1 about (0, 0, 2) in the plane z = 2, from (1, 0) to (0, 1).
Curve3 quarterCircle() {
  const double w = std::sqrt(0.5);
  return Curve3::fromPoles(2, {0, 0, 0, 1, 1, 1}, {{1, 0, 2}, {1, 1, 2}, {0, 1, 2}}, {1, w, 1});
}

template <class F>
void forSamples(const Curve3& c, F&& f) {
  for (int k = 0; k < kSamples; ++k) f(c.firstParam() + (c.lastParam() - c.firstParam()) * k / (kSamples - 1));
}

TEST(Casting, CastLengthIsTheEnlargedBoxsDiagonal) {
  Box b;
  b.add({0, 0, 0});
  b.add({3, 4, 0});  // diagonal 5: enlarged by 5 on every side, 13 × 14 × 10
  EXPECT_NEAR(castLength(b), std::sqrt(13.0 * 13 + 14 * 14 + 10 * 10), kExact);
}

TEST(Casting, DirectionalRulingsAreTheLightDirectionTimesTheLength) {
  const glm::dvec3 V(0.3, -0.4, -1.2);
  const glm::dvec3 step = glm::normalize(V) * 7.0;
  for (const Curve3& c : {line(), quarterCircle()}) {
    const CastResult r = castContour(c, Light::directional(V), 7.0);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.surface.degreeV, 1);
    EXPECT_EQ(r.surface.degreeU, c.degree);
    forSamples(c, [&](double t) {
      const glm::dvec3 p = c.eval(t);
      EXPECT_LT(glm::length(r.surface.eval(t, 0.0) - p), kExact) << "t " << t;
      EXPECT_LT(glm::length(r.surface.eval(t, 1.0) - (p + step)), kExact) << "t " << t;
      // Linear in s: the midpoint of the ruling.
      EXPECT_LT(glm::length(r.surface.eval(t, 0.5) - (p + 0.5 * step)), kExact) << "t " << t;
    });
  }
}

TEST(Casting, PointLightRulingsLieOnTheRaysFromTheLight) {
  const glm::dvec3 l(0.2, 0.1, 5.0);
  const double length = 6.0;
  const Curve3 c = quarterCircle();
  const CastResult r = castContour(c, Light::point(l), length);
  ASSERT_TRUE(r.ok) << r.message;
  forSamples(c, [&](double t) {
    const glm::dvec3 p = c.eval(t);
    const glm::dvec3 far = r.surface.eval(t, 1.0);
    EXPECT_LT(glm::length(r.surface.eval(t, 0.0) - p), kExact);
    // On the ray from l through p, beyond p, at least `length` from it.
    const glm::dvec3 dir = glm::normalize(p - l);
    EXPECT_LT(glm::length(glm::cross(far - l, dir)), 1e-9 * glm::length(far - l)) << "t " << t;
    EXPECT_GT(glm::dot(far - p, dir), 0.0);
    EXPECT_GE(glm::length(far - p), length * (1 - 1e-12)) << "t " << t;
  });
}

TEST(Casting, BadLightsAreReportedNotCast) {
  EXPECT_FALSE(castContour(line(), Light::directional({0, 0, 0}), 1.0).ok);
  EXPECT_FALSE(castContour(line(), Light::directional({NAN, 0, 1}), 1.0).ok);
  const CastResult onIt = castContour(line(), Light::point(line().eval(0.5)), 1.0);
  EXPECT_FALSE(onIt.ok);
  EXPECT_FALSE(onIt.message.empty());
}

TEST(Casting, ClippedDirectionalRulingsEndOnTheBoxsFloor) {
  // Straight down: every ruling leaves through z = lo.z; one surface whose far row is the
  // contour moved to that plane.
  Box clip;
  clip.add({-2, -2, -1});
  clip.add({2, 2, 3});
  const Curve3 c = quarterCircle();
  const auto rs = castContourClipped(c, Light::directional({0, 0, -1}), clip);
  ASSERT_EQ(rs.size(), 1u);
  ASSERT_TRUE(rs[0].ok) << rs[0].message;
  forSamples(c, [&](double t) {
    const glm::dvec3 p = c.eval(t);
    EXPECT_LT(glm::length(rs[0].surface.eval(t, 0.0) - p), kExact);
    EXPECT_LT(glm::length(rs[0].surface.eval(t, 1.0) - glm::dvec3(p.x, p.y, -1.0)), kExact) << "t " << t;
  });
}

TEST(Casting, ClippedRulingsSwitchSidesWhereTheExitDistancesAreEqual) {
  // The line from (−0.5, 0, 1) to (0.7, 0, 1) under the light (1, 0, −1): a ruling from x
  // leaves through x = 2 when 2 − x < 1 + 1 (the floor z = −1), i.e. for x > 0: two surfaces
  // meeting at the contour's point x = 0 (t = 0.5/1.2), each ending on its own plane.
  Box clip;
  clip.add({-2, -2, -1});
  clip.add({2, 2, 3});
  const Curve3 c = Curve3::fromPoles(1, {0, 0, 1, 1}, {{-0.5, 0.0, 1.0}, {0.7, 0.0, 1.0}});
  const auto rs = castContourClipped(c, Light::directional({1, 0, -1}), clip);
  ASSERT_EQ(rs.size(), 2u);
  for (const CastResult& r : rs) ASSERT_TRUE(r.ok) << r.message;
  // Floor first (x < 0), then the side x = 2; the split at x = 0 exactly.
  const glm::dvec3 floorEnd = rs[0].surface.eval(rs[0].surface.u1(), 1.0);
  const glm::dvec3 sideStart = rs[1].surface.eval(rs[1].surface.u0(), 1.0);
  EXPECT_LT(glm::length(floorEnd - glm::dvec3(2, 0, -1)), 1e-9);
  EXPECT_LT(glm::length(sideStart - glm::dvec3(2, 0, -1)), 1e-9);
  for (int k = 0; k <= 8; ++k) {
    const double s0 = rs[0].surface.u0() + (rs[0].surface.u1() - rs[0].surface.u0()) * k / 8;
    EXPECT_NEAR(rs[0].surface.eval(s0, 1.0).z, -1.0, kExact);
    const double s1 = rs[1].surface.u0() + (rs[1].surface.u1() - rs[1].surface.u0()) * k / 8;
    EXPECT_NEAR(rs[1].surface.eval(s1, 1.0).x, 2.0, kExact);
  }
}

TEST(Casting, ClippingAContourOutsideTheBoxIsRefused) {
  Box clip;
  clip.add({-0.1, -0.1, -0.1});
  clip.add({0.1, 0.1, 0.1});
  const auto rs = castContourClipped(line(), Light::directional({0, 0, -1}), clip);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_FALSE(rs[0].ok);
  EXPECT_FALSE(rs[0].message.empty());
}

}  // namespace
}  // namespace sv
