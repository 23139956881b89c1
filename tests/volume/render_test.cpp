/// The renderer's shadows against an independent ray-traced oracle: per pixel, the visible
/// point found by a ray from the eye against the OpenCASCADE shape, then a ray from it toward
/// the light (IntCurvesFace_ShapeIntersector). Outside a one-pixel band around the oracle's own
/// shadow and coverage edges, at most 0.1 % of the surface pixels may disagree (issue 6's bar).
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <gp_Lin.hxx>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"
#include "render/renderer.h"
#include "shadowvol/casting.h"
#include "shadowvol/contours.h"
#include "shadowvol/trim.h"
#include "shadow_oracle.h"

namespace sv::test {
namespace {

/// At most this fraction of the commonly covered pixels may disagree on shadow outside the band,
/// and this fraction in all (the band included).
constexpr double kMaxOutsideBandFraction = 0.001;
constexpr double kMaxMismatchFraction = 0.01;
/// The band: pixels within this many pixels of an edge of the oracle's shadow or coverage.
constexpr int kEdgeRadius = 1;
/// The oracle's shadow rays start this far (relative to the diagonal) back toward the eye.
constexpr double kOracleLiftRel = 1e-6;

struct Oracle {
  std::vector<int> covered, shadowed;  // per pixel
};

/// Per light, the oracle's coverage and shadow: one ray from the eye per pixel, then one ray
/// toward each light from the visible point.
std::vector<Oracle> rayTrace(const TopoDS_Shape& shape, const render::Camera& cam, const std::vector<Light>& lights, double diag) {
  const render::View view = render::makeView(cam, 0.0);
  IntCurvesFace_ShapeIntersector X;
  X.Load(shape, kRayTol);
  std::vector<std::unique_ptr<ShadowOracle>> toLight;  // not movable (the intersector)
  for (const Light& light : lights) toLight.push_back(std::make_unique<ShadowOracle>(shape, light));
  std::vector<Oracle> o(lights.size());
  for (Oracle& ol : o) {
    ol.covered.assign(static_cast<size_t>(cam.width) * cam.height, 0);
    ol.shadowed = ol.covered;
  }
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i) {
      const glm::dvec3 d = view.ray(i, j);
      X.Perform(gp_Lin(gp_Pnt(cam.eye.x, cam.eye.y, cam.eye.z), gp_Dir(d.x, d.y, d.z)), 0.0, Precision::Infinite());
      if (!X.IsDone() || X.NbPnt() == 0) continue;
      double w = INFINITY;
      for (int k = 1; k <= X.NbPnt(); ++k) w = std::min(w, X.WParameter(k));
      const glm::dvec3 p = cam.eye + (w - kOracleLiftRel * diag) * d;
      const size_t at = static_cast<size_t>(j) * cam.width + i;
      for (size_t li = 0; li < lights.size(); ++li) {
        o[li].covered[at] = 1;
        o[li].shadowed[at] = toLight[li]->shadowed(p);
      }
    }
  return o;
}

Oracle rayTrace(const TopoDS_Shape& shape, const render::Camera& cam, const Light& light, double diag) {
  return rayTrace(shape, cam, std::vector<Light>{light}, diag).front();
}

struct Comparison {
  int common = 0, mismatched = 0, awayFromEdges = 0;
  std::string where;  ///< the first mismatches away from edges
};

/// The drawn shadow (per pixel, nonzero: shadowed) against the oracle's, where both see a surface.
Comparison compare(const render::Image& img, const std::vector<std::uint8_t>& drawn, const Oracle& o) {
  Comparison c;
  const int W = img.width, H = img.height;
  auto edge = [&](int i, int j) {
    const size_t k = static_cast<size_t>(j) * W + i;
    for (int dj = -kEdgeRadius; dj <= kEdgeRadius; ++dj)
      for (int di = -kEdgeRadius; di <= kEdgeRadius; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= W || b >= H) continue;
        const size_t m = static_cast<size_t>(b) * W + a;
        if (o.covered[m] != o.covered[k] || o.shadowed[m] != o.shadowed[k]) return true;
      }
    return false;
  };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      if (!o.covered[k] || !img.covered[k]) continue;
      ++c.common;
      if ((drawn[k] != 0) == (o.shadowed[k] != 0)) continue;
      ++c.mismatched;
      if (!edge(i, j) && c.awayFromEdges++ < 5)
        c.where += " (" + std::to_string(i) + "," + std::to_string(j) + ": drawn " + (drawn[k] ? "shadowed" : "lit") + ")";
    }
  return c;
}

