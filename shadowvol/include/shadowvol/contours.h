#pragma once
/// \file contours.h
/// Every contour of a model for one light — interior silhouettes (section 3.1), shared-edge
/// silhouettes and free boundaries (section 3.2) — oriented (section 4, Algorithm 2) for casting
/// (section 3.1, casting.h), with the occlusion count each carries (section 3.1), chained into loops.
///
/// Orientation (Definition 2, Algorithm 2). A contour C(t) is cast into the ruled surface
/// R(t, s) = C(t) + s·V(t), whose normal at the contour is C'(t) × V. Every contour is
/// returned with the direction of t chosen so that this normal points out of the shadow.
/// The rule, the same for all three kinds: the shadowed side of R next to the contour is the
/// side on which the occluding surface lies there.
///  - Interior silhouette: with V = a·Su + b·Sv (Eq. 6), the surface curves towards
///    sign(c''·n)·n along c(t) = S(u0 + a t, v0 + b t) (Eq. 10), so that is the shadowed side;
///    the orientation is reversed where c''·n changes sign (at cusps of the silhouette seen
///    from the light: the torus anomaly of section 4.1), so silhouettes are split there.
///  - Shared-edge silhouette and free boundary: the face (the lit one for a shared edge) lies
///    on the side of its inward direction d (⟂ the edge, in its tangent plane), so that is the
///    shadowed side: the orientation makes (C' × V)·d < 0. For a shared edge both faces lie on
///    that side (g < 0 puts V strictly between them), convex or concave; along a free boundary
///    (C' × V)·d = ±|C'|·V·n changes sign where the face turns from the light, so boundaries are
///    split at the sign changes of their face's field.
///  - Shared-edge piece where a silhouette crosses the edge — on a smooth edge (the faces'
///    normals within 1e-3 of each other), or where the lit face leaves the edge at so small an
///    angle θ to the light that its curvature κ folds it back across the shadow surface within
///    2θ²/κ < 1e-6 of the diagonal: it is the short stretch between where the silhouette
///    reaches the edge on one face and leaves it on the other, and d's side holds only in that
///    sliver. Such a piece is oriented after the silhouettes meeting its ends (their shadow
///    surfaces' normals and its own point the same way; LightContours::crossingPieces counts
///    the pieces looked at). The same holds where the *unlit* face folds back across the shadow
///    surface within that width, unless a silhouette of either face runs beside the piece seen
///    from the light: then the piece is one sheet of a bundle (the edge and the faces' own
///    silhouettes where they fold back beside it), each sheet keeping its own side.
#include <optional>
#include <string>
#include <vector>

#include "shadowvol/edge_contours.h"
#include "shadowvol/model_silhouettes.h"

namespace sv {

enum class ContourKind { Silhouette, SharedEdge, Boundary };
const char* toString(ContourKind k);

struct Contour {
  ContourKind kind = ContourKind::Silhouette;
  Curve3 xyz;                ///< oriented: C'(t) × V points out of the shadow
  std::optional<Curve2> uv;  ///< silhouettes: in the source face's (u, v), same parameter as xyz
  int sourceFace = -1;       ///< silhouette, boundary: the face; shared edge: the lit face
  int otherFace = -1;        ///< shared edge: the face turned away from the light
  int sourceEdge = -1;       ///< shared edge, boundary: the edge
  double ta = 0, tb = 0;     ///< shared edge, boundary: the interval of the edge's parameter
  int startEdge = -1, endEdge = -1;  ///< silhouettes: the edge a trim-boundary end lies on
  /// Silhouettes: what the solver found at each end (CurveEnd::DomainBoundary for cusp cuts).
  CurveEnd startEnd = CurveEnd::DomainBoundary, endEnd = CurveEnd::DomainBoundary;
  int occlusion = 2;         ///< 2 for silhouettes (interior and shared edge), 1 for boundaries
  /// The shadow surface's normal is opposite to the source face's outward normal there
  /// (Algorithm 2's "reverse"; for a shared edge, compared with the lit face's normal).
  bool againstFaceNormal = false;
  double maxResidual = 0, maxDistance = 0;  ///< silhouettes: as measured by the solver
  double length = 0;                        ///< 3D length (model units)
};

/// Contours chained at their ends (closed loops when every end meets another).
struct ContourLoop {
  std::vector<int> contours;  ///< indices into LightContours::contours
  bool closed = false;
  double maxGap = 0;          ///< largest distance between ends joined at one node
  std::vector<glm::dvec3> openEnds;  ///< ends at nodes where the contours do not close (see chainLoops)
  std::vector<std::string> why;      ///< per open end: which contour ends there, and how
};

struct ContourOptions {
  ModelSilhouetteOptions interior;  ///< the interior solver's options (tolerance, threads, ...)
  /// Ends closer than this (relative to the model's diagonal) are joined into loops.
  double loopTolRel = 1e-6;
};

struct LightContours {
  std::vector<Contour> contours;
  ModelSilhouettes interior;        ///< per-face results of the interior solver
  EdgeContourStats edges;           ///< edges tested and skipped
  std::vector<std::string> problems;
  std::vector<ContourLoop> loops;
  int cuspSplits = 0;               ///< silhouettes split where c''·n changes sign
  int onEdgeDropped = 0;            ///< interior silhouettes lying along an edge (the edge's contour)
  int tinyEdgePiecesDropped = 0;    ///< edge pieces shorter than the tolerance (one point)
  /// Shared-edge pieces where a silhouette crosses the edge (see above), oriented after the
  /// silhouettes meeting them (those where only the unlit face folds back included).
  int crossingPieces = 0;
  double millis = 0;
};

/// All contours of the model for one light, oriented and chained.
LightContours modelContours(const Model& model, const Light& light, const ContourOptions& opt = {});

/// V at p: the light's direction (directional) or p − l (point).
glm::dvec3 lightDirectionAt(const Light& light, const glm::dvec3& p);

/// c''·n̂ of Eq. 10 at (u, v) of s, with V = a·Su + b·Sv solved from Eq. 6 for unit V (n̂ the
/// unit geometric normal Su × Sv / |Su × Sv|). Its sign tells on which side of the tangent
/// plane the surface bends along V.
double normalCurvatureAlongLight(const BSplineSurface& s, const Light& light, double u, double v);

/// The same quantity by finite differences of S along (a, b) (section 4.2's practice); a
/// cross-check of the analytic form.
double normalCurvatureAlongLightFD(const BSplineSurface& s, const Light& light, double u, double v, double h);

}  // namespace sv
