#pragma once
/// \file uv_regions.h
/// The arrangement of cut curves in one face's own (u, v) domain: the face's trimming loops
/// and the cut curves (silhouettes of a direction, traces of shadow boundaries, isoclines)
/// intersected with each other, the regions they bound built as loops of curve stretches,
/// each region's surface area integrated by Green's theorem on its exact boundary, and a point
/// inside each region that is certified to lie away from every boundary (where its class is
/// decided once). No OpenCASCADE: the writer (occ_bridge) turns the loops into faces.
///
/// Area. For a region D of the domain, area(D) = ∬_D |Su × Sv| du dv = ∮_∂D P dv with
/// P(u, v) = ∫_{u*}^{u} |Su × Sv|(s, v) ds (Green's theorem, ∂P/∂u = |Su × Sv|), integrated
/// on each boundary stretch by adaptive Gauss–Kronrod split at the knots of the stretch's
/// curve and of the surface (the integrand is smooth between them).
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/model.h"

namespace sv {

/// A cut curve in a face's (u, v). It may be open (its ends on a trim loop, on another cut, or
/// dangling inside the face), closed, run past a periodic seam (unwrapped parameters: it is
/// wrapped and split at the seam), or overlap a trim loop or another cut along a stretch (the
/// overlap is one boundary).
struct UvCut {
  Curve2 curve;
  int tag = -1;  ///< the caller's id, passed through to the boundary stretches
};

/// One stretch of a region's boundary.
struct UvStretch {
  /// Domain: a side of the domain rectangle of a face without loops (0 bottom, 1 right, 2 top,
  /// 3 left, each a degree-1 curve on [0, 1], counter-clockwise).
  enum class Source { Trim, Cut, Domain };
  Source source = Source::Trim;
  /// Trim: the co-edge (index into Model::coedges); Cut: the index into the cuts given;
  /// Domain: the side.
  int index = -1;
  int tag = -1;         ///< Cut: UvCut::tag; Trim: −1
  double t0 = 0, t1 = 0;  ///< on the source curve's own parameter, traversed from t0 to t1
  /// The stretch as a curve in (u, v), in traversal order (restricted from its source, wrapped
  /// into the domain).
  Curve2 curve;
};

/// One closed boundary of a region: stretches end to end.
struct UvLoop {
  std::vector<UvStretch> stretches;
  bool outer = false;
};

struct UvRegion {
  std::vector<UvLoop> loops;  ///< loops[0] is the outer boundary; the rest are holes
  /// Oriented so that the region lies to the left in (u, v) (counter-clockwise outer loop).
  double area = 0;            ///< surface area ∬ |Su × Sv| (model units²)
  double uvArea = 0;          ///< area in (u, v)
  glm::dvec2 interior{0.0};   ///< a point inside the region, away from every boundary
  double clearance = 0;       ///< its distance in (u, v) to the nearest boundary
};

struct UvRegionOptions {
  /// Model-space tolerance (model units): curve ends within it of another curve or a loop are
  /// joined to it, stretches within it of each other are one (converted to (u, v) with the
  /// surface's largest speed |Su|, |Sv| over the face).
  double tol = 1e-7;
  /// Relative accuracy of the area integration.
  double areaRel = 1e-11;
  /// (u, v) boxes (u0, v0, u1, v1) around the face's singular points (FaceSilhouettes::
  /// singularBoxes): cut ends that met nothing and lie in one box (grown by the end-snapping
  /// reach) are one node — silhouettes crossing at a singular point end on its box, up to its
  /// size apart.
  std::vector<glm::dvec4> junctions;
};

struct UvRegions {
  std::vector<UvRegion> regions;
  double faceArea = 0;     ///< the whole trimmed face by the same integration (Σ regions)
  int cutsUsed = 0;        ///< cuts that bound at least one region
  int cutsDangling = 0;    ///< cuts (or stretches of them) that split nothing and were dropped
  std::vector<std::string> problems;  ///< anything that could not be resolved (none expected)
};

/// Split face `face` of `model` by `cuts` (in that face's (u, v)).
UvRegions splitFaceUv(const Model& model, int face, const std::vector<UvCut>& cuts, const UvRegionOptions& opt = {});

/// Surface area of the whole trimmed face (Green's theorem on its trimming loops).
double trimmedFaceArea(const Model& model, int face, double areaRel = 1e-11);

}  // namespace sv
