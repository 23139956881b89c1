#include "shadowvol/trim.h"

#include <algorithm>
#include <cmath>

#include "shadowvol/knots.h"

namespace sv {

namespace {

/// Poles closer than this, relative to the pole box diagonal, are the same point.
constexpr double kSamePoleRel = 1e-10;
/// Loops within this of the domain border (relative to the domain extent) run along it.
constexpr double kOnBorderRel = 1e-9;
/// Points within this of a loop (relative to the domain extent) count as inside.
constexpr double kInsideMarginRel = 1e-9;
/// Most horizontal bands of inside()'s segment index (about √(segments) of them).
constexpr int kMaxBands = 1024;

bool columnsMatch(const BSplineSurface& s, bool alongU) {
  const double tol = kSamePoleRel * std::max(s.poleBox().diagonal(), 1e-300);
  if (alongU) {
    for (int j = 0; j < s.nv; ++j)
      if (glm::length(s.pole(0, j) - s.pole(s.nu - 1, j)) > tol) return false;
  } else {
    for (int i = 0; i < s.nu; ++i)
      if (glm::length(s.pole(i, 0) - s.pole(i, s.nv - 1)) > tol) return false;
  }
  return true;
}

}  // namespace

bool closedInU(const BSplineSurface& s) { return columnsMatch(s, true); }
bool closedInV(const BSplineSurface& s) { return columnsMatch(s, false); }

glm::dvec2 wrapIntoDomain(const BSplineSurface& s, bool closedU, bool closedV, glm::dvec2 uv) {
  if (closedU) {
    const double P = s.u1() - s.u0();
    uv.x = s.u0() + std::fmod(std::fmod(uv.x - s.u0(), P) + P, P);
  }
  if (closedV) {
    const double P = s.v1() - s.v0();
    uv.y = s.v0() + std::fmod(std::fmod(uv.y - s.v0(), P) + P, P);
  }
  return uv;
}

TrimRegion::TrimRegion(const BSplineSurface& s)
    : u0_(s.u0()), u1_(s.u1()), v0_(s.v0()), v1_(s.v1()), periodicU_(closedInU(s)), periodicV_(closedInV(s)) {}

TrimRegion::TrimRegion(const Face& face, const Model& model, int samplesPerSpan) : TrimRegion(face.surface) {
  const double du = u1_ - u0_, dv = v1_ - v0_;
  eps_ = kInsideMarginRel * std::max(du, dv);
  bool allOnBorder = true;
  for (const Loop& loop : face.loops) {
    std::vector<glm::dvec2> poly;
    std::vector<std::pair<int, double>> origin;
    for (int ci : loop.coedges) {
      const CoEdge& ce = model.coedges[ci];
      const Edge& ed = model.edges[ce.edge];
      const Curve2& c = ce.pcurve;
      // The part of the pcurve the edge uses ([t0, t1]), sampled per Bézier span.
      const double a = std::max(ed.t0, c.firstParam()), b = std::min(ed.t1, c.lastParam());
      std::vector<double> ts;
      const auto ks = distinctKnots(c.knots);
      for (size_t k = 0; k + 1 < ks.size(); ++k)
        for (int s = 0; s < samplesPerSpan; ++s) {
          const double t = ks[k] + (ks[k + 1] - ks[k]) * s / samplesPerSpan;
          if (t > a && t < b) ts.push_back(t);
        }
      ts.insert(ts.begin(), a);
      ts.push_back(b);
      if (ce.reversed) std::reverse(ts.begin(), ts.end());
      for (double t : ts) {
        const glm::dvec2 p = c.eval(t);
        const bool border = std::abs(p.x - u0_) <= kOnBorderRel * du || std::abs(p.x - u1_) <= kOnBorderRel * du ||
                            std::abs(p.y - v0_) <= kOnBorderRel * dv || std::abs(p.y - v1_) <= kOnBorderRel * dv;
        allOnBorder = allOnBorder && border;
        poly.push_back(p);
        origin.emplace_back(ci, t);
      }
    }
    if (poly.size() >= 3) {
      polys_.push_back(std::move(poly));
      origin_.push_back(std::move(origin));
    }
  }
  whole_ = allOnBorder || polys_.empty();
  if (!whole_) bands_.emplace(polys_, kMaxBands);
}

glm::dvec2 TrimRegion::wrap(glm::dvec2 uv) const {
  if (periodicU_) {
    const double P = u1_ - u0_;
    uv.x = u0_ + std::fmod(std::fmod(uv.x - u0_, P) + P, P);
  }
  if (periodicV_) {
    const double P = v1_ - v0_;
    uv.y = v0_ + std::fmod(std::fmod(uv.y - v0_, P) + P, P);
  }
  return uv;
}

TrimRegion::Nearest TrimRegion::nearestBoundary(glm::dvec2 uv) const {
  Nearest best;
  uv = wrap(uv);
  for (size_t p = 0; p < polys_.size(); ++p) {
    const auto& poly = polys_[p];
    for (size_t i = 0; i + 1 < poly.size(); ++i) {
      const glm::dvec2 a = poly[i], ab = poly[i + 1] - a;
      const double L2 = glm::dot(ab, ab);
      const double f = L2 > 0 ? std::clamp(glm::dot(uv - a, ab) / L2, 0.0, 1.0) : 0.0;
      const double d = glm::length(uv - (a + f * ab));
      if (d < best.distance) {
        const auto& o0 = origin_[p][i];
        const auto& o1 = origin_[p][i + 1];
        best.distance = d;
        if (o0.first == o1.first) {
          best.coedge = o0.first;
          best.t = o0.second + f * (o1.second - o0.second);
        } else {  // a chord across a vertex: the nearer end's co-edge
          best.coedge = f < 0.5 ? o0.first : o1.first;
          best.t = f < 0.5 ? o0.second : o1.second;
        }
      }
    }
  }
  return best;
}

bool TrimRegion::onSegment(glm::dvec2 uv, glm::dvec2 a, glm::dvec2 b) const {
  const glm::dvec2 ab = b - a;
  const double L2 = glm::dot(ab, ab);
  const double t = L2 > 0 ? std::clamp(glm::dot(uv - a, ab) / L2, 0.0, 1.0) : 0.0;
  return glm::length(uv - (a + t * ab)) <= eps_;
}

bool TrimRegion::inside(glm::dvec2 uv) const {
  if (whole_) return true;
  uv = wrap(uv);
  // Near a loop (within eps of a segment, in the bands of [v − eps, v + eps]): inside.
  for (int b = bands_->of(uv.y - eps_); b <= bands_->of(uv.y + eps_); ++b)
    for (const auto& [a, c] : bands_->at(b))
      if (onSegment(uv, a, c)) return true;
  // Even–odd rule over all loops (independent of their orientation).
  return bands_->evenOdd(uv);
}

void TrimRegion::insideRow(double v, const std::vector<double>& us, std::vector<std::uint8_t>& in) const {
  in.assign(us.size(), 1);
  if (whole_) return;
  const double wv = wrap({u0_, v}).y;
  // The segments that can answer for a point of the row: within eps of it in v (the distance
  // test) or crossing it (the even–odd test); no other segment changes inside()'s answer.
  std::vector<std::pair<glm::dvec2, glm::dvec2>> near;
  for (const auto& poly : polys_) {
    const size_t n = poly.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const glm::dvec2 a = poly[j], b = poly[i];
      if (std::min(a.y, b.y) - eps_ <= wv && wv <= std::max(a.y, b.y) + eps_) near.emplace_back(a, b);
    }
  }
  for (size_t k = 0; k < us.size(); ++k) {
    const glm::dvec2 uv(wrap({us[k], v}).x, wv);
    bool odd = false, onLoop = false;
    for (const auto& [a, b] : near) {
      if (onSegment(uv, a, b)) {
        onLoop = true;
        break;
      }
      if (crossesRightOf(uv, a, b)) odd = !odd;
    }
    in[k] = onLoop || odd;
  }
}

