#pragma once
/// \file normal_field.h
/// The exact polynomial fields of Eq. 1, 2 and 4 on one homogeneous Bézier patch.
#include "shadowvol/bezier_patch.h"

namespace sv {

/// A light: directional (V constant, the direction the light travels) or a point at l.
struct Light {
  enum class Kind { Directional, Point } kind = Kind::Directional;
  glm::dvec3 v{0, 0, -1};  ///< direction of travel (Directional) or position l (Point)
  static Light directional(const glm::dvec3& d) { return {Kind::Directional, d}; }
  static Light point(const glm::dvec3& l) { return {Kind::Point, l}; }
};

/// True iff every weight of the patch is the same (the patch is polynomial up to a constant).
bool hasConstantWeight(const BezierPatch<glm::dvec4>& Sw);

/// Numerator N of the normal n = Su × Sv (Eq. 1) of S = P / w on one patch:
///   non-rational: N = Pu × Pv, degree (2p−1, 2q−1);
///   rational:     n = [w (Pu × Pv) + wv (P × Pu) + wu (Pv × P)] / w³, so N is the bracket,
///                 degree (3p−1, 3q−1). Since w > 0, N has the direction and sign of n.
BezierPatch<glm::dvec3> normalNumerator(const BezierPatch<glm::dvec4>& Sw);

/// The silhouette field F of one patch, whose sign is the sign of V·n:
///   directional (Eq. 2): F = V·N (the factor 1/w³ > 0 is dropped);
///   point light (Eq. 4): (S − l)·n = (P − l w)·N / w⁴, so F = (P − l w)·N.
/// Positive where the light reaches the side the normal points to... F > 0 means V·n > 0:
/// the light travels along n, i.e. the surface (with this normal) faces away from the light.
BezierPatch<double> silhouetteField(const BezierPatch<glm::dvec4>& Sw, const Light& light);

/// A bound on the absolute rounding error of every coefficient of silhouetteField(Sw, light):
/// the same expression evaluated on absolute values (|a|·|b| for products, |a| + |b| for
/// differences), times gamma(K) for a chain of K roundings (pbrt's error analysis). A sign of a
/// coefficient is trusted only where |c| exceeds its bound.
/// `inputAbs` is the absolute uncertainty of the Cartesian poles themselves (e.g. the rounding
/// of a translation): its first-order effect, the same expression with |P| + inputAbs, is added.
BezierPatch<double> silhouetteFieldBound(const BezierPatch<glm::dvec4>& Sw, const Light& light, double inputAbs = 0.0);

/// The isocline field of a directional V on one patch (draft analysis): G = (V·N)² −
/// sin²A·|V|²·(N·N), zero exactly where |V̂·n̂| = sin A (the surface makes the angle A with V),
/// negative where |V̂·n̂| < sin A (less draft than A), positive where more. sine = sin A ∈ (0, 1).
BezierPatch<double> isoclineField(const BezierPatch<glm::dvec4>& Sw, const glm::dvec3& V, double sine);

/// A bound on the absolute rounding error of every coefficient of isoclineField.
BezierPatch<double> isoclineFieldBound(const BezierPatch<glm::dvec4>& Sw, const glm::dvec3& V, double sine,
                                       double inputAbs = 0.0);

}  // namespace sv
