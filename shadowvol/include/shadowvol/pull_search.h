#pragma once
/// \file pull_search.h
/// The mould designer's question — which pull direction leaves the least undercut — over the
/// whole sphere of directions. A two-plate mould pulled along d and −d leaves a point p of the
/// part undercut when p faces one of them (n·d ≠ 0) but is hidden from it along the pull
/// (accessibility.h's definition), so the undercut area of d is a surface integral of one ray
/// test per point: it is estimated on a fixed set of area-weighted points of the faces (the
/// same points for every direction, so directions compare without sampling noise between them),
/// first on a Fibonacci grid of directions, then on finer caps around the best; the caller
/// evaluates the best few exactly (accessibility()).
#include <atomic>

#include "shadowvol/cancel.h"
#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "shadowvol/model.h"
#include "shadowvol/ray_caster.h"

namespace sv {

struct PullSearchOptions {
  /// Fibonacci directions on the sphere in the first pass (with the axes and the normals of the
  /// three largest planes)
  int coarseDirections = 192;
  int keep = 4;                ///< best first-pass directions refined
  int refineDirections = 32;   ///< directions on each cap around a kept one (radius: the coarse spacing)
  int samples = 2000;          ///< area-weighted points on the faces (about)
  unsigned seed = 1;           ///< jitter of the points (fixed: results are reproducible)
  int threads = 0;             ///< 0 = all hardware threads; results do not depend on it
  const CancelToken* cancel = nullptr;
  ProgressFn progress;
};

struct PullCandidate {
  glm::dvec3 d{0, 0, -1};     ///< unit; the mould pair is (d, −d)
  double undercutArea = 0;    ///< estimated (model units²)
};

struct PullSearchResult {
  std::vector<PullCandidate> ranked;  ///< every direction evaluated, least undercut first
  double totalArea = 0;               ///< Σ face areas (the weights' total)
  int samples = 0;                    ///< points used
  long rays = 0;
};

/// Area-weighted points of the faces: (face, u, v, weight) with Σ weights per face equal to its
/// trimmed area.
struct SurfaceSample {
  int face = -1;
  double u = 0, v = 0, weight = 0;
};
std::vector<SurfaceSample> surfaceSamples(const Model& model, int count, unsigned seed);

/// The undercut area of the mould pair (d, −d) on the given samples.
double undercutEstimate(const Model& model, const RayCaster& rc, const std::vector<SurfaceSample>& samples,
                        const glm::dvec3& d);

/// n directions of a Fibonacci lattice on the unit sphere (nearly uniform).
std::vector<glm::dvec3> fibonacciSphere(int n);

/// Rank pull directions over the whole sphere by estimated undercut area.
PullSearchResult searchPullDirections(const Model& model, const RayCaster& rc, const PullSearchOptions& opt = {});

}  // namespace sv
