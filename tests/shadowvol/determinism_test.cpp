// Determinism of the solver (issue 9): the same bytes out on reruns and whatever the thread
// count, over seeded random multi-face models and lights. Part of the stress label
// (`ctest -L stress`); SV_DETERMINISM_MODELS=N sets how many models (default 40).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "random_surfaces.h"
#include "shadowvol/contours.h"

namespace sv {
namespace {

/// Faces per random model.
constexpr int kFacesPerModel = 6;

/// Appends the bytes of a value (doubles compared bit for bit).
template <class T>
void put(std::string& out, const T& v) {
  const char* p = reinterpret_cast<const char*>(&v);
  out.append(p, sizeof v);
}
template <int Dim>
void put(std::string& out, const BSplineCurve<Dim>& c) {
  put(out, c.degree);
  put(out, c.rational);
  for (double k : c.knots) put(out, k);
  for (const auto& P : c.poles) put(out, P);
}

/// Everything modelContours returns except timings, as bytes.
std::string serialize(const LightContours& r) {
  std::string out;
  for (const FaceSilhouettes& f : r.interior.faces) {
    put(out, f.edgeOn);
    put(out, f.finished);
    out += f.message;
    for (const SilhouetteCurve& c : f.curves) {
      put(out, c.uv);
      put(out, c.xyz);
      put(out, c.closed);
      put(out, c.startEnd);
      put(out, c.endEnd);
      put(out, c.maxResidual);
      put(out, c.maxDistance);
      put(out, c.length);
    }
    for (const glm::dvec2& p : f.singularPoints) put(out, p);
    put(out, f.stats.patchesVisited);
    put(out, f.stats.patchesPruned);
    put(out, f.stats.leaves);
    put(out, f.stats.newtonSteps);
  }
  for (const Contour& c : r.contours) {
    put(out, c.kind);
    put(out, c.xyz);
    put(out, c.sourceFace);
    put(out, c.againstFaceNormal);
    put(out, c.length);
  }
  for (const std::string& p : r.problems) out += p;
  for (const ContourLoop& L : r.loops) {
    for (int k : L.contours) put(out, k);
    put(out, L.closed);
    put(out, L.maxGap);
  }
  return out;
}

TEST(SilhouetteStress, SameBytesOnRerunsAndForEveryThreadCount) {
  const int n = std::getenv("SV_DETERMINISM_MODELS") ? std::atoi(std::getenv("SV_DETERMINISM_MODELS")) : 40;
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(n); ++seed) {
    // A model of random faces side by side (no edges), and a light.
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> D(1, 5);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Model m;
    for (int f = 0; f < kFacesPerModel; ++f) {
      Face face;
      face.surface = test::randomSurface(rng, D(rng), D(rng), (seed + f) % 2 == 0);
      for (glm::dvec4& P : face.surface.poles) P += glm::dvec4(3.0 * f * P.w, 0, 0, 0);
      face.reversed = f % 3 == 0;
      face.sourceIndex = f;
      m.box.add(face.surface.poleBox());
      m.faces.push_back(std::move(face));
    }
    const Light L = seed % 2 == 0 ? Light::point(glm::dvec3(U(rng) * 9, U(rng) * 3, 4 + U(rng)))
                                  : Light::directional(glm::dvec3(U(rng), U(rng), -1.0));
    auto run = [&](int threads) {
      ContourOptions opt;
      opt.interior.threads = threads;
      return serialize(modelContours(m, L, opt));
    };
    const std::string one = run(1);
    EXPECT_EQ(one, run(1)) << "seed " << seed << ": a rerun differs";
    EXPECT_EQ(one, run(2)) << "seed " << seed << ": 2 threads differ from 1";
    EXPECT_EQ(one, run(4)) << "seed " << seed << ": 4 threads differ from 1";
  }
}

}  // namespace
}  // namespace sv
