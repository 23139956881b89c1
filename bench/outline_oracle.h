#pragma once
/// \file outline_oracle.h
/// The exact contours of a model for one directional light, seen along the light: the oracle
/// against which outlines that come as 2D drawings (HLRBRep_Algo, HLRBRep_PolyAlgo) or as
/// polylines (Contap_Contour) are measured in the bench.
///
/// A point q of a method's output, projected along the light onto the plane ⟂ V̂ (basis e1, e2),
/// is scored by its distance in that plane to the nearest oracle curve, also projected. The
/// oracle curves are shadowvol's contours at tolerance 1e-10 of the diagonal (interior and
/// shared-edge silhouettes), so the oracle itself is within 1e-10·diagonal of the true zero set.
/// The distance is exact on the curves: the nearest segment of a dense polyline is found in a
/// uniform grid, then the curve parameter is refined by golden-section search over the two
/// segments around it. The measure is one-sided: a method that misses a curve is not penalised
/// (its output is only checked for lying on some true contour).
#include <glm/glm.hpp>
#include <vector>

#include "shadowvol/bspline_curve.h"

namespace svbench {

class ProjectedOracle {
 public:
  /// curves: the oracle's 3D curves; e1, e2: orthonormal basis of the plane ⟂ the light.
  ProjectedOracle(std::vector<sv::Curve3> curves, const glm::dvec3& e1, const glm::dvec3& e2);

  glm::dvec2 project(const glm::dvec3& p) const { return {glm::dot(p, e1_), glm::dot(p, e2_)}; }
  /// Distance (model units) in the projection plane from q to the nearest oracle curve;
  /// infinity when the oracle is empty.
  double distance(const glm::dvec2& q) const;
  bool empty() const { return segs_.empty(); }
  size_t curveCount() const { return curves_.size(); }

 private:
  struct Seg {
    int curve;
    double t0, t1;
    glm::dvec2 a, b;
  };
  double refine(const Seg& s, const glm::dvec2& q) const;

  std::vector<sv::Curve3> curves_;
  glm::dvec3 e1_, e2_;
  std::vector<Seg> segs_;
  glm::dvec2 lo_{0}, hi_{0};
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> grid_;  ///< segment indices per cell
};

/// Max and median of a set of distances (NaN when empty).
struct ErrorSummary {
  double max = 0, median = 0;
  size_t count = 0;
};
ErrorSummary summarize(std::vector<double> d);

}  // namespace svbench
