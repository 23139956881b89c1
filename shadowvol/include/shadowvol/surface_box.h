#pragma once
/// \file surface_box.h
/// Tight bounding boxes of B-spline surfaces and of a model's faces.
///
/// Each side of the box is the extreme of one coordinate over a parameter rectangle, bracketed
/// by branch and bound over the surface's Bézier patches (bezier_extraction.h): a patch's
/// homogeneous poles with positive weights bound its coordinates from both sides (convex hull),
/// its corners are points of the surface; patches whose bound could still beat the best corner
/// by more than the tolerance are split in two (de Casteljau) along the direction in which
/// that coordinate varies most. The box returned contains the surface over the rectangle, each
/// side within `tolerance` of the surface's extreme (or, past kMaxBoxLeaves patches per side,
/// the best bound reached).
#include "shadowvol/box.h"
#include "shadowvol/bspline_surface.h"
#include "shadowvol/model.h"

namespace sv {

/// The box of s over [u0, u1] × [v0, v1] (clamped to s's domain; the whole domain when that
/// leaves nothing).
Box surfaceBox(const BSplineSurface& s, double u0, double u1, double v0, double v1, double tolerance);

/// The box of a face: its surface over the (u, v) box of its co-edges' pcurves (each on its
/// edge's range, bracketed the same way; a pcurve of many knot spans bounded by the poles of
/// its spans over that range, which hug it), clamped to the surface's domain (the whole domain
/// for a face without co-edges) — the box BRepBndLib::AddOptimal makes of a face over its uv
/// bounds (BRepTools::UVBounds), within `relative` of the face's pole-box diagonal.
Box faceBox(const Model& m, int face, double relative);

}  // namespace sv
