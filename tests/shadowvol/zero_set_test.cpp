// Tests of zero_set.h against fields whose zero sets are known: a circle
// (u − 0.5)² + (v − 0.5)² − 0.3² and a line u − 0.3 written in Bernstein form by hand
// (degree-2 coefficients of (x − 0.5)² are 0.25, −0.25, 0.25), split over several patches.
// Every returned point must lie on the true zero set, and the points must cover all of it; a
// field of one sign has no zero set and is pruned.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>

#include "shadowvol/zero_set.h"

namespace sv {
namespace {

constexpr double kR = 0.3;
constexpr double kOnZeroSet = 1e-9;

/// A patch of F over [u0, u1] × [v0, v1] built from its values' Bernstein coefficients on that
/// rectangle, with a rounding bound of a few ulps of each coefficient.
FieldPatch patch(BezierPatch<double> F) {
  FieldPatch fp;
  fp.E = BezierPatch<double>(F.du, F.dv);
  fp.E.setDomain(F.u0, F.u1, F.v0, F.v1);
  for (size_t k = 0; k < F.c.size(); ++k) fp.E.c[k] = 8 * 1.1102230246251565e-16 * (std::abs(F.c[k]) + 1);
  fp.F = std::move(F);
  return fp;
}

/// (x − m)² on [a, b] in Bernstein form of degree 2: values of the quadratic's blossom.
std::array<double, 3> squareCoefficients(double a, double b, double m) {
  return {(a - m) * (a - m), (a - m) * (b - m), (b - m) * (b - m)};
}

/// The circle field on an n × n grid of patches over [0, 1]².
std::vector<FieldPatch> circleField(int n) {
  std::vector<FieldPatch> out;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double u0 = double(a) / n, u1 = double(a + 1) / n, v0 = double(b) / n, v1 = double(b + 1) / n;
      const auto U = squareCoefficients(u0, u1, 0.5), V = squareCoefficients(v0, v1, 0.5);
      BezierPatch<double> F(2, 2);
      F.setDomain(u0, u1, v0, v1);
      for (int i = 0; i <= 2; ++i)
        for (int j = 0; j <= 2; ++j) F.at(i, j) = U[i] + V[j] - kR * kR;
      FieldPatch fp = patch(F);
      fp.gridU = a, fp.gridV = b;
      fp.onDomainBoundary[0] = a == 0, fp.onDomainBoundary[1] = a == n - 1;
      fp.onDomainBoundary[2] = b == 0, fp.onDomainBoundary[3] = b == n - 1;
      out.push_back(fp);
    }
  return out;
}

TEST(ZeroSet, CircleOnOnePatchAndOnAGrid) {
  for (int n : {1, 3}) {
    const ZeroSetResult r = zeroSet(circleField(n), ZeroSetOptions{});
    ASSERT_TRUE(r.finished) << "grid " << n;
    ASSERT_FALSE(r.pieces.empty()) << "grid " << n;
    EXPECT_TRUE(r.singularBoxes.empty()) << "grid " << n;
    std::vector<glm::dvec2> all;
    for (const ZeroPiece& p : r.pieces)
      for (const glm::dvec2& q : p.pts) {
        EXPECT_NEAR(glm::length(q - glm::dvec2(0.5, 0.5)), kR, kOnZeroSet) << "grid " << n;
        all.push_back(q);
      }
    // Coverage: every point of the circle is near a returned point (the pieces' samples are
    // within a few degrees of each other).
    for (int k = 0; k < 360; ++k) {
      const double a = 2 * M_PI * k / 360;
      const glm::dvec2 c = glm::dvec2(0.5, 0.5) + kR * glm::dvec2(std::cos(a), std::sin(a));
      double best = INFINITY;
      for (const glm::dvec2& q : all) best = std::min(best, glm::length(q - c));
      EXPECT_LT(best, 0.06) << "grid " << n << " angle " << k;
    }
  }
}

TEST(ZeroSet, LineIsAGraphOverV) {
  // u − 0.3 on two patches split at v = 0.4: degree (1, 1), coefficients u0 − 0.3, u1 − 0.3.
  std::vector<FieldPatch> ps;
  for (auto [v0, v1] : {std::pair{0.0, 0.4}, std::pair{0.4, 1.0}}) {
    BezierPatch<double> F(1, 1);
    F.setDomain(0, 1, v0, v1);
    F.at(0, 0) = F.at(0, 1) = -0.3;
    F.at(1, 0) = F.at(1, 1) = 0.7;
    ps.push_back(patch(F));
  }
  const ZeroSetResult r = zeroSet(ps, ZeroSetOptions{});
  ASSERT_TRUE(r.finished);
  ASSERT_FALSE(r.pieces.empty());
  double vmin = INFINITY, vmax = -INFINITY;
  for (const ZeroPiece& p : r.pieces)
    for (const glm::dvec2& q : p.pts) {
      EXPECT_NEAR(q.x, 0.3, kOnZeroSet);
      vmin = std::min(vmin, q.y), vmax = std::max(vmax, q.y);
    }
  EXPECT_NEAR(vmin, 0.0, 1e-12);
  EXPECT_NEAR(vmax, 1.0, 1e-12);
}

TEST(ZeroSet, AFieldOfOneSignIsPruned) {
  BezierPatch<double> F(2, 2, 1.0);
  F.at(1, 1) = 0.2;  // still positive everywhere (all coefficients > 0)
  const ZeroSetResult r = zeroSet({patch(F)}, ZeroSetOptions{});
  EXPECT_TRUE(r.finished);
  EXPECT_TRUE(r.pieces.empty());
  EXPECT_EQ(r.pruned, 1);
  EXPECT_EQ(r.visited, 1);
}

TEST(ZeroSet, TheWorkBoundStopsTheSubdivision) {
  ZeroSetOptions o;
  o.maxPatches = 3;
  const ZeroSetResult r = zeroSet(circleField(1), o);
  EXPECT_FALSE(r.finished);
  EXPECT_LE(r.visited, 4);
}

}  // namespace
}  // namespace sv
