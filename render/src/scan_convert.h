#pragma once
/// \file scan_convert.h
/// The renderer's scan conversion (internal): triangles clipped against the near plane and
/// rasterised by scan lines, 1/depth stepped along each span (it is affine on the screen), and
/// the Z-buffer's per-pixel content.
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
/// direction of the visible point, its face (−1: none) and the triangle of that face's mesh
/// it was drawn from, its position, normal and (u, v), and whether the point is on the true
/// surface (Newton settled) or the tessellation's.
struct VisibleSurface {
  int width = 0, height = 0;
  std::vector<double> depth;
  std::vector<int> face, tri;
  std::vector<glm::dvec3> pos, nrm;
  std::vector<glm::dvec2> uv;
  std::vector<std::uint8_t> exact;
  size_t size() const { return depth.size(); }
};

/// Clip a triangle against the near plane z > near (view depth) — the part behind the eye is
/// cut off, so rulings that pass the eye still rasterise their visible part.
std::vector<std::array<SV, 3>> clipNear(const View& v, const Mesh& mesh, const std::array<int, 3>& tri);

/// Scan-line rasterisation of one screen triangle (corners: x, y in pixels, z the depth) over
/// the rows [rowBegin, rowEnd): the pixel centres (x, y) with ymin ≤ y < ymax and, in each row,
/// xl ≤ x < xr between its edges (half-open: a centre on an edge two triangles share is drawn
/// by one of them only, and by one at least: each edge is evaluated from its lower end, the
/// same numbers for both). 1/z, affine on the screen, is stepped along the span.
/// fragment(i, j, 1/z).
template <class F>
void scanTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, int width, int rowBegin, int rowEnd,
                  F&& fragment) {
  const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  if (area == 0 || !std::isfinite(area)) return;
  const double ymin = std::min({a.y, b.y, c.y}), ymax = std::max({a.y, b.y, c.y});
  const int j0 = std::max(rowBegin, static_cast<int>(std::ceil(ymin - 0.5)));
  const int j1 = std::min(rowEnd - 1, static_cast<int>(std::ceil(ymax - 0.5)) - 1);
  if (j0 > j1) return;
  // 1/z = ia + gx·(x − a.x) + gy·(y − a.y).
  const double ia = 1 / a.z, ib = 1 / b.z, ic = 1 / c.z;
  const double gx = ((ib - ia) * (c.y - a.y) - (ic - ia) * (b.y - a.y)) / area;
  const double gy = ((ic - ia) * (b.x - a.x) - (ib - ia) * (c.x - a.x)) / area;
  // Edges from their lower end (ties: the smaller x), with their slopes dx/dy.
  struct EdgeLine {
    const glm::dvec3 *p, *q;
    double slope;
  } edge[3];
  const glm::dvec3* ends[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  for (int e = 0; e < 3; ++e) {
    const glm::dvec3 *p = ends[e][0], *q = ends[e][1];
    if (q->y < p->y || (q->y == p->y && q->x < p->x)) std::swap(p, q);
    edge[e] = {p, q, q->y > p->y ? (q->x - p->x) / (q->y - p->y) : 0.0};
  }
  for (int j = j0; j <= j1; ++j) {
    const double y = j + 0.5;
    double xl = INFINITY, xr = -INFINITY;
    for (const EdgeLine& ed : edge) {
      if (ed.p->y > y || ed.q->y < y) continue;
      if (ed.p->y == ed.q->y) {
        xl = std::min(xl, ed.p->x);
        xr = std::max(xr, ed.q->x);
      } else {
        const double x = ed.p->x + (y - ed.p->y) * ed.slope;
        xl = std::min(xl, x);
        xr = std::max(xr, x);
      }
    }
    const int i0 = std::max(0, static_cast<int>(std::ceil(xl - 0.5))), i1 = std::min(width - 1, static_cast<int>(std::ceil(xr - 0.5)) - 1);
    if (i0 > i1) continue;
    double iz = ia + gx * (i0 + 0.5 - a.x) + gy * (y - a.y);
    for (int i = i0; i <= i1; ++i, iz += gx)
      if (iz > 0) fragment(i, j, iz);
  }
}

/// The vertices of a mesh on the screen (View::project), computed once for all its triangles.
inline std::vector<glm::dvec3> projectVertices(const View& view, const Mesh& m) {
  std::vector<glm::dvec3> s(m.pos.size());
  for (size_t k = 0; k < s.size(); ++k) s[k] = view.project(m.pos[k]);
  return s;
}

/// Every piece of triangle t of m in front of the near plane, as screen corners: the triangle
/// itself when all its corners are (no copy, no allocation), else clipNear's pieces.
template <class F>
void forEachScreenPiece(const View& view, const Mesh& m, const std::vector<glm::dvec3>& screen, const std::array<int, 3>& t,
                        F&& piece) {
  const glm::dvec3 &a = screen[t[0]], &b = screen[t[1]], &c = screen[t[2]];
  if (a.z > view.nearDist && b.z > view.nearDist && c.z > view.nearDist) {
    piece(a, b, c);
    return;
  }
  if (a.z <= view.nearDist && b.z <= view.nearDist && c.z <= view.nearDist) return;
  for (const auto& st : clipNear(view, m, t)) piece(st[0].s, st[1].s, st[2].s);
}

}  // namespace sv::render
