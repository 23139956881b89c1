#pragma once
/// \file occlusion_counts.h
/// Section 5 of the paper (Rendering, the scan-line approach): the shadow surfaces of a light
/// are not drawn but counted. Along each pixel's ray from the eye to its visible point, every
/// shadow surface crossed where it faces the eye (its normal points out of the shadow, Def. 2:
/// the ray enters the shadow) adds its occlusion count, every one crossed where it faces away
/// subtracts it (2 for silhouettes and shared edges, 1 for open boundaries); the light is left
/// out of the shading where the total is positive. The total starts from the eye's own count:
/// the number of the model's sheets between the eye and the light.
///
/// Crossings are taken from the rasterised shadow surfaces (the classic z-pass count, one
/// add per fragment) where they are unambiguous: the fragment's depth is farther from the
/// visible point's than its triangle's depth error bound (occlusion_counts.cpp,
/// triangleCounts). Elsewhere — within the bound, where the surface folds in the view, where
/// Newton did not settle the visible point (then CountingOptions::band), or between the eye and
/// the near plane — the ray's exact crossings with the ruled surface decide.
#include <vector>

#include "render/renderer.h"
#include "scan_convert.h"
#include "shadowvol/ray_caster.h"

namespace sv::render {

/// The count a point starts from for `light`: how many of the model's faces the segment from
/// `eye` toward the light crosses (to infinity for a directional light), from their exact
/// crossings (sv::RayCaster). A segment through an edge shared by faces, a pole or a seam, or
/// grazing a face, is ambiguous: then it is cast from the eye moved by tol::kEyeNudgeRel·diag
/// across it (fixed directions, deterministic); -1 when every try was ambiguous (the eye on a
/// shadow surface, within rounding).
int eyeOcclusionCount(const RayCaster& caster, const glm::dvec3& eye, const Light& light, double diag);

/// Settings of a counting pass (from RenderOptions and the model's diagonal).
struct CountingOptions {
  double tolPixels = 0.5;  ///< screen-space tessellation tolerance of the shadow surfaces
  double bias = 0;         ///< a crossing counts when it is this far in front of the visible point (model units)
  double band = 0;         ///< fragments within this of a visible point not on its face (Newton did not settle) are refined (model units)
  int threads = 0;         ///< worker threads (0 = all hardware threads)
  const CancelToken* cancel = nullptr;  ///< stops before the next surface (may be null)
};

/// Per pixel, the occlusion count of its visible point for one light: eyeCount plus the signed
/// occlusion counts of the shadow surfaces crossed between the eye and the visible point
/// (pixels with no visible point keep eyeCount). The surfaces are shared among worker threads
/// that add into integer buffers of their own, summed afterwards: the result does not depend on
/// the thread count. Adds to stats' shadowSurfaces, shadowSurfacesCulled, shadowTriangles,
/// fragmentsRefined, nearPlaneCuts and lightsSkipped.
std::vector<int> occlusionCounts(const std::vector<ShadowSurface>& shadows, int eyeCount, const View& view,
                                 const VisibleSurface& visible, const CountingOptions& options, RenderStats& stats);

}  // namespace sv::render
