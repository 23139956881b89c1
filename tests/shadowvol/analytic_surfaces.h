#pragma once
/// Exact rational B-spline forms of analytic surfaces (NURBS Book §8), built here without
/// OpenCASCADE: the full circle with 9 poles, and surfaces of revolution about z.
#include <cmath>
#include <vector>

#include "shadowvol/bspline_surface.h"

namespace sv::test {

/// A planar profile in the (r, z) half-plane as a rational curve: poles, weights, knots, degree.
struct Profile {
  int degree;
  std::vector<double> knots;
  std::vector<glm::dvec2> rz;
  std::vector<double> w;
};

/// Revolve a profile about the z axis (u: around, degree 2 with 9 poles; v: along the profile).
inline BSplineSurface revolve(const Profile& pr, const glm::dvec3& offset = glm::dvec3(0.0)) {
  const double s = std::sqrt(0.5);
  const double cx[9] = {1, 1, 0, -1, -1, -1, 0, 1, 1};
  const double cy[9] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
  const double cw[9] = {1, s, 1, s, 1, s, 1, s, 1};
  const std::vector<double> U = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  const int nv = static_cast<int>(pr.rz.size());
  std::vector<glm::dvec3> pts;
  std::vector<double> w;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < nv; ++j) {
      pts.push_back(offset + glm::dvec3(pr.rz[j].x * cx[i], pr.rz[j].x * cy[i], pr.rz[j].y));
      w.push_back(cw[i] * pr.w[j]);
    }
  return BSplineSurface::fromPoles(2, pr.degree, U, pr.knots, 9, nv, pts, w);
}

/// Sphere of radius r: a semicircle from the south pole to the north pole, equator on the knot
/// v = 0.5 (so a light along z puts the silhouette exactly on a knot line).
inline BSplineSurface sphere(double r, const glm::dvec3& c = glm::dvec3(0.0)) {
  const double s = std::sqrt(0.5);
  return revolve({2, {0, 0, 0, 0.5, 0.5, 1, 1, 1}, {{0, -r}, {r, -r}, {r, 0}, {r, r}, {0, r}}, {1, s, 1, s, 1}}, c);
}

/// Torus about z with major radius R and minor radius r.
inline BSplineSurface torus(double R, double r, const glm::dvec3& c = glm::dvec3(0.0)) {
  const double s = std::sqrt(0.5);
  return revolve({2,
                  {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1},
                  {{R + r, 0}, {R + r, r}, {R, r}, {R - r, r}, {R - r, 0}, {R - r, -r}, {R, -r}, {R + r, -r}, {R + r, 0}},
                  {1, s, 1, s, 1, s, 1, s, 1}},
                 c);
}

/// Cylinder of radius r from z = 0 to z = h.
inline BSplineSurface cylinder(double r, double h) { return revolve({1, {0, 0, 1, 1}, {{r, 0}, {r, h}}, {1, 1}}); }

/// Cone from radius r at z = 0 to its apex at z = h (the apex is a collapsed side).
inline BSplineSurface cone(double r, double h) { return revolve({1, {0, 0, 1, 1}, {{r, 0}, {0, h}}, {1, 1}}); }

}  // namespace sv::test
