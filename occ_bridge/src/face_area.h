/// \file face_area.h
/// Areas of trimmed faces, right where OpenCASCADE's BRepGProp is not.
#pragma once

#include <TopoDS_Face.hxx>

namespace sv::occ::detail {

/// ∬ |Su × Sv| du dv over the face's trimmed domain by Green's theorem: ∮ G(u, v) dv along
/// its wires' pcurves, G(u, v) = ∫ from u₀ to u of |Su × Sv|(s, v) ds (or −∮ H du with the
/// inner integral along v, whichever direction has fewer knot spans inside the face), both
/// integrals adaptive Gauss–Kronrod (7/15 points) split at the surface's and the pcurves'
/// knots, to `epsRel`. Each wire is closed in uv by straight segments where consecutive pcurves
/// do not meet exactly (their edges meet within the vertices' tolerance), so the result does
/// not depend on u₀ and the pieces of a split face sum to the face's area.
///
/// Why not BRepGProp::SurfaceProperties: on faces with a collapsed edge (the teapot's lid and
/// bottom patches, where |Su × Sv| vanishes along a side) it misses by up to 4e-3 while
/// reporting no error, and on split faces it integrates each piece's open loop from its own
/// reference, so pieces summed to their face only within ~1e-5 on t20_data's chamfer.
double faceAreaGreen(const TopoDS_Face& face, double epsRel);

}  // namespace sv::occ::detail
