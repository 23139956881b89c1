/// The eye inside a sphere's shadow column (issue 18): a sphere over a ground slab, the light
/// straight down, the eye between the slab and the sphere, looking outward and down at the slab
/// with a wide field of view. The oracle is analytic and per pixel: the ray from the eye meets
/// the sphere or the slab's box (closed-form intersections); a point of the slab's top face is in
/// shadow iff its distance from the sphere's vertical axis is less than the radius; a point of
/// the sphere iff its normal does not point up. Grazing pixels (the slab's vertical sides, the
/// sphere's equator) decide nothing. Outside a one-pixel band around the oracle's shadow and
/// coverage edges, at most 0.1 % of the surface pixels may disagree (issue 6's bar).
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRep_Builder.hxx>
#include <STEPControl_Writer.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Pnt.hxx>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"
#include "render/renderer.h"
#include "shadowvol/casting.h"
#include "shadowvol/contours.h"

namespace sv::test {
namespace {

constexpr double kMaxOutsideBandFraction = 0.001;
constexpr int kEdgeRadius = 1;
/// Pixels whose visible point's light cosine is below this decide nothing (grazing).
constexpr double kGrazingCos = 1e-3;

/// The scene: a sphere of radius kR at kC over the slab [-kS, kS]² × [-kT, 0].
const glm::dvec3 kC(0.3, -0.2, 2.2);
constexpr double kR = 0.8, kS = 6.0, kT = 0.2;

Model sphereOverSlab() {
  BRepPrimAPI_MakeSphere sphere(gp_Pnt(kC.x, kC.y, kC.z), kR);
  BRepPrimAPI_MakeBox slab(gp_Pnt(-kS, -kS, -kT), 2 * kS, 2 * kS, kT);
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  b.Add(c, slab.Shape());
  b.Add(c, sphere.Shape());
  const std::string dir = std::filesystem::temp_directory_path() / ("sv_eye_in_shadow_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/sphere_over_slab.step";
  STEPControl_Writer w;
  EXPECT_EQ(w.Transfer(c, STEPControl_AsIs), IFSelect_RetDone);
  EXPECT_EQ(w.Write(path.c_str()), IFSelect_RetDone);
  const occ::ReadResult r = occ::readStep(path);
  EXPECT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  std::filesystem::remove_all(dir);
  return r.model;
}

render::SceneLight sceneLight(const Model& model, const Light& light) {
  render::SceneLight sl{light, glm::dvec3(1.0), {}};
  const LightContours lc = modelContours(model, light);
  for (const Contour& c : lc.contours) {
    const CastResult r = castContour(c.xyz, light, castLength(model.box));
    EXPECT_TRUE(r.ok) << r.message;
    sl.shadows.push_back({r.surface, c.occlusion});
  }
  return sl;
}

/// Per pixel: 0 nothing seen, 1 lit, 2 shadowed, 3 seen but grazing (decides nothing).
std::vector<int> analyticMask(const render::Camera& cam) {
  const render::View view = render::makeView(cam, 0.0);
  std::vector<int> out(static_cast<size_t>(cam.width) * cam.height, 0);
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i) {
      const glm::dvec3 o = cam.eye, d = view.ray(i, j);
      // Sphere: |o + t d − C| = R.
      double tSphere = INFINITY;
      const glm::dvec3 oc = o - kC;
      const double bq = glm::dot(oc, d), cq = glm::dot(oc, oc) - kR * kR, disc = bq * bq - cq;
      if (disc >= 0) {
        const double t0 = -bq - std::sqrt(disc), t1 = -bq + std::sqrt(disc);
        tSphere = t0 > 0 ? t0 : (t1 > 0 ? t1 : INFINITY);
      }
      // Slab: the ray's entry into the box (slabs method), the axis of entry.
      double tin = 0, tout = INFINITY;
      int axis = -1;
      const glm::dvec3 lo(-kS, -kS, -kT), hi(kS, kS, 0);
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a) {
        if (d[a] == 0) {
          miss = o[a] < lo[a] || o[a] > hi[a];
          continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        if (ta > tin) {
          tin = ta;
          axis = a;
        }
        tout = std::min(tout, tb);
      }
      const double tSlab = !miss && tin <= tout && axis >= 0 ? tin : INFINITY;
      const size_t k = static_cast<size_t>(j) * cam.width + i;
      if (std::isinf(tSphere) && std::isinf(tSlab)) continue;
      if (tSphere < tSlab) {
        const glm::dvec3 n = (o + tSphere * d - kC) / kR;
        out[k] = std::abs(n.z) < kGrazingCos ? 3 : (n.z > 0 ? 1 : 2);
      } else if (axis != 2) {
        out[k] = 3;  // a vertical side of the slab: parallel to the light
      } else {
        const glm::dvec3 p = o + tSlab * d;
        const double r = glm::length(glm::dvec2(p.x - kC.x, p.y - kC.y));
        out[k] = d.z > 0 ? 2 : (r < kR ? 2 : 1);  // the bottom face (seen from below) faces away
      }
    }
  return out;
}

struct Comparison {
  int common = 0, outside = 0, shadowed = 0;
  std::string where;
};

Comparison compare(const render::Image& img, const std::vector<int>& oracle) {
  Comparison c;
  const int W = img.width, H = img.height;
  auto inBand = [&](int i, int j) {
    const int v = oracle[static_cast<size_t>(j) * W + i];
    for (int dj = -kEdgeRadius; dj <= kEdgeRadius; ++dj)
      for (int di = -kEdgeRadius; di <= kEdgeRadius; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= W || b >= H) continue;
        if (oracle[static_cast<size_t>(b) * W + a] != v) return true;
      }
    return false;
  };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      if (oracle[k] != 1 && oracle[k] != 2) continue;
      if (!img.covered[k]) continue;
      ++c.common;
      c.shadowed += oracle[k] == 2;
      const bool drawnShadowed = img.shadowed(k);
      if (drawnShadowed == (oracle[k] == 2) || inBand(i, j)) continue;
      if (c.outside++ < 5)
        c.where += " (" + std::to_string(i) + "," + std::to_string(j) + ": drawn " + (drawnShadowed ? "shadowed" : "lit") + ")";
    }
  return c;
}