bool TrimRegion::rectangleOutside(glm::dvec2 lo, glm::dvec2 hi, double margin) const {
  if (whole_) return false;
  lo -= glm::dvec2(margin + eps_);
  hi += glm::dvec2(margin + eps_);
  // A loop segment meets the rectangle when its part inside the slabs lo.x..hi.x and
  // lo.y..hi.y is not empty (Liang–Barsky clipping of a + s·(b − a), s in [0, 1]).
  auto meets = [&](glm::dvec2 a, glm::dvec2 b) {
    double s0 = 0, s1 = 1;
    const glm::dvec2 d = b - a;
    for (int k = 0; k < 2; ++k) {
      if (d[k] == 0) {
        if (a[k] < lo[k] || a[k] > hi[k]) return false;
        continue;
      }
      double e0 = (lo[k] - a[k]) / d[k], e1 = (hi[k] - a[k]) / d[k];
      if (e0 > e1) std::swap(e0, e1);
      s0 = std::max(s0, e0);
      s1 = std::min(s1, e1);
      if (s0 > s1) return false;
    }
    return true;
  };
  for (const auto& poly : polys_)
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
      if (meets(poly[j], poly[i])) return false;
  // No loop meets it: the rectangle is wholly inside or wholly outside, as its centre is.
  return !inside(0.5 * (lo + hi));
}

}  // namespace sv
