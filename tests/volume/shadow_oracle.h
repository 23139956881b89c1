#pragma once
/// The tests' independent shadow oracle: whether a point is in shadow, decided by a ray from it
/// toward the light against the OpenCASCADE shape (IntCurvesFace_ShapeIntersector), which knows
/// nothing of contours or shadow surfaces.
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <Precision.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Lin.hxx>

#include <glm/glm.hpp>

#include "shadowvol/normal_field.h"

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

}  // namespace sv::test