void expectMatch(const Model& model, const render::SceneLight& light, const render::Camera& cam, double minShadow,
                 double maxShadow) {
  render::RenderStats stats;
  const render::Image img = render::renderScene(model, {light}, cam, render::RenderOptions{}, &stats);
  const std::vector<int> oracle = analyticMask(cam);
  const Comparison c = compare(img, oracle);
  ASSERT_EQ(stats.eyeCounts.size(), 1u);
  EXPECT_EQ(stats.eyeCounts[0], 2) << "the ray from the eye to the light crosses the sphere twice";
  EXPECT_GT(c.common, cam.width * cam.height / 4);
  EXPECT_GT(c.shadowed, minShadow * c.common) << "the view should show the sphere's shadow";
  EXPECT_LT(c.shadowed, maxShadow * c.common) << "the view should show lit slab";
  EXPECT_LE(c.outside, kMaxOutsideBandFraction * c.common) << c.outside << " of " << c.common << " outside the band:" << c.where;
}

TEST(Render, EyeInsideASphereShadowLookingAway) {
  const Model model = sphereOverSlab();
  const Light light = Light::directional(glm::dvec3(0, 0, -1));
  const render::SceneLight sl = sceneLight(model, light);
  render::Camera cam;
  cam.width = 200;
  cam.height = 140;
  cam.fovDeg = 100;
  // Off the sphere's axis, looking outward and down: the sphere's disc fills the bottom.
  cam.eye = kC + glm::dvec3(0.25, 0.1, -1.7);
  cam.target = cam.eye + glm::dvec3(3, 1, -1.2);
  expectMatch(model, sl, cam, 0.05, 0.6);
  // On the axis, straight under the sphere's pole, looking the other way.
  cam.eye = kC + glm::dvec3(0, 0, -1.5);
  cam.target = cam.eye + glm::dvec3(-2, 3, -1.5);
  expectMatch(model, sl, cam, 0.05, 0.6);
}

}  // namespace
}  // namespace sv::test
