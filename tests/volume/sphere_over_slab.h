#pragma once
/// A sphere over a ground slab, built with OpenCASCADE in the test, and its analytic shadow
/// oracle for directional lights: per pixel, the ray from the eye meets the sphere or the slab's
/// box (closed-form intersections); a visible point is in a light's shadow when its outward
/// normal does not face the light, or (on the slab) when the ray from it toward the light meets
/// the sphere. Grazing points (|n̂·l̂| below kGrazingCos) decide nothing.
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

/// The scene: a sphere of radius kSphereR at kSphereC over the slab [-kSlabS, kSlabS]² × [-kSlabT, 0].
inline const glm::dvec3 kSphereC(0.3, -0.2, 2.2);
inline constexpr double kSphereR = 0.8, kSlabS = 6.0, kSlabT = 0.2;
/// Pixels whose visible point's light cosine is below this decide nothing (grazing).
inline constexpr double kGrazingCos = 1e-3;

/// The scene written by STEPControl_Writer and read back by the bridge (as any STEP file);
/// withSlab false: the sphere alone.
inline Model sphereOverSlab(bool withSlab = true) {
  BRepPrimAPI_MakeSphere sphere(gp_Pnt(kSphereC.x, kSphereC.y, kSphereC.z), kSphereR);
  BRepPrimAPI_MakeBox slab(gp_Pnt(-kSlabS, -kSlabS, -kSlabT), 2 * kSlabS, 2 * kSlabS, kSlabT);
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  if (withSlab) b.Add(c, slab.Shape());
  b.Add(c, sphere.Shape());
  const std::string dir = std::filesystem::temp_directory_path() / ("sv_sphere_over_slab_" + std::to_string(::getpid()));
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

/// The light's shadow surfaces, computed and cast as the render command does.
inline render::SceneLight sceneLight(const Model& model, const Light& light, double brightness = 1.0) {
  render::SceneLight sl{light, glm::dvec3(brightness), {}};
  const LightContours lc = modelContours(model, light);
  for (const Contour& c : lc.contours) {
    const CastResult r = castContour(c.xyz, light, castLength(model.box));
    EXPECT_TRUE(r.ok) << r.message;
    sl.shadows.push_back({r.surface, c.occlusion});
  }
  return sl;
}

/// First positive hit of o + t·d with the sphere, or infinity.
inline double sphereHit(const glm::dvec3& o, const glm::dvec3& d) {
  const glm::dvec3 oc = o - kSphereC;
  const double bq = glm::dot(oc, d), cq = glm::dot(oc, oc) - kSphereR * kSphereR, disc = bq * bq - cq;
  if (disc < 0) return INFINITY;
  const double t0 = -bq - std::sqrt(disc), t1 = -bq + std::sqrt(disc);
  return t0 > 0 ? t0 : (t1 > 0 ? t1 : INFINITY);
}

/// Per pixel and light (directional, direction of travel in `lights`): 0 nothing seen, 1 lit,
/// 2 shadowed, 3 seen but grazing. Indexed [light][pixel].
inline std::vector<std::vector<int>> analyticShadows(const render::Camera& cam, const std::vector<glm::dvec3>& lights) {
  const render::View view = render::makeView(cam, 0.0);
  const size_t npix = static_cast<size_t>(cam.width) * cam.height;
  std::vector<std::vector<int>> out(lights.size(), std::vector<int>(npix, 0));
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i) {
      const glm::dvec3 o = cam.eye, d = view.ray(i, j);
      const double tSphere = sphereHit(o, d);
      // The slab: the ray's entry into the box (slabs method) and the axis of entry.
      double tin = 0, tout = INFINITY;
      int axis = -1;
      const glm::dvec3 lo(-kSlabS, -kSlabS, -kSlabT), hi(kSlabS, kSlabS, 0);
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
      if (std::isinf(tSphere) && std::isinf(tSlab)) continue;
      const size_t k = static_cast<size_t>(j) * cam.width + i;
      const bool onSphere = tSphere < tSlab;
      const glm::dvec3 p = o + (onSphere ? tSphere : tSlab) * d;
      glm::dvec3 n = (p - kSphereC) / kSphereR;
      if (!onSphere) {
        n = glm::dvec3(0.0);
        n[axis] = d[axis] > 0 ? -1 : 1;  // the face the ray enters through
      }
      for (size_t li = 0; li < lights.size(); ++li) {
        const glm::dvec3 l = -glm::normalize(lights[li]);
        const double nl = glm::dot(n, l);
        if (std::abs(nl) < kGrazingCos) out[li][k] = 3;
        else if (nl < 0) out[li][k] = 2;
        else out[li][k] = !onSphere && std::isfinite(sphereHit(p, l)) ? 2 : 1;
      }
    }
  return out;
}

/// Pixels of one light's rendering that disagree with the oracle away from its edges.
struct Comparison {
  int common = 0, outside = 0, shadowed = 0;
  std::string where;
};

/// occluded: the renderer's per-pixel answer for the light (1 shadowed); oracle: as above.
/// Pixels within edgeRadius of a change of the oracle's value are the band.
inline Comparison compareShadows(int W, int H, const std::vector<std::uint8_t>& covered, const std::vector<std::uint8_t>& occluded,
                                 const std::vector<int>& oracle, int edgeRadius = 1) {
  Comparison c;
  auto inBand = [&](int i, int j) {
    const int v = oracle[static_cast<size_t>(j) * W + i];
    for (int dj = -edgeRadius; dj <= edgeRadius; ++dj)
      for (int di = -edgeRadius; di <= edgeRadius; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= W || b >= H) continue;
        if (oracle[static_cast<size_t>(b) * W + a] != v) return true;
      }
    return false;
  };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      if ((oracle[k] != 1 && oracle[k] != 2) || !covered[k]) continue;
      ++c.common;
      c.shadowed += oracle[k] == 2;
      const bool drawnShadowed = occluded[k] != 0;
      if (drawnShadowed == (oracle[k] == 2) || inBand(i, j)) continue;
      if (c.outside++ < 5)
        c.where += " (" + std::to_string(i) + "," + std::to_string(j) + ": drawn " + (drawnShadowed ? "shadowed" : "lit") + ")";
    }
  return c;
}

}  // namespace sv::test
