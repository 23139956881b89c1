#pragma once
/// \file scan_convert.h
/// The renderer's scan conversion (internal): triangles clipped against the near plane and
/// rasterised by scan lines with perspective-correct depth and barycentrics, and the Z-buffer's
/// per-pixel content.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "render/renderer.h"

namespace sv::render {

/// A vertex after projection: screen x, y, view depth z, and its attributes.
struct SV {
  glm::dvec3 s;  // x, y (pixels), z (depth along forward)
  glm::dvec3 p, n;
  glm::dvec2 uv;
};

/// What the Z-buffer holds per pixel (row-major from the top): the depth along the viewing
/// direction of the visible point, its face (−1: none), position, normal and (u, v).
struct VisibleSurface {
  int width = 0, height = 0;
  std::vector<double> depth;
  std::vector<int> face;
  std::vector<glm::dvec3> pos, nrm;
  std::vector<glm::dvec2> uv;
  size_t size() const { return depth.size(); }
};

/// Clip a triangle against the near plane z > near (view depth) — the part behind the eye is
/// cut off, so rulings that pass the eye still rasterise their visible part.
std::vector<std::array<SV, 3>> clipNear(const View& v, const Mesh& mesh, const std::array<int, 3>& tri);

/// Scan-line rasterisation of one screen triangle: for each row whose pixel centres it covers,
/// the span between its edges; fragments get perspective-correct depth and barycentrics.
template <class F>
void scanTriangle(const std::array<SV, 3>& t, int width, int height, F&& fragment) {
  const glm::dvec3 &a = t[0].s, &b = t[1].s, &c = t[2].s;
  const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  if (area == 0 || !std::isfinite(area)) return;
  const double ymin = std::min({a.y, b.y, c.y}), ymax = std::max({a.y, b.y, c.y});
  const int j0 = std::max(0, static_cast<int>(std::ceil(ymin - 0.5))), j1 = std::min(height - 1, static_cast<int>(std::floor(ymax - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    const double y = j + 0.5;
    // The span of the row: where it crosses the triangle's edges.
    double xl = INFINITY, xr = -INFINITY;
    const glm::dvec3* e[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
    for (auto& ed : e) {
      const glm::dvec3 &p = *ed[0], &q = *ed[1];
      if ((p.y <= y && q.y >= y) || (q.y <= y && p.y >= y)) {
        if (p.y == q.y) {
          xl = std::min({xl, p.x, q.x});
          xr = std::max({xr, p.x, q.x});
        } else {
          const double x = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
          xl = std::min(xl, x);
          xr = std::max(xr, x);
        }
      }
    }
    const int i0 = std::max(0, static_cast<int>(std::ceil(xl - 0.5))), i1 = std::min(width - 1, static_cast<int>(std::floor(xr - 0.5)));
    for (int i = i0; i <= i1; ++i) {
      const double x = i + 0.5;
      const double l1 = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / area;
      const double l2 = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / area;
      const double l0 = 1 - l1 - l2;
      // Perspective-correct weights: linear in 1/z on the screen.
      const double w0 = l0 / a.z, w1 = l1 / b.z, w2 = l2 / c.z, ws = w0 + w1 + w2;
      if (!(ws > 0)) continue;
      fragment(i, j, 1.0 / ws, glm::dvec3(w0, w1, w2) / ws);
    }
  }
}

}  // namespace sv::render
