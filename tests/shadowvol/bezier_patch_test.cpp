// Tests of the symbolic Bernstein operations: products, derivatives, sums and subdivision
// evaluate equal to the same operations applied to evaluations, to 1e-12 relative.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/bezier_patch.h"
#include "shadowvol/tolerances.h"

namespace sv {
namespace {

constexpr double kRel = tol::kSymbolicRelative;
constexpr int kSeeds = 60;

template <class T>
BezierPatch<T> randomPatch(std::mt19937_64& rng, int du, int dv) {
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  BezierPatch<T> P(du, dv);
  P.setDomain(0.5, 1.75, -1.0, 0.25);
  for (auto& c : P.c) {
    if constexpr (std::is_same_v<T, double>) c = U(rng);
    else
      for (int k = 0; k < static_cast<int>(c.length()); ++k) c[k] = U(rng);
  }
  return P;
}

/// Sum of |coefficient| products bounds the size of a product's value: used as the scale of
/// the relative comparison, so cancellation does not make the test meaningless.
double absScale(const BezierPatch<glm::dvec3>& a, const BezierPatch<glm::dvec3>& b) {
  double ma = 0, mb = 0;
  for (const auto& c : a.c) ma = std::max(ma, glm::length(c));
  for (const auto& c : b.c) mb = std::max(mb, glm::length(c));
  return ma * mb;
}

TEST(BezierPatch, ProductsEvaluateToProductsOfEvaluations) {
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> D(0, 7);
    const auto a = randomPatch<glm::dvec3>(rng, D(rng), D(rng));
    const auto b = randomPatch<glm::dvec3>(rng, D(rng), D(rng));
    const auto s = randomPatch<double>(rng, D(rng), D(rng));
    const auto ab = dot(a, b);
    const auto axb = cross(a, b);
    const auto sa = scale(s, a);
    const auto sum = add(a, b, -1.0);
    const double sc = absScale(a, b);
    std::uniform_real_distribution<double> L(0.0, 1.0);
    for (int k = 0; k < 30; ++k) {
      const double u = a.u0 + L(rng) * (a.u1 - a.u0), v = a.v0 + L(rng) * (a.v1 - a.v0);
      const glm::dvec3 A = a.eval(u, v), B = b.eval(u, v);
      ASSERT_NEAR(ab.eval(u, v), glm::dot(A, B), kRel * sc) << "seed " << seed;
      ASSERT_LE(glm::length(axb.eval(u, v) - glm::cross(A, B)), kRel * sc) << "seed " << seed;
      ASSERT_LE(glm::length(sa.eval(u, v) - s.eval(u, v) * A), kRel * sc) << "seed " << seed;
      ASSERT_LE(glm::length(sum.eval(u, v) - (A - B)), kRel * sc) << "seed " << seed;
    }
  }
}

TEST(BezierPatch, DerivativesMatchFiniteDifferencesAndSplitsAreExact) {
  constexpr double kFdStep = 1e-5, kFdRel = 1e-7;
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> D(1, 9);
    const auto a = randomPatch<double>(rng, D(rng), D(rng));
    const auto au = derivU(a), av = derivV(a);
    std::uniform_real_distribution<double> L(0.05, 0.95);
    const auto [l, r] = splitU(a, 0.37);
    const auto [b, t] = splitV(a, 0.61);
    double sc = 0;
    for (double c : a.c) sc = std::max(sc, std::abs(c));
    for (int k = 0; k < 30; ++k) {
      const double u = a.u0 + L(rng) * (a.u1 - a.u0), v = a.v0 + L(rng) * (a.v1 - a.v0);
      const double h = kFdStep;
      const double fu = (a.eval(u + h, v) - a.eval(u - h, v)) / (2 * h);
      const double fv = (a.eval(u, v + h) - a.eval(u, v - h)) / (2 * h);
      const double ds = std::max(sc, 1.0) * a.du * a.dv * 10;
      ASSERT_NEAR(au.eval(u, v), fu, kFdRel * ds) << "seed " << seed;
      ASSERT_NEAR(av.eval(u, v), fv, kFdRel * ds) << "seed " << seed;
      ASSERT_NEAR((u <= l.u1 ? l : r).eval(u, v), a.eval(u, v), kRel * sc) << "seed " << seed;
      ASSERT_NEAR((v <= b.v1 ? b : t).eval(u, v), a.eval(u, v), kRel * sc) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace sv
