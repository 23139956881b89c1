#pragma once
/// \file local_frame.h
/// A surface and a light moved together about the surface's pole-box centre, the frame in
/// which the exact fields of Eq. 2 and 4 are built. The fields are invariant under translating
/// both, and far from the origin (1e5 offsets) the products would otherwise cancel
/// catastrophically and no sign could be trusted.
#include <glm/vec3.hpp>

#include "shadowvol/bspline_surface.h"
#include "shadowvol/normal_field.h"

namespace sv {

struct LocalFrame {
  BSplineSurface surface;  ///< poles translated by −centre; collapsed sides made one point
  Light light;             ///< a point light translated likewise; directions unchanged
  glm::dvec3 centre{0.0};
  /// What the translation itself rounds (a few ulps of the original coordinates): the input
  /// uncertainty silhouetteFieldBound takes.
  double inputAbs = 0;
};

/// The frame for surface s and light; `diag` (model units, > 0) sets what "one point" means
/// when sides that collapse to a pole are snapped, so that F vanishes there exactly and is
/// divided out rather than left as rounding noise.
LocalFrame localFrame(const BSplineSurface& s, const Light& light, double diag);

}  // namespace sv
