#pragma once
/// \file edge_contours.h
/// Contours along edges (section 3.2 of the paper): where a shared edge separates a face that
/// faces the light from one that does not (the intervals where g(t) of Eq. 5 is negative), and
/// the free boundaries of open models.
///
/// g(t) = (n1·V)(n2·V) changes sign exactly where one of its factors does, so each factor
/// F_k(t) = F(u_k(t), v_k(t)) — the exact silhouette field of Eq. 2 / 4 of face k composed with
/// its pcurve — is built symbolically as one polynomial per piece (Bernstein form, with a
/// rounding bound per coefficient) and its sign changes are found with the guarantee of the
/// Bernstein root isolator: a double root (tangential contact) is no sign change. Pieces whose
/// field patches already have one strict sign are skipped without composing (counted).
#include <string>
#include <vector>

#include "shadowvol/bernstein_roots.h"
#include "shadowvol/cancel.h"
#include "shadowvol/bezier_patch.h"
#include "shadowvol/model.h"
#include "shadowvol/normal_field.h"
#include "shadowvol/trim.h"

namespace sv {

/// The exact field F of one face for one light, per Bézier patch of the face's surface, with a
/// rounding bound per coefficient (built in the face's local frame, local_frame.h).
struct FaceField {
  PatchGrid<double> F, bound;
  bool closedU = false, closedV = false;
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  /// +1 or −1 when every coefficient of every patch has that strict sign (F certainly keeps
  /// it on the whole face); 0 otherwise.
  int certainSign = 0;
};
FaceField faceField(const BSplineSurface& s, const Light& light, double diag);

/// The sign of F along one co-edge, as a function of the edge's parameter t ∈ [t0, t1].
struct CoEdgeField {
  int coedge = -1;
  /// ±1: the patches under the pcurve's control polygon all have this strict sign, so F keeps
  /// it along the whole co-edge (nothing composed). 0: composed into `pieces`.
  int certainSign = 0;
  std::vector<Bernstein1> pieces;  ///< W^(a+b)·F(u(t), v(t)) on consecutive edge-parameter intervals
  std::vector<double> roots;       ///< sign changes of F along the co-edge, increasing
  bool identicallyZero = false;    ///< F vanishes on every piece within its rounding bound
  /// Sign of F at t: ±1, or 0 when |F| is within the rounding bound there.
  int signAt(double t) const;
};

/// Compose the field of `face` with the pcurve of co-edge `coedge` and find its sign changes
/// (to `paramTolRel` of each piece's parameter interval). `decideBySign` = false composes even
/// where the patch signs already decide (only to measure what that skip saves; same result).
CoEdgeField coedgeField(const FaceField& field, const Model& model, int coedge, double paramTolRel,
                        bool decideBySign = true);

/// One interval of an edge that is a contour.
struct EdgeContourPiece {
  int edge = -1;
  double ta = 0, tb = 0;  ///< edge-parameter interval
  /// Shared edges: the co-edge of the face that faces the light (the piece's "source");
  /// free edges: the edge's only co-edge.
  int coedge = -1;
  int otherCoedge = -1;  ///< shared edges: the co-edge of the face that does not; else −1
  bool shared = false;   ///< shared-edge silhouette (occlusion count 2) or boundary (1)
};

struct EdgeContourStats {
  long edgesShared = 0, edgesFree = 0;  ///< candidates looked at
  long edgesSkipped = 0;      ///< shared edges whose faces provably face the same way all along
  long coedgesComposed = 0;   ///< co-edges whose field was composed with the pcurve
  long coedgesCertain = 0;    ///< co-edges decided by the patch signs alone
  long ignored = 0;           ///< seam and degenerate edges (neither contour kind)
  double millis = 0;
};

struct EdgeContours {
  std::vector<EdgeContourPiece> pieces;
  std::vector<std::string> problems;  ///< edges that could not be handled (non-manifold, no 3D curve)
  /// Co-edges along which F vanishes identically (a silhouette lying on the face's boundary,
  /// or an edge-on face): there the edge decides, by the side of each face next to it.
  std::vector<int> zeroCoedges;
  EdgeContourStats stats;
};

/// Facing of face `face` (outward normal, Face::reversed applied) at edge parameter t of one
/// of its co-edges: −1 faces the light (V·n < 0), +1 faces away, 0 edge-on there — decided by
/// the exact field, and where F vanishes on the edge itself, by the side of the face next to it.
int facingAt(const Model& model, const FaceField& field, const CoEdgeField& cf, double t, const Light& light,
             const TrimRegion& trim);

/// Shared-edge silhouettes (Eq. 5) and free boundaries of the whole model for one light.
/// `fields` holds faceField(...) of every face (same order as model.faces).
/// `decideBySign` = false turns off the skips by patch signs (co-edges decided and shared edges
/// skipped without composing): only to measure them; same contours.
/// `cancel`: an explicit cancel() (not a deadline: a --timeout keeps the edge contours whole)
/// stops before the next edge, with a problem saying so.
EdgeContours edgeContours(const Model& model, const std::vector<FaceField>& fields, const Light& light,
                          bool decideBySign = true, const CancelToken* cancel = nullptr);

/// The direction in (u, v) from the pcurve point at t into the face of `coedge` (unit, ⟂ the
/// pcurve's tangent): the side of the pcurve on which the trimmed face lies (`trim` is the
/// face's TrimRegion).
glm::dvec2 inwardDirectionUV(const Model& model, int coedge, double t, const TrimRegion& trim);
/// The same direction in 3D (unit, ⟂ the edge's tangent, in the face's tangent plane).
glm::dvec3 inwardDirection(const Model& model, int coedge, double t, const TrimRegion& trim);

}  // namespace sv