/// The mask's shadow (some light occluded) against the oracle's.
Comparison compare(const render::Image& img, const Oracle& o) {
  std::vector<std::uint8_t> drawn(img.mask.size());
  for (size_t k = 0; k < drawn.size(); ++k) drawn[k] = img.shadowed(k) ? 1 : 0;
  return compare(img, drawn, o);
}

struct Sample {
  TopoDS_Shape shape;
  Model model;
};

Sample loadSample(const std::string& name) {
  Sample s;
  const std::string path = std::string(SV_SAMPLES_DIR) + "/" + name;
  STEPControl_Reader r;
  EXPECT_EQ(r.ReadFile(path.c_str()), IFSelect_RetDone);
  r.TransferRoots();
  s.shape = r.OneShape();
  const occ::ReadResult m = occ::readStep(path);
  EXPECT_EQ(m.status, occ::ReadStatus::Ok) << m.message;
  s.model = m.model;
  return s;
}

render::SceneLight sceneLight(const Model& model, const Light& light) {
  render::SceneLight sl{light, glm::dvec3(1.0), {}};
  const LightContours lc = modelContours(model, light);
  const double L = castLength(model.box);
  for (const Contour& c : lc.contours) {
    const CastResult r = castContour(c.xyz, light, L);
    EXPECT_TRUE(r.ok) << r.message;
    sl.shadows.push_back({r.surface, c.occlusion});
  }
  return sl;
}

/// Renders the view and compares its shadow mask with the oracle's; returns the render's stats.
render::RenderStats expectShadowsMatch(const Sample& s, const render::Camera& cam, const Light& light, int expectedEyeCount,
                                       double minShadowedFraction = 0.05) {
  render::RenderStats stats;
  const render::Image img = render::renderScene(s.model, {sceneLight(s.model, light)}, cam, render::RenderOptions{}, &stats);
  EXPECT_EQ(stats.eyeCounts.size(), 1u);
  if (!stats.eyeCounts.empty()) {
    EXPECT_EQ(stats.eyeCounts[0], expectedEyeCount);
  }
  const Oracle o = rayTrace(s.shape, cam, light, s.model.box.diagonal());
  const Comparison c = compare(img, o);
  int shadowedPixels = 0;
  for (int v : o.shadowed) shadowedPixels += v;
  EXPECT_GT(c.common, cam.width * cam.height / 10);
  EXPECT_GT(shadowedPixels, minShadowedFraction * c.common) << "the view should show shadows";
  EXPECT_LE(c.awayFromEdges, kMaxOutsideBandFraction * c.common)
      << c.mismatched << " mismatches of " << c.common << "; outside the band:" << c.where;
  EXPECT_LE(c.mismatched, kMaxMismatchFraction * c.common) << c.mismatched << " of " << c.common;
  return stats;
}

TEST(Render, TorusSphereShadowsMatchRayTracing) {
  const Sample s = loadSample("torus_sphere.step");
  render::Camera cam;
  cam.eye = {5, -9, 6};
  cam.target = {-0.8, -0.5, 1};
  cam.width = 320;
  cam.height = 224;
  expectShadowsMatch(s, cam, Light::directional(glm::dvec3(-1, -0.3, -0.5)), 0);
  expectShadowsMatch(s, cam, Light::point(glm::dvec3(6.9, 2.1, 5)), 0);
}

TEST(Render, EyeInsideAShadowVolume) {
  // The eye in the torus's shadow (the ray from it toward the light crosses the torus twice),
  // looking at the sphere and the torus: every pixel starts from count 2, not 0.
  const Sample s = loadSample("torus_sphere.step");
  const Light light = Light::directional(glm::dvec3(-1, -0.3, -0.5));
  render::Camera cam;
  cam.eye = glm::dvec3(0, 1.9, 1.5) + 2.5 * glm::normalize(light.v);  // behind the torus's tube, seen from the light
  cam.target = {3.4, 0.6, 2.2};
  cam.width = 160;
  cam.height = 112;
  expectShadowsMatch(s, cam, light, 2);
}

