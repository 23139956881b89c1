#pragma once
/// The tests' independent shadow oracle: whether a point is in shadow, decided by a ray from it
/// toward the light against the OpenCASCADE shape (IntCurvesFace_ShapeIntersector), which knows
/// nothing of contours or shadow surfaces.
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Precision.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Lin.hxx>

#include <glm/glm.hpp>
#include <vector>

#include "shadowvol/normal_field.h"
#include "shadowvol/ray_caster.h"

namespace sv::test {

/// The OCCT intersector's tolerance (model units, shapes of size ~1..10).
inline constexpr double kRayTol = 1e-9;

class ShadowOracle {
 public:
  ShadowOracle(const TopoDS_Shape& shape, const Light& light) : light_(light) { x_.Load(shape, kRayTol); }
  /// True iff the ray from q toward the light (to infinity, or up to a point light) meets the shape.
  bool shadowed(const glm::dvec3& q) {
    glm::dvec3 d;
    double far;
    if (light_.kind == Light::Kind::Directional) {
      d = -glm::normalize(light_.v);
      far = Precision::Infinite();
    } else {
      d = light_.v - q;
      far = glm::length(d);
      d /= far;
    }
    x_.Perform(gp_Lin(gp_Pnt(q.x, q.y, q.z), gp_Dir(d.x, d.y, d.z)), 0.0, far);
    return x_.IsDone() && x_.NbPnt() > 0;
  }
  /// How many times the last ray met the shape.
  int hits() const { return x_.NbPnt(); }

 private:
  Light light_;
  IntCurvesFace_ShapeIntersector x_;
};

/// The same question answered by sv::RayCaster on the model (exact ray–patch roots by Bézier
/// clipping; checked against OCCT in tests/occ_bridge/ray_caster_occt_test.cpp), which knows
/// nothing of contours either. Used where rays run nearly tangent to a face: there OCCT's
/// intersector misses the pair of close hits a ray makes just inside a silhouette (on the
/// pawn, 1e-7 of the diagonal inside a silhouette of curvature 0.6: OCCT 4 hits on both sides,
/// the ray caster 6 and 4).
class ExactShadowOracle {
 public:
  ExactShadowOracle(const RayCaster& caster, const Light& light) : caster_(caster), light_(light) {}
  /// True iff the ray from q toward the light (to infinity, or up to a point light) meets a face.
  bool shadowed(const glm::dvec3& q) {
    const bool directional = light_.kind == Light::Kind::Directional;
    const glm::dvec3 d = directional ? -glm::normalize(light_.v) : light_.v - q;
    last_ = caster_.hits(q, d, 0.0, directional ? kFar : 1.0);
    hits_ = static_cast<int>(last_.size());
    return hits_ > 0;
  }
  /// How many times the last ray met the faces.
  int hits() const { return hits_; }
  /// How many of the last ray's hits lie within r of c.
  int hitsWithin(const glm::dvec3& c, double r) const {
    int n = 0;
    for (const RayHit& h : last_) n += glm::length(h.p - c) <= r ? 1 : 0;
    return n;
  }

 private:
  static constexpr double kFar = 1e30;
  const RayCaster& caster_;
  Light light_;
  int hits_ = 0;
  std::vector<RayHit> last_;
};

}  // namespace sv::test
