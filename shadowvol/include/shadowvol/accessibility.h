#pragma once
/// \file accessibility.h
/// Accessibility of a part from directions of access (the paper's conclusion: trimming the
/// model by its shadow volumes), in each face's own (u, v) domain, with the project's own ray
/// caster: no OpenCASCADE, no global polygonal approximation.
///
/// Definition. A point p of the part is accessible from d iff it faces the tool, n(p)·d < 0
/// (outward normal; edge-on, n·d = 0, is not), and the ray p − t·d, t > 0, meets the part
/// nowhere else.
///
/// The regions where that holds are bounded, on every face, by
///  - the face's interior silhouettes of d (n·d = 0, Eq. 2 of the paper, from the solver), which
///    split front from back; edges along which the facing changes (Eq. 5, an edge-on face
///    counting as not facing) are trim edges already;
///  - the shadow boundaries: the first point of the part that each ruling C(t) + s·d, s > 0,
///    of a contour C of d (section 3: silhouettes, shared-edge silhouettes, boundaries) meets,
///    if it faces the tool (beyond its first hit a ruling is in shadow already). They are traced
///    along t with the ray caster (every point exact on the surface it lies on), refined until
///    the polyline through them is within the tolerance of the true curve, and cut where the
///    first hit jumps (to another face, across an edge, off an occluder's contour) at the jump
///    located by bisection in t;
/// and the faces are split in (u, v) by those cut curves (uv_regions.h). Each region is
/// classified once, by the definition, at a point inside it away from every cut.
#include <array>
#include <atomic>

#include "shadowvol/cancel.h"
#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/contours.h"
#include "shadowvol/model.h"
#include "shadowvol/uv_regions.h"

namespace sv {

/// The class of a region for one direction d.
enum class AccessClass {
  Accessible,  ///< faces the tool and no other part of the part lies along −d
  Shadowed,    ///< faces the tool but hidden behind another part of the part
  BackFacing,  ///< faces away from the tool (n·d > 0)
  EdgeOn       ///< n·d = 0 on the whole region (a wall parallel to d)
};
const char* toString(AccessClass c);

/// The class of a region for a two-plate mould pulled along d and −d.
enum class MouldClass {
  Direction1,  ///< reachable from d only
  Direction2,  ///< reachable from −d only
  Both,        ///< reachable from both (cannot happen off edge-on regions; kept for completeness)
  Undercut,    ///< faces d or −d but reachable from neither
  ZeroDraft    ///< edge-on to both (a wall parallel to the pull): no draft
};
const char* toString(MouldClass c);

/// Draft of a region for one direction d at a draft angle A (n̂ the outward unit normal).
enum class DraftClass {
  Sufficient,    ///< faces the tool with at least A: −n̂·d̂ ≥ sin A
  Insufficient,  ///< faces the tool with less than A, or edge-on: 0 ≤ −n̂·d̂ < sin A
  Negative       ///< faces away from the tool: n̂·d̂ > 0
};
const char* toString(DraftClass c);

struct AccessOptions {
  /// Cut lines are traced to this distance, relative to the model's bounding-box diagonal;
  /// also the silhouette solver's tolerance.
  double tolRel = 1e-6;
  /// Worker threads of every stage (0 = all hardware threads). Results do not depend on it.
  int threads = 0;
  /// Stop early; the result then says so (status Cancelled). May be null.
  const CancelToken* cancel = nullptr;
  /// Called with (stage, done, total) as work advances (from worker threads, serialised). May
  /// be empty.
  ProgressFn progress;
  /// Time budget of one face's silhouettes (ms; 0 = none).
  double faceTimeBudgetMs = 0;
  /// Draft analysis: > 0 (degrees, below 90) also splits the faces along the isoclines of each
  /// direction at this angle (|n̂·d̂| = sin A: SilhouetteOptions::isoclineSine) and gives every
  /// piece its DraftClass.
  double draftAngleDeg = 0;
  /// Keep every face's cut curves in the result (AccessResult::cuts): for pictures and checks.
  bool keepCuts = false;
};

/// One region of a face.
struct AccessPiece {
  int face = -1;                      ///< index into Model::faces
  UvRegion region;                    ///< its loops in the face's (u, v), area, interior point
  std::vector<AccessClass> classes;   ///< per direction
  std::vector<DraftClass> draft;      ///< per direction, when AccessOptions::draftAngleDeg > 0
  glm::dvec3 point{0.0};              ///< S(region.interior)
};

/// One traced shadow-boundary run (for reports and pictures).
struct AccessCutStats {
  int directions = 0;
  long contours = 0;      ///< contours traced (all directions)
  long raysTraced = 0;    ///< rays cast along contours
  long raysClassified = 0;
  long traces = 0;        ///< traced runs (cut curves on faces)
  long silhouettes = 0;   ///< interior silhouettes used as cuts
  long isoclines = 0;     ///< isoclines at the draft angle used as cuts
  int facesSplit = 0, facesWhole = 0, pieces = 0;
  int cutsDangling = 0;
  double contoursMs = 0, traceMs = 0, splitMs = 0, classifyMs = 0, totalMs = 0;
};

/// What one direction contributes besides the pieces' classes.
struct AccessDirection {
  glm::dvec3 d{0, 0, -1};                ///< unit
  std::vector<Curve3> partingCandidates; ///< the direction's contours (silhouettes, shared-edge contours)
  int unfinishedFaces = 0;               ///< faces whose silhouettes were not finished
  std::vector<std::string> problems;
};

struct AccessResult {
  enum class Status { Ok, Partial, Cancelled } status = Status::Ok;
  std::vector<AccessDirection> directions;
  std::vector<AccessPiece> pieces;        ///< ordered by face, then by the face's regions
  std::vector<double> faceAreas;          ///< per face: the trimmed face's area
  /// Per face: Σ over its edges of tolerance × length (model units²): a file's edges may lie
  /// that far off the faces' trims, so the face's area is defined only to within this.
  std::vector<double> faceAreaUncertainty;
  std::vector<std::string> problems;      ///< faces that could not be split, and why (status Partial)
  /// What the splitting noted without failing (e.g. a sliver between a cut and a trim whose
  /// area the pieces miss, below kPiecesSumRel of the face).
  std::vector<std::string> warnings;
  /// Per face, its cut curves in its (u, v) (tag: the direction's index), when
  /// AccessOptions::keepCuts.
  std::vector<std::vector<UvCut>> cuts;
  AccessCutStats stats;
  double diagonal = 0;
};

/// Split every face of `model` along the accessibility boundaries of every direction (the
/// tool travels along d; need not be unit) and classify each piece for each direction. The
/// contours of each direction are computed first (modelContours, at opt.tolRel).
AccessResult accessibility(const Model& model, const std::vector<glm::dvec3>& directions, const AccessOptions& opt = {});

/// The same with each direction's contours already computed (contours[k]: modelContours of
/// the directional light along directions[k]), e.g. by a command that bounds their time.
AccessResult accessibility(const Model& model, const std::vector<glm::dvec3>& directions,
                           const std::vector<const LightContours*>& contours, const AccessOptions& opt = {});

/// The mould class of a piece from its classes for d (index k) and −d (index k + 1).
MouldClass mouldClass(const AccessPiece& p, size_t k);

}  // namespace sv
