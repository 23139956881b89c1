#pragma once
/// \file bezier_extraction.h
/// Bézier extraction: a B-spline surface as its grid of homogeneous Bézier patches.
#include "shadowvol/bezier_patch.h"
#include "shadowvol/bspline_surface.h"

namespace sv {

/// The homogeneous Bézier patches of s, one per non-empty knot span (exact: knot insertion to
/// full multiplicity, NURBS Book A5.6 by repeated A5.1).
PatchGrid<glm::dvec4> bezierPatches(const BSplineSurface& s);

}  // namespace sv