TEST(Render, NearPlaneCuttingAShadowVolume) {
  // The eye half the near distance (1e-4 of the diagonal) outside the sphere's shadow surface,
  // looking into the shadow: the rays cross the surface before the near plane, so the pixels
  // must start from the count of their near-plane points (2), not the eye's (0).
  const Sample s = loadSample("torus_sphere.step");
  const Light light = Light::directional(glm::dvec3(-1, -0.3, -0.5));
  const LightContours lc = modelContours(s.model, light);
  const Contour* sphere = nullptr;
  for (const Contour& c : lc.contours)
    if (s.model.faces[c.sourceFace].originalType == SurfaceType::Sphere) sphere = &c;
  ASSERT_NE(sphere, nullptr);
  const CastResult cast = castContour(sphere->xyz, light, castLength(s.model.box));
  ASSERT_TRUE(cast.ok);
  const BSplineSurface& S = cast.surface;
  const double t = S.u0() + 0.3 * (S.u1() - S.u0());
  const double v = 1.0 / glm::length(S.eval(t, 1) - S.eval(t, 0));  // 1 unit down the ruling
  const glm::dvec3 q = S.eval(t, v), N = glm::normalize(S.normal(t, v));
  const double nearDist = 1e-4 * s.model.box.diagonal();  // the renderer's near plane
  render::Camera cam;
  cam.eye = q + 0.5 * nearDist * N;
  cam.target = q - N - glm::dvec3(0, 0, 0.6);
  cam.fovDeg = 60;
  cam.width = 160;
  cam.height = 112;
  expectShadowsMatch(s, cam, light, 0);
}

TEST(Render, SkipsWhatTheViewDoesNotNeed) {
  // Looking at the sphere from close by: the torus's and the slab's shadow surfaces are
  // behind the eye or beside every visible pixel, culled and counted; the image is unchanged.
  const Sample s = loadSample("torus_sphere.step");
  const Light light = Light::directional(glm::dvec3(-1, -0.3, -0.5));
  render::Camera cam;
  cam.eye = {3.4 + 2.5, 0.6 - 0.2, 2.2 + 0.4};
  cam.target = {3.4, 0.6, 2.2};
  cam.fovDeg = 25;
  cam.width = 120;
  cam.height = 84;
  const render::RenderStats stats = expectShadowsMatch(s, cam, light, 0, 0.01);
  EXPECT_GT(stats.shadowSurfacesCulled, 0);
  EXPECT_LT(stats.shadowSurfacesCulled, stats.shadowSurfaces);
  EXPECT_EQ(stats.lightsSkipped, 0);  // some of its surfaces are drawn
  // Looking up into the empty sky: nothing visible, every surface culled, the light skipped.
  cam.eye = {0, 0, 20};
  cam.target = {0, 0, 30};
  cam.up = {0, 1, 0};
  render::RenderStats sky;
  render::renderScene(s.model, {sceneLight(s.model, light)}, cam, render::RenderOptions{}, &sky);
  EXPECT_EQ(sky.shadowSurfacesCulled, sky.shadowSurfaces);
  EXPECT_EQ(sky.lightsSkipped, 1);
}

TEST(Render, PawnSelfShadow) {
  const Sample s = loadSample("pawn.step");
  render::Camera cam;
  cam.eye = {3, -5, 3};
  cam.target = {0, 0, 1};
  cam.width = 160;  // OpenCASCADE's rays on the pawn's rational faces are slow: a small view
  cam.height = 112;
  expectShadowsMatch(s, cam, Light::directional(glm::dvec3(-0.5, -0.35, -0.8)), 0);
}

TEST(Render, TeapotMugOpenAndClosedShadows) {
  const Sample s = loadSample("teapot_mug.step");
  render::Camera cam;
  cam.eye = {6, -9, 7};
  cam.target = {0.5, 0.5, 1.2};
  cam.width = 240;
  cam.height = 168;
  expectShadowsMatch(s, cam, Light::directional(glm::dvec3(0.7, 0.35, -0.62)), 0);
  expectShadowsMatch(s, cam, Light::point(glm::dvec3(6, 4, 8)), 0);
}

