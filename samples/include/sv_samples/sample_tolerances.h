#pragma once
/// \file Named tolerances of the sample generator (model units; the samples are about 10 units wide,
/// so a tolerance of 1e-4 is 1e-5 of a scene's bounding-box diagonal).

namespace sv::samples {

/// Interpolation tolerance of GeomAPI_Interpolate: two data points closer than this are confused.
constexpr double kInterpolationTolerance = 1e-7;

/// Sewing tolerance for the teapot patches: Newell's control points are given to 5 decimals, so
/// neighbouring patch boundaries agree to about 1e-5; 1e-4 joins them and nothing else (the lid
/// stands 0.1 inside the rim, the spout and the handle 0.05 and more off the body).
constexpr double kTeapotSewingTolerance = 1e-4;

/// Number of samples along a profile curve when checking that it is simple (z strictly increasing,
/// radius positive away from the axis).
constexpr int kProfileCheckSamples = 2000;

/// Largest distance allowed between an interpolating curve (pawn profile, mug handle spine) and
/// the polyline through its data points: catches overshoot, such as a loop where an end tangent
/// is too long (about 2 % of the pawn's height).
constexpr double kMaxInterpolationDeviation = 0.05;

/// Two points of a profile whose radius is below this lie on the axis.
constexpr double kOnAxisTolerance = 1e-9;

}  // namespace sv::samples
