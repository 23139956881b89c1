// Tests of model_silhouettes.h on a model of three spheres of known radii: under a directional
// light each face's silhouette is its great circle, so the faces' curve lengths are 2πr_k, in
// the model's face order whatever the thread count; the progress callback sees every face; a
// cancel flag set before the call leaves the faces unfinished, none dropped.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>

#include "analytic_surfaces.h"
#include "shadowvol/cancel.h"
#include "shadowvol/model_silhouettes.h"

namespace sv {
namespace {

const double kRadii[3] = {0.5, 1.0, 2.0};

Model spheres() {
  Model m;
  for (int k = 0; k < 3; ++k) {
    Face f;
    f.surface = test::sphere(kRadii[k], glm::dvec3(5.0 * k, 0, 0));
    m.faces.push_back(f);
    m.box.add(glm::dvec3(5.0 * k, 0, 0) - glm::dvec3(kRadii[k]));
    m.box.add(glm::dvec3(5.0 * k, 0, 0) + glm::dvec3(kRadii[k]));
  }
  return m;
}

double curveLength(const FaceSilhouettes& f) {
  double l = 0;
  for (const SilhouetteCurve& c : f.curves) l += c.length;
  return l;
}

TEST(ModelSilhouettes, EachSphereGivesItsGreatCircleInFaceOrder) {
  const Model m = spheres();
  const Light light = Light::directional({0.2, 0.4, -1.0});
  for (int threads : {1, 3}) {
    ModelSilhouetteOptions o;
    o.threads = threads;
    int calls = 0;
    std::mutex mu;
    o.progress = [&](int done, int total) {
      std::lock_guard<std::mutex> lock(mu);
      ++calls;
      EXPECT_EQ(total, 3);
      EXPECT_LE(done, total);
    };
    const ModelSilhouettes r = modelSilhouettes(m, light, o);
    ASSERT_EQ(r.faces.size(), 3u);
    EXPECT_EQ(calls, 3);
    EXPECT_EQ(r.unfinishedFaces, 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(r.faces[k].finished) << "face " << k;
      // SilhouetteCurve::length is the polyline of the fit's dense check samples: a circle's
      // comes out short by about 1e-5 of it (measured 1.07e-5 here).
      EXPECT_NEAR(curveLength(r.faces[k]), 2 * M_PI * kRadii[k], 3e-5 * 2 * M_PI * kRadii[k]) << "threads " << threads << " face " << k;
    }
  }
}

TEST(ModelSilhouettes, ACancelledRunReportsEveryFaceUnfinished) {
  const Model m = spheres();
  CancelToken cancel;
  cancel.cancel();
  ModelSilhouetteOptions o;
  o.cancel = &cancel;
  const ModelSilhouettes r = modelSilhouettes(m, Light::directional({0, 0, -1}), o);
  ASSERT_EQ(r.faces.size(), 3u);
  for (const FaceSilhouettes& f : r.faces) {
    EXPECT_FALSE(f.finished);
    EXPECT_TRUE(f.curves.empty());
  }
  EXPECT_EQ(r.unfinishedFaces, 3);
}

}  // namespace
}  // namespace sv
