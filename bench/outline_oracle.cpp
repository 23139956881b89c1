/// \file outline_oracle.cpp
#include "outline_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace svbench {

namespace {
/// Polyline samples per pole of an oracle curve (at least kMinSamples per curve).
constexpr int kSamplesPerPole = 12;
constexpr int kMinSamples = 64;
/// Grid cells along the longer side of the projected box.
constexpr int kGridCells = 256;
/// Golden-section iterations (the bracket shrinks by 0.618 each: 60 → 3e-13 of a segment pair).
constexpr int kGoldenIters = 60;

double segDistance(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& q) {
  const glm::dvec2 d = b - a;
  const double l2 = glm::dot(d, d);
  const double s = l2 > 0 ? std::clamp(glm::dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + s * d));
}
}  // namespace

ProjectedOracle::ProjectedOracle(std::vector<sv::Curve3> curves, const glm::dvec3& e1, const glm::dvec3& e2)
    : curves_(std::move(curves)), e1_(e1), e2_(e2) {
  // Dense polylines of the projected curves
  lo_ = glm::dvec2(std::numeric_limits<double>::infinity());
  hi_ = -lo_;
  for (int c = 0; c < static_cast<int>(curves_.size()); ++c) {
    const sv::Curve3& C = curves_[c];
    const int n = std::max(kMinSamples, kSamplesPerPole * C.poleCount());
    const double ta = C.firstParam(), tb = C.lastParam();
    glm::dvec2 prev = project(C.eval(ta));
    lo_ = glm::min(lo_, prev);
    hi_ = glm::max(hi_, prev);
    for (int k = 1; k <= n; ++k) {
      const double t0 = ta + (tb - ta) * (k - 1) / n, t1 = ta + (tb - ta) * k / n;
      const glm::dvec2 p = project(C.eval(t1));
      segs_.push_back({c, t0, t1, prev, p});
      lo_ = glm::min(lo_, p);
      hi_ = glm::max(hi_, p);
      prev = p;
    }
  }
  if (segs_.empty()) return;
  // Uniform grid over the projected box
  const glm::dvec2 ext = hi_ - lo_;
  cell_ = std::max(std::max(ext.x, ext.y) / kGridCells, 1e-300);
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y / cell_)) + 1);
  grid_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (int s = 0; s < static_cast<int>(segs_.size()); ++s) {
    const glm::dvec2 a = glm::min(segs_[s].a, segs_[s].b), b = glm::max(segs_[s].a, segs_[s].b);
    const int i0 = std::clamp(static_cast<int>((a.x - lo_.x) / cell_), 0, nx_ - 1);
    const int i1 = std::clamp(static_cast<int>((b.x - lo_.x) / cell_), 0, nx_ - 1);
    const int j0 = std::clamp(static_cast<int>((a.y - lo_.y) / cell_), 0, ny_ - 1);
    const int j1 = std::clamp(static_cast<int>((b.y - lo_.y) / cell_), 0, ny_ - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) grid_[static_cast<size_t>(j) * nx_ + i].push_back(s);
  }
}

double ProjectedOracle::refine(const Seg& s, const glm::dvec2& q) const {
  // Golden-section search of |P(C(t)) − q| over the segment and its two neighbours' spans
  const sv::Curve3& C = curves_[s.curve];
  const double h = s.t1 - s.t0;
  double a = std::max(C.firstParam(), s.t0 - h), b = std::min(C.lastParam(), s.t1 + h);
  auto f = [&](double t) { return glm::length(project(C.eval(t)) - q); };
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < kGoldenIters; ++k) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - r * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + r * (b - a), f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(s.t0), f(s.t1)});
}

double ProjectedOracle::distance(const glm::dvec2& q) const {
  if (segs_.empty()) return std::numeric_limits<double>::infinity();
  // Rings of cells around q's cell until no nearer segment can lie further out
  const int ci = std::clamp(static_cast<int>(std::floor((q.x - lo_.x) / cell_)), 0, nx_ - 1);
  const int cj = std::clamp(static_cast<int>(std::floor((q.y - lo_.y) / cell_)), 0, ny_ - 1);
  // q outside the grid: cells are at least this far away
  const double outside = glm::length(glm::max(glm::max(lo_ - q, q - (lo_ + cell_ * glm::dvec2(nx_, ny_))), 0.0));
  double best = std::numeric_limits<double>::infinity();
  int bestSeg = -1;
  const int maxRing = std::max(nx_, ny_);
  for (int r = 0; r <= maxRing; ++r) {
    if (bestSeg >= 0 && best <= outside + (r - 1) * cell_) break;
    for (int j = cj - r; j <= cj + r; ++j) {
      if (j < 0 || j >= ny_) continue;
      for (int i = ci - r; i <= ci + r; ++i) {
        if (i < 0 || i >= nx_) continue;
        if (std::max(std::abs(i - ci), std::abs(j - cj)) != r) continue;
        for (int s : grid_[static_cast<size_t>(j) * nx_ + i]) {
          const double d = segDistance(segs_[s].a, segs_[s].b, q);
          if (d < best) best = d, bestSeg = s;
        }
      }
    }
  }
  return bestSeg < 0 ? best : refine(segs_[bestSeg], q);  // on the curve itself, not its polyline
}

ErrorSummary summarize(std::vector<double> d) {
  ErrorSummary s;
  s.count = d.size();
  if (d.empty()) {
    s.max = s.median = std::nan("");
    return s;
  }
  std::sort(d.begin(), d.end());
  s.max = d.back();
  s.median = d.size() % 2 ? d[d.size() / 2] : 0.5 * (d[d.size() / 2 - 1] + d[d.size() / 2]);
  return s;
}

}  // namespace svbench
