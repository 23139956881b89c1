#pragma once
/// \file zero_set.h
/// The zero set of a piecewise-Bernstein scalar field F(u, v) by subdivision (in the manner of
/// Elber's solvers): prune patches whose coefficients share a sign, subdivide until F is
/// monotone in u or in v on a patch (then each zero-set piece there is a graph over the other
/// parameter), and trace each piece with Newton/bisection onto F = 0.
#include <atomic>

#include "shadowvol/cancel.h"
#include <chrono>
#include <glm/vec2.hpp>
#include <vector>

#include "shadowvol/bezier_patch.h"

namespace sv {

/// One Bézier patch of the field, with its per-coefficient rounding bounds.
struct FieldPatch {
  BezierPatch<double> F;    ///< the field
  BezierPatch<double> E;    ///< |rounding error| bound per coefficient of F (≥ 0)
  /// Sides whose 3D image is a single point (a pole): 0 = u0, 1 = u1, 2 = v0, 3 = v1. F vanishes
  /// there identically because n = 0, which is no silhouette.
  bool collapsed[4] = {false, false, false, false};
  /// Sides lying on the domain boundary of the face; on a periodic seam only the u1 / v1 side
  /// (the u0 / v0 side is the same curve, emitted once like an interior knot line).
  bool onDomainBoundary[4] = {false, false, false, false};
  /// Sides on a C0 knot line (multiplicity ≥ degree): the normal jumps there, so the
  /// surface has a crease that acts like a shared edge (Eq. 5): where the two sides' signs
  /// differ, the crease itself is a silhouette.
  bool crease[4] = {false, false, false, false};
  int gridU = 0, gridV = 0;  ///< position in the face's patch grid
};

struct ZeroSetOptions {
  bool prune = true;         ///< drop patches of one sign (off only to measure the saving)
  double minPatchU = 1e-9;   ///< smallest patch extent along u (absolute parameter units)
  double minPatchV = 1e-9;   ///< along v
  double rootTolRel = 1e-13; ///< parameter tolerance of roots, relative to the patch extent
  int samplesPerPiece = 6;   ///< interior samples per traced leaf piece (the fitter adds more)
  /// Samples are added to a traced piece until the curve at the middle of every interval is
  /// within this fraction of the interval's chord of the chord's midpoint (the fitter's first
  /// reference; silhouette.cpp), up to maxSamplesPerPiece.
  double traceFlatRel = 1e-2;
  int maxSamplesPerPiece = 512;
  long maxPatches = 2'000'000;
  const CancelToken* cancel = nullptr;  ///< optional cancellation flag
  const std::chrono::steady_clock::time_point* deadline = nullptr;  ///< optional time limit
};

/// A piece of the zero set inside one leaf: points on F = 0 in order.
struct ZeroPiece {
  std::vector<glm::dvec2> pts;
  /// −1: a traced curve; 0: lies along a line u = const (a knot line or side); 1: v = const.
  int iso = -1;
};

/// Pieces found, unresolved singular patches, and the counts of the work done.
struct ZeroSetResult {
  std::vector<ZeroPiece> pieces;
  std::vector<glm::dvec4> singularBoxes;  ///< (u0, v0, u1, v1) of unresolved tiny patches
  long visited = 0, pruned = 0, leaves = 0, zeroPatches = 0, deflated = 0;
  bool finished = true;
};

/// Zero set of F over all patches. Pieces from neighbouring leaves share end points (up to
/// root tolerance); linking them is the caller's job.
ZeroSetResult zeroSet(const std::vector<FieldPatch>& patches, const ZeroSetOptions& opt);

}  // namespace sv
