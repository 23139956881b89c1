#pragma once
/// \file heal_screen.h
/// Whether a transferred shape needs ShapeFix_Shape's topological fixes (private to the bridge).
///
/// OpenCASCADE's STEP transfer already runs ShapeFix_Shape on every shape it makes (the
/// `FromSTEP.exec.op : FixShape` of its STEP resource, with the same fixes switched on as a
/// default ShapeFix_Shape), so the bridge's own heal after it is a second pass over a shape that
/// has been fixed once. That pass's topological part (ShapeFix_Solid, _Shell, _Face, _Wire) is
/// most of its time and, on every file of ../shared/data/step and samples/, changes nothing.
/// healDefect screens the shape cheaply — topology and flags only, no geometry is evaluated — for
/// what those fixes act on; the bridge runs them only when it finds something (and always the
/// cheap same-parameter and vertex-tolerance passes that follow them in ShapeFix_Shape).
#include <TopoDS_Shape.hxx>

#include <string>

namespace sv::occ::detail {

/// The first defect found in `shape` that ShapeFix_Shape's solid, shell, face or wire fixes
/// would act on, as one line ("face 3: an edge has no pcurve on the face"), or "" when none:
/// - a face without a surface or without a wire, or with a child that is not a wire; a face or
///   wire outside any shell or face (ShapeFix_Shape then fixes it as a free face or wire);
/// - an edge without a 3D curve (and not degenerate), without a pcurve on a face it bounds
///   (planes excepted: OpenCASCADE computes theirs, BRep_Tool::CurveOnSurface), or not flagged
///   same-parameter and same-range; an INTERNAL or EXTERNAL edge;
/// - a wire whose edges do not close (every vertex must end as many edges as it starts);
/// - a face on a closed surface with several wires and no seam (ShapeFix_Face's missing seam);
/// - in a shell, an edge used by more than two faces, or by two faces in the same direction
///   (faces oriented inconsistently).
/// What it does not screen (the transfer's own ShapeFix_Shape has fixed it at the file's
/// precision): the orientation of a solid against its inside (ShapeFix_Solid's classifier), small
/// edges, gaps between pcurves in uv, self-intersecting wires.
std::string healDefect(const TopoDS_Shape& shape);

}  // namespace sv::occ::detail
