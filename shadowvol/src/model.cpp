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

}  // namespace sv
