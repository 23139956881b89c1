#pragma once
/// \file occ_tolerances.h
/// Every tolerance of the bridge's conversion (shape_conversion.cpp), named and documented in
/// one place (private to the bridge). Values relative to a face's size are fractions of the
/// diagonal of its box (ConvertedFace::size); parameter values are relative to the range or the
/// period they compare with. The core's own tolerances are in shadowvol/tolerances.h.

namespace sv::occ::tol {

/// A pcurve whose parameter range differs from its edge's 3D range by more than this
/// (relative to the range) is mapped affinely onto the 3D range (edges that are not SameRange).
inline constexpr double kRangeMismatch = 1e-12;

/// A pcurve whose middle lies further than this (relative to the period) outside a periodic
/// surface's first period is shifted by whole periods into it.
inline constexpr double kPeriodSlack = 1e-9;

/// A re-origined surface must reproduce the original, S'(u, v) = S(u + u0, v), within this
/// fraction of the face's size at the points checked (rotations are exact up to rounding).
inline constexpr double kReoriginAgreement = 1e-9;

/// A periodic direction whose uv extent is within this fraction of the period of a full
/// period is treated as exactly one period.
inline constexpr double kFullPeriodSlack = 1e-9;

/// A direct conversion's pcurve fitted to its 3D curve's B-spline parameter (pcurve_fit.h)
/// meets the exact reparameterised pcurve within this fraction of the face's size.
inline constexpr double kPcurveFitRelative = 1e-10;

/// A direct conversion keeps the file's pcurves within this fraction of the face's size of
/// their 3D curves (measured as sameParameterGap does); a pcurve further off is replaced by the
/// foot points of its 3D curve fitted within kProjectionFitRelative of the face's size, as
/// NurbsConvert re-approximates such pcurves (BRepLib's same-parameter repair): the model then
/// meets its 3D curves as closely as OpenCASCADE's own conversion does.
inline constexpr double kKeepGapRelative = 1e-8;
/// A direct pcurve's fit may take this share of the slack allowedGap leaves beyond the file's
/// gap ((kGapGrowth − 1)·gap + Precision::Confusion()) when that exceeds its stated tolerance.
inline constexpr double kFitShareOfSlack = 0.5;
/// Fitted projections of a pcurve meet its 3D curve's foot points within this fraction of the
/// face's size (see kKeepGapRelative).
inline constexpr double kProjectionFitRelative = 3e-8;
/// σ of a directly converted elementary face (elementary_reparam.h) reproduces its surface
/// within this fraction of the face's size.
inline constexpr double kReparamAgreement = 1e-12;
/// The faces' boxes (sv::faceBox) are within this fraction of each face's pole-box diagonal
/// of the surface's extremes.
inline constexpr double kFaceBoxRelative = 1e-10;
/// Breaks of a fitted pcurve closer than this fraction of its range are merged.
inline constexpr double kBreakMerge = 1e-9;

/// A converted co-edge is suspect when its same-parameter gap exceeds this many times the
/// original co-edge's (gap or edge tolerance, whichever is larger), plus Precision::Confusion(),
/// AND exceeds kConvertedGapRelative of the face's size. NurbsConvert's approximations of
/// reparameterised pcurves reach ~4e-6 of the face's size on the real parts (accepted); the
/// pcurves it spoils are off by 1e-2 of the size and more. Suspect co-edges are repaired by
/// projection, else the face is retried with the fallback, else reported.
inline constexpr double kGapGrowth = 2.0;
inline constexpr double kConvertedGapRelative = 1e-3;

}  // namespace sv::occ::tol
