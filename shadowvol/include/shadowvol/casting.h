#pragma once
/// \file casting.h
/// Casting a contour into its shadow surface (section 3.1): the ruled B-spline surface of
/// degree 1 in its second parameter, exact — no approximation beyond that of the contour.
///   directional light: R(t, s) = C(t) + s·L·V̂,           s ∈ [0, 1];
///   point light l:     R(t, s) = C(t) + s·S·(C(t) − l),   s ∈ [0, 1], S = L / min |C − l|.
/// In homogeneous form the second row of poles is Pw_i + w_i·L·V̂, resp.
/// (1 + S)·Pw_i − S·w_i·l (weights w_i): the same knots and weights as C.
/// The first parameter is the contour's, the second grows away from the light, so the
/// normal R_t × R_s = C' × V·(…) > 0 keeps the orientation chosen for the contour.
#include <string>

#include "shadowvol/box.h"
#include "shadowvol/bspline_curve.h"
#include "shadowvol/bspline_surface.h"
#include "shadowvol/normal_field.h"

namespace sv {

/// How far rulings reach: past the far side of the model's box enlarged by its diagonal on
/// every side, from any point of the box: the enlarged box's diagonal.
double castLength(const Box& modelBox);

struct CastResult {
  BSplineSurface surface;
  bool ok = false;
  std::string message;  ///< why not, e.g. a point light on the contour
};

/// The shadow surface of contour c for the light, each ruling at least `length` long.
CastResult castContour(const Curve3& c, const Light& light, double length);

/// The shadow surface of contour c with every ruling ending exactly where it leaves `clip`
/// (which must contain the contour): one ruled surface per interval of t over which the
/// rulings leave through the same face of the box. On such an interval the far row is the
/// contour's image on that face's plane x_i = b, exact and of the contour's degree and knots:
///   directional: D = C + (b − C_i)/V_i·V, homogeneous (P + (b·w − P_i)/V_i·V, w);
///   point light: D = C + s(C − l) with s = (b − C_i)/(C_i − l_i), homogeneous
///                ((b − l_i)·P + (P_i − b·w)·l,  P_i − l_i·w)  (a projective image).
/// The intervals end where two faces' exit distances are equal — roots of
/// (b_i w − P_i)V_j − (b_j w − P_j)V_i (degree p), resp. of
/// (b_i w − P_i)(P_j − l_j w) − (b_j w − P_j)(P_i − l_i w) (degree 2p), and for a point light
/// where C_i − l_i changes sign — found per Bézier segment by the Bernstein isolator.
std::vector<CastResult> castContourClipped(const Curve3& c, const Light& light, const Box& clip);

}  // namespace sv
