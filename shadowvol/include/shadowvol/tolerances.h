#pragma once
/// \file tolerances.h
/// Every tolerance of the math core, named and documented in one place.
/// Parameter-space tolerances are relative to a knot span; model-space tolerances are
/// relative to the model's bounding-box diagonal.

namespace sv::tol {

/// Two knots closer than this (relative to the knot vector's range) are the same knot.
inline constexpr double kKnotEqual = 1e-12;

/// Relative agreement expected between a symbolic product and the product of evaluations
/// (used by tests as the acceptance bound; rounding of de Casteljau is far below it).
inline constexpr double kSymbolicRelative = 1e-12;

/// Default silhouette tolerance, relative to the bounding-box diagonal (issue 4): about
/// OpenCASCADE's confusion tolerance (1e-7 m) for a 1 m part.
inline constexpr double kDefaultModelTol = 1e-7;

/// Smallest and largest tolerance the solver accepts, relative to the diagonal.
inline constexpr double kMinModelTol = 1e-12;
inline constexpr double kMaxModelTol = 1e-1;

/// Input limits of the solver (validation.h): degrees up to kMaxDegree (the fields have degree
/// 3p − 1 per direction), coordinates and knots within ±kMaxCoordinate (products of three poles
/// stay far from overflow), a parameter domain wider than kMinDomainWidth (knots are compared at
/// kKnotEqual, absolute below a range of 1), weights whose max/min is at most kMaxWeightRatio.
inline constexpr int kMaxDegree = 15;
inline constexpr double kMaxCoordinate = 1e30;
inline constexpr double kMinDomainWidth = 1e-9;
inline constexpr double kMaxWeightRatio = 1e12;

/// Accessibility (accessibility.h, pull_search.h): n̂·d̂ below −kFacing faces the tool and
/// within ±kFacing a point is edge-on (unit vectors); a ray hit with |n̂·d̂| below kGraze is a
/// grazing touch, not a crossing; classification rays start kLiftRel (of the diagonal) off the
/// surface along its normal.
inline constexpr double kFacing = 1e-9;
inline constexpr double kGraze = 1e-12;
inline constexpr double kLiftRel = 1e-7;

/// Bound on denominators that may vanish (chord-length ratios, interpolation weights): keeps
/// a division finite without changing any non-degenerate value.
inline constexpr double kNoZeroDivide = 1e-300;

/// The silhouette solver (silhouette.cpp, section 3.1). Parameter-space values are relative to
/// the face's domain extent per axis; model-space ones to the diagonal or to the tolerance.
namespace silhouette {
/// Piece end points closer than this (relative to the domain extent per axis) are one node.
inline constexpr double kLinkRel = 1e-8;
/// Second, looser linking pass for ends left alone (roots near tangencies are ill-conditioned).
inline constexpr double kLinkLooseRel = 1e-5;
/// Newton projection onto F = 0 stops at this step size, relative to the domain extent.
inline constexpr double kProjectStepRel = 1e-15;
/// Bézier patches farther than this (relative to the larger domain extent) outside the trims
/// are not solved (see solve, step 1).
inline constexpr double kOutsideTrimMarginRel = 1e-3;
/// How far (relative to the domain extent) Newton may move a trim crossing of a chain from
/// its polygon's estimate onto the pcurve.
inline constexpr double kCrossingMaxMoveRel = 1e-3;
/// The fitter aims at this fraction of the tolerance, leaving room for what dense checking
/// between samples might find.
inline constexpr double kFitSafety = 0.5;
/// Smallest kink (sine of the angle between pole legs) that makes a C0 knot line a crease.
inline constexpr double kCreaseMinSin = 1e-9;
/// Patches whose weights differ by more than this factor are split before the field is built.
inline constexpr double kMaxPatchWeightRatio = 16.0;
/// ... but not below this size relative to the domain,
inline constexpr double kMinWeightSplitRel = 1.0 / 1024;
/// ... and not to pieces thinner than this ratio of their relative extents.
inline constexpr double kMaxWeightSplitAspect = 16.0;
/// A previous fit serves as the reference for new data once its error is below this fraction
/// of the segment's length.
inline constexpr double kTrustFitRel = 1e-3;
/// Residuals are not defined where |n| vanishes; below this (relative to |Su||Sv|) skip.
inline constexpr double kDegenerateNormalRel = 1e-12;
/// A uv point within this of an interior knot line or a periodic seam lies on it (the fit
/// puts a knot there).
inline constexpr double kOnKnotLineRel = 1e-11;
/// A knot-line run's parameter range beyond the period's ends by less than this (relative to
/// the period) is inside it.
inline constexpr double kSeamRangeRel = 1e-12;
/// A chain point within this fraction of the absolute tolerance of the previous one repeats it.
inline constexpr double kRepeatPointOfTol = 1e-3;
/// Fits are cubic for relative tolerances from this up, quintic below.
inline constexpr double kQuinticBelowTol = 1e-6;
/// A knot-line run shorter than this is of zero length.
inline constexpr double kZeroRunRel = 1e-14;
/// Pole legs shorter than this (relative to the diagonal) belong to a collapsed row and decide
/// no crease.
inline constexpr double kCollapsedRowRel = 1e-9;
/// A patch side whose poles are all within this (relative to the diagonal) is collapsed.
inline constexpr double kCollapsedSideRel = 1e-12;
/// A span whose fit error is not finite is split as if it missed by this factor.
inline constexpr double kUnmeasuredMissRatio = 1e6;
}  // namespace silhouette

/// Casting (casting.cpp, section 3.1).
namespace casting {
/// A point light closer than this to a contour (relative to the ruling length) lies on it.
inline constexpr double kLightOnContourRel = 1e-9;
/// Clipping: the margin (relative to the clip box's diagonal) within which the contour must
/// lie in the box and off a point light;
inline constexpr double kClipMarginRel = 1e-9;
/// ... and the parameter tolerance of the interval ends (relative to a Bézier segment); ends
/// closer than kClipMergeRel of the contour's range are one.
inline constexpr double kClipRootTolRel = 1e-14;
inline constexpr double kClipMergeRel = kClipRootTolRel * 1e3;
/// The rounding bound of the clipping polynomials' coefficients, in units of ε times their
/// largest magnitude.
inline constexpr double kClipRoundingUlps = 64;
}  // namespace casting

/// Contours and their orientation (contours.cpp, sections 3.2 and 4).
namespace contours {
/// Pieces shorter than this (relative to the curve's parameter range) are not cut off.
inline constexpr double kMinPieceRel = 1e-9;
/// |c''·n̂| (relative to |Suu| + |Suv| + |Svv| scaled by a², ab, b²) below this decides no
/// orientation: another point of the piece is used.
inline constexpr double kFlatRel = 1e-12;
/// A silhouette lies along a pcurve when its sample points are within this (relative to the
/// domain extent) of the pcurve's polygon.
inline constexpr double kAlongRel = 1e-6;
/// Ends on an edge join within this multiple of the edge's own tolerance.
inline constexpr double kEdgeTolFactor = 2.0;
/// A shared edge is smooth where its faces' unit outward normals differ by less than this
/// (the sine of the angle), tested at kSmoothSamples points of a piece: there a shared-edge
/// piece is a silhouette crossing the edge (alignCrossingPieces). Design creases are far
/// sharper; files' G1 edges agree to their modelling tolerance (2e-5 on ec_turbine-A).
inline constexpr double kSmoothEdgeSine = 1e-3;
/// A sharper shared edge is crossed the same way where the lit face's first-order fold lies
/// within kHiddenFoldRel of the diagonal of the shadow surface (foldHidden), its curvature
/// measured kCurvatureStepRel of the diagonal inside the edge.
inline constexpr double kHiddenFoldRel = 1e-6;
inline constexpr double kCurvatureStepRel = 1e-3;
/// Edge pieces: the first-order measure (C' × V)·inward, relative to |C'|·|V|, decides nothing
/// below kEdgeFlatRel (the face runs along the light at the edge, e.g. a vertical skirt under a
/// light straight down); then the face's points kEdgeSideSteps (fractions of its domain extent,
/// growing) inside the edge decide, by their displacement across the light.
inline constexpr double kEdgeFlatRel = 1e-9;
inline constexpr double kEdgeSideSteps[] = {1e-6, 1e-5, 1e-4, 1e-3, 1e-2};
}  // namespace contours

/// Shared-edge silhouettes and boundaries (edge_contours.cpp, Eq. 5).
namespace edges {
/// Offset into the face, relative to its domain extent, at which the side of a pcurve is
/// classified (far above the trim's 1e-9 margin, far below any real face's width).
inline constexpr double kInwardOffsetRel = 1e-6;
/// |V̂·n̂| below this next to an edge counts as edge-on there.
inline constexpr double kOneSidedZero = 1e-13;
/// Sign changes are located to this fraction of each composed piece's parameter interval.
inline constexpr double kRootParamTolRel = 1e-13;
/// Roots of the two faces' fields closer than this (relative to the edge's range) coincide:
/// the interval between them holds no midpoint worth classifying.
inline constexpr double kSameRootRel = 1e-12;
}  // namespace edges

/// The exact ray caster (ray_caster.cpp): local parameters are a Bézier patch's [0, 1]²;
/// model-space values are relative to the model's diagonal.
namespace rays {
/// Sign pruning: a coefficient of f_k within this of 0 (relative to the model's diagonal times
/// the patch's largest weight) counts as 0, so rounding of de Casteljau never prunes a root on
/// a sub-patch border.
inline constexpr double kPruneRel = 1e-12;
/// A sub-patch whose f_1 and f_2 coefficient ranges are both below this (relative to diagonal ×
/// largest weight) maps within rounding of the ray line: it is not subdivided further (rays
/// through poles, collapsed edges, along rulings).
inline constexpr double kPointLikeRel = 1e-11;
/// Smallest sub-patch width in local parameters (relative to the patch's parameter span) before
/// a non-injective sub-patch is resolved by damped Gauss–Newton (grazing touches).
inline constexpr double kMinWidth = 1.0 / (1 << 16);
/// A root may lie this far outside its sub-patch (local parameters) and still belong to it; the
/// border duplicates are merged afterwards.
inline constexpr double kSubMargin = 1e-9;
/// A root of the patch may lie this far outside [0, 1]² (local) and is clamped back onto it.
inline constexpr double kPatchMargin = 1e-10;
/// Newton gives up when an iterate leaves the patch by more than this (local parameters).
inline constexpr double kNewtonReach = 1e-3;
/// Newton stops when its step is below this (local parameters, relative to the patch span).
inline constexpr double kNewtonStep = 1e-15;
/// Newton has converged when the residual is within this many units of rounding of |S| + |o|.
inline constexpr double kNoiseUlps = 64;
/// A converged point is a root when |a_k·(S − o)| is below this (relative to the diagonal).
inline constexpr double kResidualRel = 1e-10;
/// A grazing (singular) touch found at the smallest width is kept when its residual is below
/// this (relative to the diagonal): the distance of the ray to the surface at the touch.
inline constexpr double kTouchRel = 1e-9;
/// Two hits of one face closer than this (relative to the diagonal) are the same hit (a root
/// found by two neighbouring patches or sub-patches).
inline constexpr double kMergeRel = 1e-7;
/// A patch is planar when its Cartesian poles lie within this of a plane (relative to the
/// diagonal); a ray within this of that plane and parallel to it within kParallelCos lies in
/// the face: no isolated crossing, no hit.
inline constexpr double kPlanarRel = 1e-10;
inline constexpr double kParallelCos = 1e-12;
/// |Su × Sv| below kPoleSin times |Su|·|Sv|, or a local derivative shorter than kPoleDerivRel
/// times the patch's pole-box diagonal (at a pole it is rounding noise): the normal is taken a
/// hair inside the patch (kPoleNudge in local parameters) — its limit at a pole or collapsed edge.
inline constexpr double kPoleSin = 1e-10;
inline constexpr double kPoleDerivRel = 1e-6;
inline constexpr double kPoleNudge = 1e-6;
/// insideSolid: a crossing is grazing below this |cosine|, and near the trim when its (u, v)
/// is within kTrimNearRel of a loop (relative to the face's domain extent); then another
/// direction is tried.
inline constexpr double kGrazingCos = 1e-6;
inline constexpr double kTrimNearRel = 1e-8;
/// insideSolid: a hit closer than this to p (relative to the diagonal) puts p on the boundary.
inline constexpr double kOnSurfaceRel = 1e-10;
/// Bézier clipping replaces halving when it keeps at most this fraction of a direction, and
/// widens its range by kClipMargin (local to the sub-patch) against rounding of the hull.
inline constexpr double kClipGain = 0.8;
inline constexpr double kClipMargin = 1e-9;
/// Patches whose control net bends more than kFlatRel of their pole box (a pole's distance from
/// its row's or column's chord) are split at construction, at most kMaxPreSplit times.
inline constexpr double kFlatRel = 0.1;
/// The trim loops are TrimRegion's polygons; their measured chord error is multiplied by
/// kChordSafety (the deviation is sampled at three points of each chord, not maximised).
inline constexpr double kChordSafety = 1.5;
/// Safety factor on the slack of the sub-patches' ray-parameter test (patchRoots, step 3).
inline constexpr double kRangeSafety = 4;
/// A ray parallel to a planar patch (within kParallelCos) closer to its plane than this times the
/// hull margin (Patch::touchMargin / smallest weight) grazes it along a segment: no hit.
inline constexpr double kPlanarGrazeSafety = 1.5;
/// Safety factor on the hull test's margin (Patch::touchMargin).
inline constexpr double kHullSafety = 2;
}  // namespace rays

/// Unit round-off of IEEE double, for explicit rounding bounds (pbrt's gamma(n)).
inline constexpr double kMachineEpsilon = 0.5 * 2.220446049250313e-16;

/// gamma(n) = n·eps / (1 − n·eps): the relative error bound of n chained roundings.
constexpr double gamma(int n) { return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon); }

}  // namespace sv::tol
