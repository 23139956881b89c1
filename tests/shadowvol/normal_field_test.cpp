// Tests of normal_field.h (Eq. 1, 2, 4): the symbolic normal numerator and silhouette fields of
// each Bézier patch against the evaluator's Su × Sv, V·n and (S − l)·n at random points.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/bezier_extraction.h"
#include "shadowvol/normal_field.h"
#include "shadowvol/tolerances.h"

namespace sv {
namespace {

constexpr double kRel = tol::kSymbolicRelative;
constexpr int kSeeds = 60;

/// Eq. 1, 2, 4 on random B-spline surfaces of degrees 1–7: the symbolic numerator agrees with
/// Su × Sv from the evaluator (scaled by w³), and the fields' values with V·n and (S − l)·n.
TEST(NormalField, SymbolicNormalEqualsEvaluatedNormal) {
  for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> D(1, 7);
    const bool rational = seed % 2 == 1;
    const BSplineSurface s = test::randomSurface(rng, D(rng), D(rng), rational);
    const PatchGrid<glm::dvec4> g = bezierPatches(s);
    const glm::dvec3 V = glm::normalize(glm::dvec3(0.3, -0.7, 0.5));
    const glm::dvec3 l(2.0, 1.5, 3.0);
    std::uniform_real_distribution<double> L(0.0, 1.0);
    for (const auto& P : g.patches) {
      const auto N = normalNumerator(P);
      const auto Fd = silhouetteField(P, Light::directional(V));
      const auto Fp = silhouetteField(P, Light::point(l));
      for (int k = 0; k < 8; ++k) {
        const double u = P.u0 + L(rng) * (P.u1 - P.u0), v = P.v0 + L(rng) * (P.v1 - P.v0);
        const SurfaceDerivs Dv = s.derivs(u, v);
        const glm::dvec3 n = glm::cross(Dv.Su, Dv.Sv);
        const double w = rational ? P.eval(u, v).w : 1.0;
        const double w3 = w * w * w;
        const double sc = glm::length(Dv.Su) * glm::length(Dv.Sv) + 1e-300;
        ASSERT_LE(glm::length(N.eval(u, v) / w3 - n), kRel * sc) << "seed " << seed;
        ASSERT_NEAR(Fd.eval(u, v) / w3, glm::dot(V, n), kRel * sc) << "seed " << seed;
        const double dl = glm::length(Dv.S - l);
        ASSERT_NEAR(Fp.eval(u, v) / (w3 * w), glm::dot(Dv.S - l, n), kRel * sc * dl) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace sv
