#pragma once
/// \file segment_bands.h
/// The segments of a set of closed polygons in horizontal bands, for point queries that only
/// need the segments near the point's y: the even–odd rule toggles only on segments whose
/// y-range holds y (all in y's band: the band index is monotone in y), and a segment within d
/// of the point lies in a band of [y − d, y + d]. Used by TrimRegion::inside and the
/// arrangement's trim tests (uv_regions.cpp).
#include <glm/vec2.hpp>
#include <utility>
#include <vector>

namespace sv {

/// True iff the segment [a, b] toggles the even–odd rule at p: its y-range holds p.y (half-open)
/// and it passes to the right of p.
inline bool crossesRightOf(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  return (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
}

/// The even–odd rule over one closed polygon (the closing segment included).
bool insideEvenOdd(const std::vector<glm::dvec2>& poly, glm::dvec2 p);

/// Whether the closed polygon `loop`, which does not cross `outer`, lies inside it: the verdict
/// of most of up to 9 of its vertices spread along it. Loops of a face may touch at a vertex
/// (a hole tangent to the outer boundary), where the even–odd rule of that one point decides
/// nothing; every other vertex is strictly inside or strictly outside.
bool insidePolygon(const std::vector<glm::dvec2>& outer, const std::vector<glm::dvec2>& loop);

class SegmentBands {
 public:
  using Segment = std::pair<glm::dvec2, glm::dvec2>;
  /// About √(vertices) bands (at most maxBands) over the polygons' y-range, each segment (the
  /// closing one included) in every band its y-range meets.
  explicit SegmentBands(const std::vector<std::vector<glm::dvec2>>& polys, int maxBands = 1024);
  int count() const { return static_cast<int>(bands_.size()); }
  /// The band of y, clamped to the first and last (NaN: band 0).
  int of(double y) const;
  const std::vector<Segment>& at(int band) const { return bands_[static_cast<size_t>(band)]; }
  /// The y-range of a band.
  double bottom(int band) const { return lo_ + band * h_; }
  double top(int band) const { return lo_ + (band + 1) * h_; }
  /// The even–odd rule over all polygons at p.
  bool evenOdd(glm::dvec2 p) const;

 private:
  double lo_ = 0, h_ = 1;
  std::vector<std::vector<Segment>> bands_;
};

}  // namespace sv
