#pragma once
/// \file box.h
/// Axis-aligned bounding boxes in model space.
#include <glm/vec3.hpp>
#include <glm/geometric.hpp>
#include <limits>

namespace sv {

/// An axis-aligned box; empty until a point is added.
struct Box {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()};
  glm::dvec3 hi{-std::numeric_limits<double>::infinity()};

  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  void add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Box& b) {
    if (!b.empty()) {
      add(b.lo);
      add(b.hi);
    }
  }
  /// Length of the diagonal; 0 for an empty box.
  double diagonal() const { return empty() ? 0.0 : glm::length(hi - lo); }
  glm::dvec3 center() const { return 0.5 * (lo + hi); }
  bool contains(const glm::dvec3& p, double margin = 0.0) const {
    return p.x >= lo.x - margin && p.y >= lo.y - margin && p.z >= lo.z - margin &&
           p.x <= hi.x + margin && p.y <= hi.y + margin && p.z <= hi.z + margin;
  }
};

}  // namespace sv
