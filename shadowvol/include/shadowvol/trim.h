#pragma once
/// \file trim.h
/// The trimmed domain of a face in (u, v): its loops as dense polygons, point classification.
#include <glm/vec2.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "shadowvol/model.h"
#include "shadowvol/segment_bands.h"

namespace sv {

class TrimRegion {
 public:
  /// Polygons from the face's loops (each pcurve sampled `samplesPerSpan` times per Bézier
  /// span). When the loops only run along the domain rectangle, the region is the whole
  /// domain and classification is trivially true.
  TrimRegion(const Face& face, const Model& model, int samplesPerSpan = 64);
  /// The whole domain of a surface.
  explicit TrimRegion(const BSplineSurface& s);

  bool wholeDomain() const { return whole_; }
  /// Inside the trimmed domain (points within `eps` of a loop count as inside). (u, v) may
  /// be unwrapped past a periodic seam; it is wrapped into the domain first.
  bool inside(glm::dvec2 uv) const;
  /// inside({u, v}) for every u of us, into in (resized): the same answers, from only the loop
  /// segments that reach within eps of the row v (a grid's rows classified in
  /// O(segments + points) rather than O(segments × points)).
  void insideRow(double v, const std::vector<double>& us, std::vector<std::uint8_t>& in) const;
  /// True iff the rectangle [lo, hi] (not wrapped) lies wholly outside the trimmed domain: no
  /// loop polygon comes within `margin` of it and its centre is outside. False for the whole
  /// domain.
  bool rectangleOutside(glm::dvec2 lo, glm::dvec2 hi, double margin) const;
  const std::vector<std::vector<glm::dvec2>>& polygons() const { return polys_; }
  /// Per polygon vertex: the co-edge (index into Model::coedges) and pcurve parameter it was
  /// sampled at (parallel to polygons()).
  const std::vector<std::vector<std::pair<int, double>>>& origins() const { return origin_; }

  /// The point of the loops' polygons nearest to uv (wrapped), and where it came from: the
  /// co-edge (index into Model::coedges) and its pcurve parameter, interpolated along the
  /// polygon's chord. coedge < 0 when the region has no loops.
  struct Nearest {
    int coedge = -1;
    double t = 0;
    double distance = INFINITY;
  };
  Nearest nearestBoundary(glm::dvec2 uv) const;

 private:
  glm::dvec2 wrap(glm::dvec2 uv) const;
  /// Within eps of the segment [a, b] (inside()'s margin).
  bool onSegment(glm::dvec2 uv, glm::dvec2 a, glm::dvec2 b) const;
  /// The loops' segments in horizontal bands (built unless the region is the whole domain), so
  /// that inside() looks at the segments near the point's v only.
  std::optional<SegmentBands> bands_;
  std::vector<std::vector<glm::dvec2>> polys_;
  /// Per polygon vertex: the co-edge and pcurve parameter it was sampled at.
  std::vector<std::vector<std::pair<int, double>>> origin_;
  double u0_, u1_, v0_, v1_;
  bool periodicU_ = false, periodicV_ = false;
  bool whole_ = true;
  double eps_ = 0;
};

/// Whether a surface closes on itself along u (first and last pole columns coincide in 3D) or v.
bool closedInU(const BSplineSurface& s);
bool closedInV(const BSplineSurface& s);
/// (u, v) moved by whole periods into the domain along the directions that close (unwrapped
/// parameters of curves that run past a seam).
glm::dvec2 wrapIntoDomain(const BSplineSurface& s, bool closedU, bool closedV, glm::dvec2 uv);

}  // namespace sv
