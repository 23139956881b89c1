/// \file face_area.h
/// Areas of trimmed faces that stay right where OpenCASCADE's adaptive integration does not.
#pragma once

#include <TopoDS_Face.hxx>

namespace sv::occ::detail {

/// The area of `face`: BRepGProp's adaptive Gauss integration, checked against its fixed-order
/// rule; where the two disagree by more than `checkRel` (relative) — it happens on faces with a
/// collapsed edge, e.g. the teapot's lid and bottom patches, where |Su × Sv| vanishes along a
/// side and both rules miss by up to 4e-3 while reporting no error — the area is integrated
/// again by faceAreaGreen.
double faceArea(const TopoDS_Face& face, double checkRel);

/// ∬ |Su × Sv| du dv over the face's trimmed domain by Green's theorem: ∮ G(u, v) dv along
/// its edges' pcurves, G(u, v) = ∫ from u₀ to u of |Su × Sv|(s, v) ds (or −∮ H du with the
/// inner integral along v, whichever direction has fewer knot spans inside the face), both
/// integrals adaptive Gauss–Kronrod (7/15 points) split at the surface's and the pcurves'
/// knots, to `epsRel`. The integrand may vanish along a side (a collapsed edge): the adaptive
/// rule subdivides there.
double faceAreaGreen(const TopoDS_Face& face, double epsRel);

}  // namespace sv::occ::detail