TEST(Render, TrimRowsClassifyAsPoints) {
  // The tessellator classifies a grid's cell centres a row at a time (TrimRegion::insideRow):
  // the same answers as TrimRegion::inside point by point, on the teapot's and mug's trimmed
  // faces (rows through loop vertices included: every polygon vertex's v is a row).
  const Sample s = loadSample("teapot_mug.step");
  int trimmed = 0, insideCount = 0, points = 0;
  for (const Face& f : s.model.faces) {
    const TrimRegion trim(f, s.model);
    if (trim.wholeDomain()) continue;
    ++trimmed;
    const BSplineSurface& S = f.surface;
    std::vector<double> us, vs;
    for (int i = 0; i <= 40; ++i) us.push_back(S.u0() + (S.u1() - S.u0()) * i / 40.0);
    for (int j = 0; j <= 36; ++j) vs.push_back(S.v0() + (S.v1() - S.v0()) * j / 36.0);
    for (const auto& poly : trim.polygons())
      for (size_t k = 0; k < poly.size(); k += 23) vs.push_back(poly[k].y);
    std::vector<std::uint8_t> row;
    for (double v : vs) {
      trim.insideRow(v, us, row);
      ASSERT_EQ(row.size(), us.size());
      for (size_t i = 0; i < us.size(); ++i) {
        ASSERT_EQ(row[i] != 0, trim.inside({us[i], v})) << "face " << f.name << " at (" << us[i] << ", " << v << ")";
        insideCount += row[i];
        ++points;
      }
    }
  }
  EXPECT_GT(trimmed, 0);
  EXPECT_GT(insideCount, 0);
  EXPECT_LT(insideCount, points);
}

TEST(Render, TwelveLightsEachMatchTheirRays) {
  // Twelve directional lights 35 to 79 degrees high, all around the torus and the sphere: each
  // light's own occlusion (Image::occluded) against the rays toward that light — lights 8 to 11
  // included (a byte of bits per pixel used to fold them into bit 7).
  const Sample s = loadSample("torus_sphere.step");
  std::vector<Light> dirs;
  std::vector<render::SceneLight> lights;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * M_PI * k / 12 + 0.2, e = (35 + 4 * k) * M_PI / 180;
    dirs.push_back(Light::directional(-glm::dvec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e))));
    lights.push_back(sceneLight(s.model, dirs.back()));
    lights.back().colour = glm::dvec3(1.0 / std::sqrt(12.0));
  }
  render::Camera cam;
  cam.eye = {5, -9, 6};
  cam.target = {-0.8, -0.5, 1};
  cam.width = 160;
  cam.height = 112;
  render::RenderStats stats;
  const render::Image img = render::renderScene(s.model, lights, cam, render::RenderOptions{}, &stats);
  ASSERT_EQ(img.occluded.size(), 12u);
  const std::vector<Oracle> o = rayTrace(s.shape, cam, dirs, s.model.box.diagonal());
  std::vector<int> shadowedBy(12, 0);
  for (size_t li = 0; li < 12; ++li) {
    const Comparison c = compare(img, img.occluded[li], o[li]);
    for (size_t k = 0; k < o[li].shadowed.size(); ++k) shadowedBy[li] += o[li].covered[k] && o[li].shadowed[k] && img.covered[k];
    EXPECT_GT(shadowedBy[li], 0.02 * c.common) << "light " << li << ": the view should show its shadow";
    EXPECT_LE(c.awayFromEdges, kMaxOutsideBandFraction * c.common)
        << "light " << li << ": " << c.mismatched << " mismatches of " << c.common << "; outside the band:" << c.where;
    EXPECT_LE(c.mismatched, kMaxMismatchFraction * c.common) << "light " << li;
  }
  // The lights' shadows differ (each light has its own; a shared bit would repeat one).
  for (size_t li = 1; li < 12; ++li) EXPECT_NE(img.occluded[li], img.occluded[li - 1]) << "light " << li;
}

}  // namespace
}  // namespace sv::test
