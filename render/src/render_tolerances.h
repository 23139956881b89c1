#pragma once
/// \file render_tolerances.h
/// Every tolerance and fixed budget of the renderer, named and documented in one place.
/// Model-space lengths are relative to the model's bounding-box diagonal; screen-space ones are
/// in pixels.

namespace sv::render::tol {

/// Initial grid cells per Bézier span of a face, per direction.
inline constexpr int kStartCellsPerSpan = 4;
/// Trimmed faces: cells at most this many pixels across, so that the trim (decided per cell)
/// is drawn to about a pixel.
inline constexpr double kTrimCellPixels = 1.5;
/// Near plane distance relative to the model's diagonal.
inline constexpr double kNearRel = 1e-4;
/// Newton on ray–surface intersections: iterations, parameter step (relative to the domain)
/// and residual (relative to the distance along the ray) that count as settled.
inline constexpr int kRayNewton = 12;
inline constexpr double kRayNewtonStepRel = 1e-13;
inline constexpr double kRayNewtonResidualRel = 1e-9;
/// Exact ray / shadow-surface crossings: the rounding bound of the composed polynomial (ulps
/// of its largest term) and the root tolerance (relative to a segment's parameter range).
inline constexpr double kCrossingRoundingUlps = 64;
inline constexpr double kCrossingRootTolRel = 1e-12;
/// Surfaces whose pole box comes this close to the eye (in units of the near distance along
/// the widest pixel ray) are checked for crossings between the eye and the near plane.
inline constexpr double kNearSlack = 1.01;
/// Stretches of a shadow surface's rulings culled one by one.
inline constexpr int kCullChunks = 16;
/// Shadow-map depth bias, in texels of the map (the usual constant bias).
inline constexpr double kMapBiasTexels = 1.5;
/// A pixel behind both its neighbours by more than this (relative to depth) is a crack.
inline constexpr double kCrackDepthRel = 1e-3;
/// Rows per band of the Z-buffer's scan conversion (bands are drawn in parallel).
inline constexpr int kRasterBandRows = 8;
/// Display gamma of the PNG output.
inline constexpr double kGamma = 2.2;

/// The eye's count (eyeOcclusionCount): the segment from the eye toward the light is decided
/// by its exact crossings with the model's faces (sv::RayCaster). It is ambiguous when a
/// crossing grazes (|n̂·d̂| below kEyeGrazingCos) or two crossings lie within kEyeSameHitRel of
/// each other (a shared edge, a pole where patches meet, a seam): then the segment is cast
/// again from the eye moved by kEyeNudgeRel across the ray, in up to kEyeNudges fixed
/// directions. The count is constant off the shadow surfaces, so the moved eye has the eye's
/// count unless a shadow surface passes within kEyeNudgeRel of it (far inside the near plane,
/// kNearRel).
inline constexpr double kEyeGrazingCos = 1e-6;
inline constexpr double kEyeSameHitRel = 1e-7;
inline constexpr double kEyeNudgeRel = 1e-7;
inline constexpr int kEyeNudges = 8;

}  // namespace sv::render::tol
