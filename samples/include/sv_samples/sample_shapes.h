#pragma once
/// \file The solids and shells of the sample scenes, built with OpenCASCADE. Each builder is
/// deterministic (no random numbers, no parallel Boolean operations) and throws
/// std::runtime_error naming the step that failed; OCCT may also throw Standard_Failure. Both are
/// turned into a status at one boundary, writeSampleSet() (sample_set.h).
///
/// Frame of every scene: z up, the ground slab's top face at z = 0, lengths in model units (the
/// STEP files declare millimetres; the numbers are what matters).

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <vector>

namespace sv::samples {

/// Half the side of the square ground slab (slab spans [-6, 6] x [-6, 6]).
constexpr double kSlabHalfSize = 6.0;
/// Thickness of the ground slab (slab spans z in [-0.2, 0]).
constexpr double kSlabThickness = 0.2;

/// Ground slab: a thin box 12 x 12 x 0.2 with its top face at z = 0. Six planar faces.
TopoDS_Shape makeGroundSlab();

/// Chess pawn: a closed solid of revolution about the z axis, standing on z = 0 at the origin,
/// 2.6 high, base radius 0.9 (0.903 where the interpolant bulges). The silhouette (base, collar, ball head) is one interpolating
/// cubic B-spline meeting the axis at the top with a horizontal tangent; the bottom is a disc.
/// Every face is converted to a (rational) B-spline surface.
TopoDS_Shape makePawn();

/// Torus R = 2, r = 0.5 about the z axis, centre (0, 0, 1.5): floats 1 above the slab.
/// Kept analytic (one toroidal face).
TopoDS_Shape makeTorus();

/// Sphere of radius 0.8 at (3.4, 0.6, 2.2), floating beside the torus. Kept analytic.
TopoDS_Shape makeSphere();

/// Utah teapot: Newell's 32 bicubic Bezier patches (z up, bottom at z = 0), one face each,
/// shifted by (-2, 0, 0) and sewn where neighbouring patches share a boundary. An open surface:
/// the lid, spout and handle are not joined to the body, so the result has free edges. Returns
/// the sewn shape (a shell or a compound of shells).
TopoDS_Shape makeTeapot();

/// Mug built as a solid, and which of its faces come from the handle.
struct Mug {
  TopoDS_Shape solid;                    ///< the fused solid
  std::vector<TopoDS_Face> handleFaces;  ///< faces of `solid` that come from the swept handle
};

/// Mug: a revolved cup (outer radius 1, wall 0.12, bottom 0.15, height 2) standing on the slab at
/// (3.5, 1, 0), fused with a handle swept along a B-spline spine in the plane x = 3.5 (a circle of
/// radius 0.12 along the spine, BRepOffsetAPI_MakePipe). The body and the handle share the
/// intersection curves of the tube and the outer cylinder.
Mug makeMug();

/// Block 4 x 3 x 1.2 on z = 0 with a T-slot along y (neck 0.8 wide, head 2 wide, under a 0.4 lip),
/// two vertical through holes, and a variable-radius fillet on one top edge. Under a vertical
/// pull (access from +z) the underside of the lips is a true undercut.
TopoDS_Shape makePartUndercut();

/// Plate 5 x 4 x 0.5 with rounded vertical edges, carrying a drafted boss (a loft from an ellipse
/// to a smaller circle) with a blind hole in its top. Every face is reachable from +z: no face
/// above the bottom points down.
TopoDS_Shape makePartDraft();

}  // namespace sv::samples
