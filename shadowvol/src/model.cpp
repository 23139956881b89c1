#include "shadowvol/model.h"

namespace sv {

const char* toString(SurfaceType t) {
  switch (t) {
    case SurfaceType::Plane: return "plane";
    case SurfaceType::Cylinder: return "cylinder";
    case SurfaceType::Cone: return "cone";
    case SurfaceType::Sphere: return "sphere";
    case SurfaceType::Torus: return "torus";
    case SurfaceType::BSpline: return "bspline";
    case SurfaceType::Bezier: return "bezier";
    case SurfaceType::Revolution: return "revolution";
    case SurfaceType::Extrusion: return "extrusion";
    case SurfaceType::Offset: return "offset";
    case SurfaceType::Other: return "other";
  }
  return "other";
}

const char* toString(EdgeKind k) {
  switch (k) {
    case EdgeKind::Shared: return "shared";
    case EdgeKind::Free: return "free";
    case EdgeKind::Seam: return "seam";
    case EdgeKind::Degenerate: return "degenerate";
    case EdgeKind::NonManifold: return "non-manifold";
  }
  return "free";
}

glm::dvec3 outwardUnitNormal(const Face& f, double u, double v) {
  const glm::dvec3 n = f.surface.normal(u, v);
  const double l = glm::length(n);
  if (!(l > 0)) return glm::dvec3(0.0);
  return (f.reversed ? -1.0 : 1.0) * n / l;
}

}  // namespace sv
