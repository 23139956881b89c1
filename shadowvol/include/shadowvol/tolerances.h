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

/// Unit round-off of IEEE double, for explicit rounding bounds (pbrt's gamma(n)).
inline constexpr double kMachineEpsilon = 0.5 * 2.220446049250313e-16;

/// gamma(n) = n·eps / (1 − n·eps): the relative error bound of n chained roundings.
constexpr double gamma(int n) { return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon); }

}  // namespace sv::tol
