#include "shadowvol/segment_bands.h"

#include <algorithm>
#include <cmath>

namespace sv {

bool insideEvenOdd(const std::vector<glm::dvec2>& poly, glm::dvec2 p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if (crossesRightOf(p, poly[j], poly[i])) in = !in;
  return in;
}

bool insidePolygon(const std::vector<glm::dvec2>& outer, const std::vector<glm::dvec2>& loop) {
  if (outer.empty() || loop.empty()) return false;
  const size_t n = std::min<size_t>(9, loop.size());
  size_t in = 0;
  for (size_t k = 0; k < n; ++k)
    if (insideEvenOdd(outer, loop[k * loop.size() / n])) ++in;
  return 2 * in > n;
}

SegmentBands::SegmentBands(const std::vector<std::vector<glm::dvec2>>& polys, int maxBands) {
  // Step 1: the y-range and the band count.
  lo_ = INFINITY;
  double hi = -INFINITY;
  size_t n = 0;
  for (const auto& poly : polys)
    for (const glm::dvec2& q : poly) lo_ = std::min(lo_, q.y), hi = std::max(hi, q.y), ++n;
  const int count = hi > lo_ ? std::clamp(static_cast<int>(std::sqrt(static_cast<double>(n))), 1, maxBands) : 1;
  h_ = hi > lo_ ? (hi - lo_) / count : 1;
  // Step 2: each segment into the bands it meets.
  bands_.resize(static_cast<size_t>(count));
  for (const auto& poly : polys)
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
      for (int b = of(std::min(poly[j].y, poly[i].y)); b <= of(std::max(poly[j].y, poly[i].y)); ++b)
        bands_[static_cast<size_t>(b)].emplace_back(poly[j], poly[i]);
}

int SegmentBands::of(double y) const {
  // In doubles before the cast: y may be far outside the polygons (or NaN: band 0, where no
  // segment's y-range holds it).
  const double k = std::floor((y - lo_) / h_);
  if (!(k > 0)) return 0;
  return k >= static_cast<double>(bands_.size()) ? count() - 1 : static_cast<int>(k);
}

bool SegmentBands::evenOdd(glm::dvec2 p) const {
  bool in = false;
  for (const auto& [a, b] : at(of(p.y)))
    if (crossesRightOf(p, a, b)) in = !in;
  return in;
}

}  // namespace sv
