#pragma once
/// \file silhouette.h
/// Interior silhouettes of one B-spline face for one light (section 3.1 of the paper):
/// the zero set of V·n (Eq. 2) or (S − l)·n (Eq. 4), found by Bernstein subdivision, refined by
/// Newton onto F = 0, linked into maximal curves, clipped to the trimmed domain and fitted as
/// B-spline curves in (u, v) and in 3D with a measured error.
#include <atomic>

#include "shadowvol/cancel.h"
#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/model.h"
#include "shadowvol/normal_field.h"
#include "shadowvol/tolerances.h"

namespace sv {

struct SilhouetteOptions {
  /// Distance tolerance relative to `diagonal` (the model's bounding-box diagonal): every point
  /// of an output curve lies within tol·diagonal of the true zero set. Default 1e-7.
  double tol = tol::kDefaultModelTol;
  /// The model's bounding-box diagonal (model units). 0 = use the face's own pole box.
  double diagonal = 0.0;
  /// Prune patches whose coefficients share a sign (the first skip). Off only to measure it.
  bool prune = true;
  /// Clip curves to the face's trimming loops.
  bool clipToTrim = true;
  /// Stop subdividing a patch below this size, relative to the face's domain; such a patch
  /// holds a singular point of F (a crossing or an isolated zero) and is reported.
  double minPatchRel = 1e-7;
  /// Upper bound on subdivided patches per face (work bound); beyond it the face is reported
  /// as not finished.
  long maxPatches = 50'000;
  /// Time budget per face in milliseconds (0 = none); beyond it the face is reported as not
  /// finished and whatever else was asked still completes.
  double timeBudgetMs = 0;
  /// Optional token to stop the face early (e.g. Ctrl-C, a deadline); the face is reported as
  /// not finished, FaceSilhouettes::cancelled set.
  const CancelToken* cancel = nullptr;
  /// 0: silhouettes (V·n = 0). s ∈ (0, 1), directional lights only: the isoclines |V̂·n̂| = s
  /// instead (draft analysis: where the surface makes the angle asin s with V), the zero set
  /// of G = (V·N)² − s²|V|²(N·N) (normal_field.h); maxResidual then measures ||V̂·n̂| − s|.
  double isoclineSine = 0;
};

/// Where an open curve ends.
enum class CurveEnd { DomainBoundary, TrimBoundary, Singular, Unresolved };
const char* toString(CurveEnd e);

struct SilhouetteCurve {
  Curve2 uv;        ///< in the face's (u, v); may run past a periodic seam (unwrapped)
  Curve3 xyz;       ///< in model space
  bool closed = false;
  CurveEnd startEnd = CurveEnd::DomainBoundary, endEnd = CurveEnd::DomainBoundary;
  /// The model edge (index into Model::edges) a TrimBoundary end lies on, or −1.
  int startEdge = -1, endEdge = -1;
  double maxResidual = 0;   ///< max |V̂·n̂| sampled densely along the uv curve
  double maxDistance = 0;   ///< max distance (model units) of the 3D curve to the zero set
  double length = 0;        ///< 3D length (model units)
};

/// A component of the zero set whose 3D image lies within the tolerance of one point (shorter
/// than 10·tol·diagonal): no curve is fitted to it; it is reported by its middle point.
struct SilhouettePoint {
  glm::dvec2 uv;
  glm::dvec3 xyz;
};

struct SilhouetteStats {
  long patchesVisited = 0;   ///< Bézier patches and sub-patches examined
  long patchesPruned = 0;    ///< dropped because F has one sign on them
  long leaves = 0;           ///< patches traced as one simple piece each
  long singularBoxes = 0;    ///< unresolved tiny patches (crossings, isolated zeros)
  long patchesOutsideTrim = 0;  ///< Bézier patches of the surface wholly outside the trims (not solved)
  long newtonSteps = 0;
  double millis = 0;
};

struct FaceSilhouettes {
  bool edgeOn = false;     ///< F ≡ 0 on the whole face (e.g. a plane seen edge-on): no curves
  bool finished = true;    ///< false when the work bound was hit
  std::string message;     ///< why not finished, or notes
  /// Not finished because SilhouetteOptions::cancel stopped (a cancel or a deadline on the
  /// token; its reason() tells which), not because of the face's own budget or work bound.
  bool cancelled = false;
  std::vector<SilhouetteCurve> curves;
  std::vector<SilhouettePoint> points;     ///< components shorter than the tolerance
  std::vector<glm::dvec2> singularPoints;  ///< uv of crossings / isolated points of F = 0
  /// The (u, v) boxes (u0, v0, u1, v1) the solver left unresolved around singular points
  /// (curves meeting there end on the box, not at one point); crossings found while linking
  /// as boxes of no size.
  std::vector<glm::dvec4> singularBoxes;
  SilhouetteStats stats;
};

/// Silhouettes of a face (its surface, clipped to its trims) for one light.
FaceSilhouettes faceSilhouettes(const Face& face, const Model* model, const Light& light,
                                const SilhouetteOptions& opt = {});

/// Silhouettes of an untrimmed surface (the whole domain) for one light.
FaceSilhouettes surfaceSilhouettes(const BSplineSurface& s, const Light& light, const SilhouetteOptions& opt = {});

/// Signed V̂·n̂ at (u, v) with per-point unit vectors (n = Su × Sv, the geometric normal; V = S − l
/// for a point light; Eq. 2 / Eq. 4 normalised): its absolute value is the silhouette residual.
/// 0 where V = 0 or the normal degenerates (|Su × Sv| ≤ 1e-12·|Su|·|Sv|).
double unitSilhouetteField(const BSplineSurface& s, const Light& light, double u, double v);

/// Evaluate a surface at unwrapped parameters (periodic seams wrap when the surface is closed).
glm::dvec3 evalWrapped(const BSplineSurface& s, double u, double v);

}  // namespace sv
