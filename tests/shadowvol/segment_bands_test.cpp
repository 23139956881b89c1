// Tests of segment_bands.h against the closed form and against a scan of every segment: a point
// is inside the union of two disjoint squares iff it is in one of them; the banded even–odd
// rule agrees with the same rule over all segments of random star polygons (which it must do
// exactly: it only leaves out segments whose y-range misses the point's y); every segment
// within d of a point lies in a band of [y − d, y + d].
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>

#include <glm/geometric.hpp>

#include "shadowvol/segment_bands.h"

namespace sv {
namespace {

using Polys = std::vector<std::vector<glm::dvec2>>;

bool scanEvenOdd(const Polys& polys, glm::dvec2 p) {
  bool in = false;
  for (const auto& poly : polys)
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
      if (crossesRightOf(p, poly[j], poly[i])) in = !in;
  return in;
}

double segDist(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (a + t * ab));
}

TEST(SegmentBands, TwoSquaresInsideIffInOne) {
  const Polys sq{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{2, 3}, {3, 3}, {3, 4}, {2, 4}}};
  const SegmentBands bands(sq);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-0.5, 3.5), y(-0.5, 4.5);
  for (int k = 0; k < 20000; ++k) {
    const glm::dvec2 p(x(rng), y(rng));
    const bool expected = (p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1) || (p.x > 2 && p.x < 3 && p.y > 3 && p.y < 4);
    EXPECT_EQ(bands.evenOdd(p), expected) << p.x << " " << p.y;
  }
  EXPECT_FALSE(bands.evenOdd({0.5, std::nan("")}));
  EXPECT_FALSE(bands.evenOdd({0.5, 1e300}));
}

TEST(SegmentBands, AgreesWithAScanOfEverySegment) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> r(0.2, 1.0), c(-2, 2), q(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    Polys polys(3);
    for (auto& poly : polys) {
      const glm::dvec2 o(c(rng), c(rng));
      const int n = 5 + trial * 10;
      for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * k / n, rad = r(rng);
        poly.emplace_back(o.x + rad * std::cos(a), o.y + rad * std::sin(a));
      }
    }
    const SegmentBands bands(polys);
    for (int k = 0; k < 2000; ++k) {
      const glm::dvec2 p(q(rng), q(rng));
      ASSERT_EQ(bands.evenOdd(p), scanEvenOdd(polys, p)) << "trial " << trial;
      // The nearest segment lies in a band of [y − d, y + d].
      double best = INFINITY, banded = INFINITY;
      for (const auto& poly : polys)
        for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) best = std::min(best, segDist(p, poly[j], poly[i]));
      for (int b = bands.of(p.y - best); b <= bands.of(p.y + best); ++b)
        for (const auto& [a, e] : bands.at(b)) banded = std::min(banded, segDist(p, a, e));
      ASSERT_EQ(banded, best) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace sv
