#include "render/renderer.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "shadowvol/bernstein_roots.h"
#include "shadowvol/knots.h"

namespace sv::render {

namespace {

/// Initial grid cells per Bézier span of a face, per direction.
constexpr int kStartCellsPerSpan = 4;
/// Trimmed faces: cells at most this many pixels across, so that the trim (decided per cell)
/// is drawn to about a pixel.
constexpr double kTrimCellPixels = 1.5;
/// Near plane distance relative to the model's diagonal.
constexpr double kNearRel = 1e-4;
/// Newton on ray–surface intersections: iterations, parameter step (relative to the domain)
/// and residual (relative to the distance along the ray) that count as settled.
constexpr int kRayNewton = 12;
constexpr double kRayNewtonStepRel = 1e-13;
constexpr double kRayNewtonResidualRel = 1e-9;
/// Exact ray / shadow-surface crossings: the rounding bound of the composed polynomial (ulps
/// of its largest term) and the root tolerance (relative to a segment's parameter range).
constexpr double kCrossingRoundingUlps = 64;
constexpr double kCrossingRootTolRel = 1e-12;
/// Surfaces whose pole box comes this close to the eye (in units of the near distance along
/// the widest pixel ray) are checked for crossings between the eye and the near plane.
constexpr double kNearSlack = 1.01;
/// Stretches of a shadow surface's rulings culled one by one.
constexpr int kCullChunks = 16;
/// Shadow-map depth bias, in texels of the map (the usual constant bias).
constexpr double kMapBiasTexels = 1.5;
/// A pixel behind both its neighbours by more than this (relative to depth) is a crack.
constexpr double kCrackDepthRel = 1e-3;
/// Display gamma of the PNG output.
constexpr double kGamma = 2.2;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// A vertex after projection: screen x, y, view depth z, and its attributes.
struct SV {
  glm::dvec3 s;  // x, y (pixels), z (depth along forward)
  glm::dvec3 p, n;
  glm::dvec2 uv;
};

/// Clip a triangle against the near plane z > near (view depth) — the part behind the eye is
/// cut off, so rulings that pass the eye still rasterise their visible part.
std::vector<std::array<SV, 3>> clipNear(const View& v, const Mesh& mesh, const std::array<int, 3>& tri) {
  std::vector<SV> poly;
  auto depth = [&](const glm::dvec3& p) { return glm::dot(p - v.eye, v.forward); };
  for (int k = 0; k < 3; ++k) {
    const int a = tri[k], b = tri[(k + 1) % 3];
    const glm::dvec3 &Pa = mesh.pos[a], &Pb = mesh.pos[b];
    const double dk = depth(Pa) - v.nearDist, dm = depth(Pb) - v.nearDist;
    if (dk > 0) poly.push_back({v.project(Pa), Pa, mesh.nrm[a], mesh.uv[a]});
    if ((dk > 0) != (dm > 0)) {
      const double t = dk / (dk - dm);
      const glm::dvec3 p = Pa + t * (Pb - Pa), n = mesh.nrm[a] + t * (mesh.nrm[b] - mesh.nrm[a]);
      poly.push_back({v.project(p), p, n, mesh.uv[a] + t * (mesh.uv[b] - mesh.uv[a])});
    }
  }
  std::vector<std::array<SV, 3>> out;
  for (size_t k = 1; k + 1 < poly.size(); ++k) out.push_back({poly[0], poly[k], poly[k + 1]});
  return out;
}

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

/// The weight w(t) of a homogeneous curve (de Boor on the weights alone).
double homogeneousWeight(const Curve3& c, double t) {
  Curve1 w;
  w.degree = c.degree;
  w.knots = c.knots;
  for (const auto& P : c.poles) w.poles.push_back(glm::dvec2(P.w, 1.0));
  return w.eval(t).x;
}

/// The point where the ray o + w·d meets s near (u, v): Newton on S(u, v) − o − w·d = 0 in
/// (u, v, w), started from the tessellation's (u, v) and w. False when it does not settle
/// (kept at the tessellation's point) or leaves the domain.
bool rayOnSurface(const BSplineSurface& s, const glm::dvec3& o, const glm::dvec3& d, glm::dvec2& uv, double& w, glm::dvec3& p,
                  glm::dvec3& n) {
  SurfaceDerivs D = s.derivs(uv.x, uv.y);
  w = glm::dot(D.S - o, d);
  const double scale = std::max({std::abs(s.u1() - s.u0()), std::abs(s.v1() - s.v0())});
  for (int it = 0; it < kRayNewton; ++it) {
    const glm::dvec3 r = D.S - o - w * d;
    // Solve [Su Sv −d]·(du, dv, dw) = −r by Cramer's rule.
    const glm::dvec3 a = D.Su, b = D.Sv, c = -d;
    const double det = glm::dot(a, glm::cross(b, c));
    if (!(std::abs(det) > 0)) return false;
    const double du = -glm::dot(r, glm::cross(b, c)) / det;
    const double dv = -glm::dot(a, glm::cross(r, c)) / det;
    const double dw = -glm::dot(a, glm::cross(b, r)) / det;
    uv += glm::dvec2(du, dv);
    w += dw;
    if (uv.x < s.u0() || uv.x > s.u1() || uv.y < s.v0() || uv.y > s.v1()) return false;
    D = s.derivs(uv.x, uv.y);
    if (std::abs(du) + std::abs(dv) <= kRayNewtonStepRel * scale) {
      p = D.S;
      const glm::dvec3 nn = glm::cross(D.Su, D.Sv);
      const double l = glm::length(nn);
      n = l > 0 ? nn / l : nn;
      return glm::length(D.S - o - w * d) <= kRayNewtonResidualRel * (1 + std::abs(w));
    }
  }
  return false;
}

/// The two rows of poles of a ruled shadow surface (degree 1 in v) as Bézier segments: the
/// contour A(t) and the far ends B(t), homogeneous.
struct RuledRows {
  std::vector<Curve3> a, b;
};

RuledRows ruledRows(const BSplineSurface& s) {
  Curve3 A, B;
  A.degree = B.degree = s.degreeU;
  A.knots = B.knots = s.knotsU;
  A.rational = B.rational = true;
  for (int i = 0; i < s.nu; ++i) {
    A.poles.push_back(s.hpole(i, 0));
    B.poles.push_back(s.hpole(i, s.nv - 1));
  }
  return {bezierSegments(A), bezierSegments(B)};
}

/// Σ (facing) over the exact crossings, at depths in (zmin, zmax), of the ray eye + w·d with the
/// ruled surface: the ray meets the ruling through a(t) and b(t) iff
/// (A − o·A_w)·((B − o·B_w) × d) = 0, a polynomial of degree 2p per Bézier segment whose roots
/// the Bernstein isolator finds; the crossing must lie within the ruling (s ∈ [0, 1]).
/// Facing +1 where the surface's normal (pointing out of the shadow) faces the eye.
int exactCrossings(const RuledRows& rows, const BSplineSurface& surf, const View& view, const glm::dvec3& d, double zmax,
                   double zmin) {
  const glm::dvec3 o = view.eye;
  int sum = 0;
  double last = -INFINITY;
  for (size_t g = 0; g < rows.a.size(); ++g) {
    const Curve3& A = rows.a[g];
    const Curve3& B = rows.b[g];
    const int q = A.degree;
    std::vector<double> X[3], Y[3];
    double mag = 0;
    for (int c = 0; c < 3; ++c) {
      X[c].resize(q + 1);
      Y[c].resize(q + 1);
    }
    for (int k = 0; k <= q; ++k) {
      const glm::dvec3 x = glm::dvec3(A.poles[k]) - o * A.poles[k].w;
      const glm::dvec3 y = glm::cross(glm::dvec3(B.poles[k]) - o * B.poles[k].w, d);
      for (int c = 0; c < 3; ++c) {
        X[c][k] = x[c];
        Y[c][k] = y[c];
      }
      mag = std::max(mag, glm::length(x) * glm::length(y));
    }
    Bernstein1 f;
    f.c.assign(2 * q + 1, 0.0);
    for (int c = 0; c < 3; ++c) {
      const std::vector<double> pc = bernsteinProduct(X[c], Y[c]);
      for (size_t k = 0; k < pc.size(); ++k) f.c[k] += pc[k];
    }
    f.err.assign(f.c.size(), kCrossingRoundingUlps * std::numeric_limits<double>::epsilon() * mag);
    f.a = A.firstParam();
    f.b = A.lastParam();
    for (const double t : signChangeRoots(f, kCrossingRootTolRel)) {
      if (t - last <= kCrossingRootTolRel * (f.b - f.a)) continue;  // a root at a segment joint
      last = t;
      const glm::dvec3 a = A.eval(t), b = B.eval(t), e = b - a;
      // o + w·d = a + s·e in the least-squares sense.
      const double dd = glm::dot(d, d), de = glm::dot(d, e), ee = glm::dot(e, e);
      const double det = dd * ee - de * de;
      if (!(det > 0)) continue;
      const double r1 = glm::dot(d, a - o), r2 = -glm::dot(e, a - o);
      const double w = (r1 * ee + r2 * de) / det, sl = (dd * r2 + de * r1) / det;
      if (sl < 0 || sl > 1 || w <= 0) continue;
      if (w * glm::dot(d, view.forward) >= zmax || w * glm::dot(d, view.forward) <= zmin) continue;
      // The surface parameter v of the affine fraction sl along the ruling (weights α, β).
      const double alpha = homogeneousWeight(A, t), beta = homogeneousWeight(B, t);
      const double v = sl * alpha / (sl * alpha + (1 - sl) * beta);
      const glm::dvec3 n = surf.normal(t, v);
      sum += glm::dot(n, -d) > 0 ? 1 : -1;
    }
  }
  return sum;
}

/// The shadow-map baseline: the model's triangles rasterised from the light into a depth map
/// (orthographic along V for a directional light; a perspective view from l toward the model for
/// a point light), each visible point shadowed when it lies behind the map's depth by more than
/// a bias of kMapBiasTexels texels, or when it faces away from the light (the mask convention of
/// the shadow volumes).
void shadowMapPass(const std::vector<Mesh>& meshes, const Box& box, const Light& light, int n, const std::vector<int>& faceAt,
                   const std::vector<glm::dvec3>& posAt, const std::vector<glm::dvec3>& nrmAt, int li,
                   const glm::dvec3& eye, std::vector<std::uint8_t>& mask) {
  const double diag = std::max(box.diagonal(), 1e-300);
  const bool point = light.kind == Light::Kind::Point;
  View lv;
  glm::dvec3 fwd, right, up, origin;
  double scale = 1, texel = 1;
  if (point) {
    Camera c;
    c.eye = light.v;
    c.target = box.center();
    c.up = std::abs(glm::normalize(c.target - c.eye).z) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
    const double dist = glm::length(c.target - c.eye);
    c.fovDeg = std::min(170.0, 2 * std::atan(0.5 * diag / std::max(dist - 0.5 * diag, 1e-9 * diag)) * 180 / M_PI);
    c.width = c.height = n;
    lv = makeView(c, 1e-6 * diag);
    texel = 2 * std::tan(c.fovDeg * M_PI / 360) * dist / n;
  } else {
    fwd = glm::normalize(light.v);
    right = glm::normalize(glm::cross(fwd, std::abs(fwd.z) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1)));
    up = glm::cross(right, fwd);
    origin = box.center();
    scale = n / diag;  // the box's bounding sphere fills the map
    texel = diag / n;
  }
  auto toMap = [&](const glm::dvec3& p) {
    if (point) return lv.project(p);
    const glm::dvec3 d = p - origin;
    return glm::dvec3(0.5 * n + scale * glm::dot(d, right), 0.5 * n - scale * glm::dot(d, up), glm::dot(d, fwd) + diag);
  };
  std::vector<double> depth(static_cast<size_t>(n) * n, std::numeric_limits<double>::infinity());
  for (const Mesh& m : meshes)
    for (const auto& t : m.tri) {
      std::array<SV, 3> st;
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        st[k].s = toMap(m.pos[t[k]]);
        ok = ok && st[k].s.z > 0;
      }
      if (!ok) continue;
      scanTriangle(st, n, n, [&](int i, int j, double z, const glm::dvec3&) {
        double& d = depth[static_cast<size_t>(j) * n + i];
        d = std::min(d, z);
      });
    }
  const double bias = kMapBiasTexels * texel;
  for (size_t k = 0; k < faceAt.size(); ++k) {
    if (faceAt[k] < 0) continue;
    const glm::dvec3 p = posAt[k];
    const glm::dvec3 toLight = point ? glm::normalize(light.v - p) : -glm::normalize(light.v);
    // Two-sided, as shaded: the side of the face the eye sees.
    const glm::dvec3 nv = glm::dot(nrmAt[k], eye - p) < 0 ? -nrmAt[k] : nrmAt[k];
    bool shadowed = glm::dot(nv, toLight) <= 0;
    const glm::dvec3 q = toMap(p);
    const int i = static_cast<int>(std::floor(q.x)), j = static_cast<int>(std::floor(q.y));
    if (!shadowed && i >= 0 && j >= 0 && i < n && j < n) shadowed = q.z > depth[static_cast<size_t>(j) * n + i] + bias;
    if (shadowed) mask[k] |= static_cast<std::uint8_t>(1u << std::min(li, 7));
  }
}

/// Number of triangles of the mesh the segment from o along d (length len) crosses.
int crossings(const std::vector<Mesh>& meshes, const glm::dvec3& o, const glm::dvec3& d, double len) {
  int n = 0;
  for (const Mesh& m : meshes)
    for (const auto& t : m.tri) {
      // Möller–Trumbore.
      const glm::dvec3 e1 = m.pos[t[1]] - m.pos[t[0]], e2 = m.pos[t[2]] - m.pos[t[0]];
      const glm::dvec3 pv = glm::cross(d, e2);
      const double det = glm::dot(e1, pv);
      if (std::abs(det) < 1e-300) continue;
      const glm::dvec3 tv = o - m.pos[t[0]];
      const double u = glm::dot(tv, pv) / det;
      if (u < 0 || u > 1) continue;
      const glm::dvec3 qv = glm::cross(tv, e1);
      const double v = glm::dot(d, qv) / det;
      if (v < 0 || u + v > 1) continue;
      const double s = glm::dot(e2, qv) / det;
      if (s > 0 && s < len) ++n;
    }
  return n;
}

}  // namespace

glm::dvec3 View::project(const glm::dvec3& p) const {
  const glm::dvec3 d = p - eye;
  const double z = glm::dot(d, forward);
  return {0.5 * width + focal * glm::dot(d, right) / z, 0.5 * height - focal * glm::dot(d, up) / z, z};
}

glm::dvec3 View::ray(int i, int j) const {
  return glm::normalize(forward + ((i + 0.5 - 0.5 * width) / focal) * right - ((j + 0.5 - 0.5 * height) / focal) * up);
}

View makeView(const Camera& c, double nearDist) {
  View v;
  v.eye = c.eye;
  v.forward = glm::normalize(c.target - c.eye);
  v.right = glm::normalize(glm::cross(v.forward, c.up));
  v.up = glm::cross(v.right, v.forward);
  v.width = c.width;
  v.height = c.height;
  v.focal = 0.5 * c.height / std::tan(0.5 * c.fovDeg * M_PI / 180);
  v.nearDist = nearDist;
  // The widest pixel ray (a corner) makes this cosine with the viewing direction.
  v.minCos = glm::dot(v.ray(0, 0), v.forward);
  return v;
}

Camera frameBox(const Box& box, int width, int height, double fovDeg) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fovDeg = fovDeg;
  c.target = box.center();
  const double r = 0.5 * std::max(box.diagonal(), 1e-300);
  // The bounding sphere fits the narrower of the two fields of view.
  const double half = 0.5 * fovDeg * M_PI / 180;
  const double halfH = std::atan(std::tan(half) * width / height);
  const double dist = r / std::sin(std::min(half, halfH)) * 1.05;
  c.eye = c.target + dist * glm::normalize(glm::dvec3(0.55, -0.75, 0.45));
  c.up = {0, 0, 1};
  return c;
}

Mesh tessellate(const BSplineSurface& s, const TrimRegion* trim, bool reversed, const View& view, double tolPixels, int maxCells,
                double vFraction, double vStart) {
  const double v1 = s.v0() + vFraction * (s.v1() - s.v0()), vBegin = s.v0() + vStart * (s.v1() - s.v0());
  int nu = std::max(2, kStartCellsPerSpan * static_cast<int>(distinctKnots(s.knotsU).size() - 1));
  int nv = std::max(2, kStartCellsPerSpan * static_cast<int>(distinctKnots(s.knotsV).size() - 1));
  const bool trimmed = trim && !trim->wholeDomain();
  std::vector<glm::dvec3> P, S;
  auto uAt = [&](int i) { return s.u0() + (s.u1() - s.u0()) * i / nu; };
  auto vAt = [&](int j) { return vBegin + (v1 - vBegin) * j / nv; };
  for (;;) {
    P.assign(static_cast<size_t>(nu + 1) * (nv + 1), glm::dvec3(0));
    S.assign(P.size(), glm::dvec3(0));
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j) {
        P[i * (nv + 1) + j] = s.eval(uAt(i), vAt(j));
        S[i * (nv + 1) + j] = view.project(P[i * (nv + 1) + j]);
      }
    // Chord deviation in screen space at edge midpoints, per direction.
    bool refineU = false, refineV = false;
    auto visible = [&](const glm::dvec3& a) { return a.z > view.nearDist; };
    for (int i = 0; i <= nu && !(refineU && refineV); ++i)
      for (int j = 0; j <= nv; ++j) {
        const glm::dvec3& a = S[i * (nv + 1) + j];
        if (i < nu && !refineU) {
          const glm::dvec3& b = S[(i + 1) * (nv + 1) + j];
          if (visible(a) && visible(b)) {
            const glm::dvec3 m = view.project(s.eval(0.5 * (uAt(i) + uAt(i + 1)), vAt(j)));
            const double dev = glm::length(glm::dvec2(m) - 0.5 * (glm::dvec2(a) + glm::dvec2(b)));
            const double size = glm::length(glm::dvec2(b) - glm::dvec2(a));
            refineU = dev > tolPixels || (trimmed && size > kTrimCellPixels);
          }
        }
        if (j < nv && !refineV) {
          const glm::dvec3& b = S[i * (nv + 1) + j + 1];
          if (visible(a) && visible(b)) {
            const glm::dvec3 m = view.project(s.eval(uAt(i), 0.5 * (vAt(j) + vAt(j + 1))));
            const double dev = glm::length(glm::dvec2(m) - 0.5 * (glm::dvec2(a) + glm::dvec2(b)));
            const double size = glm::length(glm::dvec2(b) - glm::dvec2(a));
            refineV = dev > tolPixels || (trimmed && size > kTrimCellPixels);
          }
        }
      }
    refineU = refineU && 2 * nu <= maxCells;
    refineV = refineV && 2 * nv <= maxCells;
    if (!refineU && !refineV) break;
    if (refineU) nu *= 2;
    if (refineV) nv *= 2;
  }
  Mesh m;
  m.pos = P;
  m.nrm.resize(P.size());
  m.uv.resize(P.size());
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) m.uv[i * (nv + 1) + j] = {uAt(i), vAt(j)};
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) {
      const glm::dvec3 n = s.normal(uAt(i), vAt(j));
      const double l = glm::length(n);
      m.nrm[i * (nv + 1) + j] = l > 0 ? (reversed ? -n : n) / l : glm::dvec3(0);
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      if (trimmed && !trim->inside({0.5 * (uAt(i) + uAt(i + 1)), 0.5 * (vAt(j) + vAt(j + 1))})) continue;
      const int a = i * (nv + 1) + j, b = a + nv + 1;
      m.tri.push_back({a, b, b + 1});
      m.tri.push_back({a, b + 1, a + 1});
    }
  return m;
}

Image renderScene(const Model& model, const std::vector<SceneLight>& lights, const Camera& camera, const RenderOptions& opt,
                  RenderStats* statsOut) {
  RenderStats stats;
  const double diag = std::max(model.box.diagonal(), 1e-300);
  const View view = makeView(camera, kNearRel * diag);
  const int W = camera.width, H = camera.height;
  const size_t npix = static_cast<size_t>(W) * H;
  std::vector<double> zbuf(npix, std::numeric_limits<double>::infinity());
  std::vector<int> faceAt(npix, -1);
  std::vector<glm::dvec3> posAt(npix), nrmAt(npix);
  std::vector<glm::dvec2> uvAt(npix);

  // Model faces: tessellated for this view, rasterised into the Z-buffer.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Mesh> meshes;
  for (const Face& f : model.faces) {
    const TrimRegion trim(f, model);
    meshes.push_back(tessellate(f.surface, &trim, f.reversed, view, opt.tolPixels));
  }
  stats.tessellateMs = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  for (size_t fi = 0; fi < meshes.size(); ++fi) {
    const Mesh& m = meshes[fi];
    stats.modelTriangles += static_cast<long>(m.tri.size());
    if (!m.tri.empty()) ++stats.facesDrawn;
    for (const auto& t : m.tri)
      for (const auto& st : clipNear(view, m, t))
        scanTriangle(st, W, H, [&](int i, int j, double z, const glm::dvec3& w) {
          const size_t k = static_cast<size_t>(j) * W + i;
          if (z >= zbuf[k]) return;
          zbuf[k] = z;
          faceAt[k] = static_cast<int>(fi);
          posAt[k] = w.x * st[0].p + w.y * st[1].p + w.z * st[2].p;
          nrmAt[k] = w.x * st[0].n + w.y * st[1].n + w.z * st[2].n;
          uvAt[k] = w.x * st[0].uv + w.y * st[1].uv + w.z * st[2].uv;
        });
  }
  // Cracks: faces are tessellated one by one, so along an edge shared by two faces their
  // polygons differ by up to the tolerance, and a pixel centre can fall between them. Such a
  // pixel sees past both (or nothing) while its two neighbours across it show the two faces (or
  // one): it takes the nearer neighbour's point. Only faces that share an edge qualify, so a
  // real one-pixel gap between separate parts stays open.
  {
    std::vector<std::vector<int>> adjacent(model.faces.size());
    for (const Edge& e : model.edges)
      for (int a : e.coedges)
        for (int b : e.coedges) adjacent[model.coedges[a].face].push_back(model.coedges[b].face);
    auto joined = [&](int fa, int fb) {
      return fa == fb || std::find(adjacent[fa].begin(), adjacent[fa].end(), fb) != adjacent[fa].end();
    };
    const std::vector<double> z0 = zbuf;
    const std::vector<int> f0 = faceAt;
    for (int j = 1; j + 1 < H; ++j)
      for (int i = 1; i + 1 < W; ++i) {
        const size_t k = static_cast<size_t>(j) * W + i;
        for (const auto& [a, b] : {std::pair<size_t, size_t>{k - 1, k + 1}, {k - W, k + W}}) {
          if (f0[a] < 0 || f0[b] < 0 || !joined(f0[a], f0[b])) continue;
          const double znear = std::min(z0[a], z0[b]), zfar = std::max(z0[a], z0[b]);
          if (f0[k] >= 0 && (f0[k] == f0[a] || f0[k] == f0[b] || z0[k] <= zfar * (1 + kCrackDepthRel))) continue;
          const size_t from = z0[a] == znear ? a : b;
          zbuf[k] = z0[from];
          faceAt[k] = f0[from];
          posAt[k] = posAt[from];
          nrmAt[k] = nrmAt[from];
          uvAt[k] = uvAt[from];
          ++stats.cracksFilled;
          break;
        }
      }
  }
  // Visible points onto the true surfaces: the ray through each pixel's centre meets the face
  // where Newton from the tessellation's (u, v) settles.
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      if (faceAt[k] < 0) continue;
      const Face& f = model.faces[faceAt[k]];
      glm::dvec2 uv = uvAt[k];
      double w;
      glm::dvec3 p, n;
      if (rayOnSurface(f.surface, view.eye, view.ray(i, j), uv, w, p, n)) {
        zbuf[k] = w * glm::dot(view.ray(i, j), view.forward);
        posAt[k] = p;
        nrmAt[k] = f.reversed ? -n : n;
        ++stats.pixelsRefined;
      }
    }
  stats.rasterMs = msSince(t0);

  // Shadows: per light, the occlusion count of every visible point (section 5).
  t0 = std::chrono::steady_clock::now();
  Image img;
  img.width = W;
  img.height = H;
  img.shadowMask.assign(npix, 0);
  img.covered.assign(npix, 0);
  for (size_t k = 0; k < npix; ++k) img.covered[k] = faceAt[k] >= 0;
  const double bias = opt.depthBiasRel * diag, band = opt.refineBandRel * diag;
  // The rectangle of the visible pixels (pixel edges), and the farthest visible depth.
  glm::dvec2 coveredLo(W, H), coveredHi(0, 0);
  double zVisibleMax = 0;
  for (size_t k = 0; k < npix; ++k)
    if (faceAt[k] >= 0) zVisibleMax = std::max(zVisibleMax, zbuf[k] + band);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (faceAt[static_cast<size_t>(j) * W + i] >= 0) {
        coveredLo = glm::min(coveredLo, glm::dvec2(i, j));
        coveredHi = glm::max(coveredHi, glm::dvec2(i + 1, j + 1));
      }
  for (size_t li = 0; li < lights.size() && opt.shadows && opt.shadowMapSize > 0; ++li)
    shadowMapPass(meshes, model.box, lights[li].light, opt.shadowMapSize, faceAt, posAt, nrmAt, static_cast<int>(li), view.eye,
                  img.shadowMask);
  for (size_t li = 0; li < lights.size() && opt.shadows && opt.shadowMapSize <= 0; ++li) {
    const Light& L = lights[li].light;
    // The eye's own count: sheets between it and the light.
    glm::dvec3 toLight;
    double len;
    if (L.kind == Light::Kind::Directional) {
      toLight = -glm::normalize(L.v);
      len = std::numeric_limits<double>::infinity();
    } else {
      toLight = L.v - view.eye;
      len = glm::length(toLight);
      toLight /= len;
    }
    const int eyeCount = crossings(meshes, view.eye, toLight, len);
    stats.eyeCounts.push_back(eyeCount);
    // Every shadow surface adds its counts into a worker's own buffer; the buffers are summed
    // afterwards (integers: the result does not depend on the thread count or order).
    struct Worker {
      std::vector<int> count, fragCount, fragSum;
      std::vector<std::uint8_t> nearVisible;
      std::vector<size_t> touchedPixels;
      RenderStats stats;
      int drawn = 0;
    };
    auto processSurface = [&](const ShadowSurface& ss, Worker& w) {
      ++w.stats.shadowSurfaces;
      const Box pb = ss.surface.poleBox();
      const bool nearEye = glm::length(glm::clamp(view.eye, pb.lo, pb.hi) - view.eye) <= kNearSlack * view.nearDist / view.minCos;
      // Culling, per stretch of the rulings (chunks in v, whose pole boxes are the rows lerped):
      // a stretch behind the eye, beyond every visible point, or wholly beside the rectangle of
      // the visible pixels can change no visible point's count. The kept stretches' hull in v
      // is drawn (one piece, so its tessellation has no seam of its own).
      double keepLo = 1, keepHi = 0;
      for (int c = 0; c < kCullChunks; ++c) {
        const double va = static_cast<double>(c) / kCullChunks, vb = static_cast<double>(c + 1) / kCullChunks;
        Box cb;
        for (int i = 0; i < ss.surface.nu; ++i)
          for (double a : {va, vb}) {
            const glm::dvec4 P = (1 - a) * ss.surface.hpole(i, 0) + a * ss.surface.hpole(i, ss.surface.nv - 1);
            cb.add(glm::dvec3(P) / P.w);
          }
        bool allBehind = true, allBeyond = true, allLeft = true, allRight = true, allAbove = true, allBelow = true;
        for (int k = 0; k < 8; ++k) {
          const glm::dvec3 q((k & 1) ? cb.hi.x : cb.lo.x, (k & 2) ? cb.hi.y : cb.lo.y, (k & 4) ? cb.hi.z : cb.lo.z);
          const glm::dvec3 sp = view.project(q);
          allBeyond = allBeyond && sp.z > zVisibleMax;
          if (sp.z > view.nearDist) {
            allBehind = false;
            allLeft = allLeft && sp.x < coveredLo.x;
            allRight = allRight && sp.x > coveredHi.x;
            allAbove = allAbove && sp.y < coveredLo.y;
            allBelow = allBelow && sp.y > coveredHi.y;
          } else {
            allLeft = allRight = allAbove = allBelow = false;
          }
        }
        if (allBehind || allBeyond || allLeft || allRight || allAbove || allBelow) continue;
        keepLo = std::min(keepLo, va);
        keepHi = std::max(keepHi, vb);
      }
      if (!nearEye && !(keepHi > keepLo)) {
        ++w.stats.shadowSurfacesCulled;
        return;
      }
      ++w.drawn;
      const Mesh m = keepHi > keepLo ? tessellate(ss.surface, nullptr, false, view, opt.tolPixels, 512, keepHi, keepLo) : Mesh{};
      w.stats.shadowTriangles += static_cast<long>(m.tri.size());
      // Rasterised fragments decide the count where they are unambiguous: one fragment of this
      // surface at the pixel, well in front of the visible point. Elsewhere (the surface folds
      // in the view, or it passes near the visible point) its exact crossings with the pixel's
      // ray decide (exactCrossings).
      const RuledRows rows = ruledRows(ss.surface);
      // The near plane cuts the surface: the part between the eye and the near plane is no
      // fragment, so its exact crossings there start the pixels' counts (the count of each
      // pixel's near-plane point, not the eye's).
      if (nearEye) {
        ++w.stats.nearPlaneCuts;
        for (size_t k = 0; k < npix; ++k) {
          if (faceAt[k] < 0) continue;
          const int i = static_cast<int>(k % W), j = static_cast<int>(k / W);
          const int add = ss.occlusion * exactCrossings(rows, ss.surface, view, view.ray(i, j),
                                                        std::min(view.nearDist, zbuf[k] - bias), 0.0);
          w.count[k] += add;
        }
      }
      for (const auto& t : m.tri)
        for (const auto& st : clipNear(view, m, t)) {
          // Facing of the triangle (its normal points out of the shadow): towards the eye means
          // the eye ray enters the shadow here.
          const glm::dvec3 n = st[0].n + st[1].n + st[2].n;
          const glm::dvec3 c = (st[0].p + st[1].p + st[2].p) / 3.0;
          const int sign = glm::dot(n, view.eye - c) > 0 ? 1 : -1;
          scanTriangle(st, W, H, [&](int i, int j, double z, const glm::dvec3&) {
            const size_t k = static_cast<size_t>(j) * W + i;
            if (faceAt[k] < 0 || z >= zbuf[k] + band) return;
            if (w.fragCount[k]++ == 0) w.touchedPixels.push_back(k);
            if (z > zbuf[k] - band) w.nearVisible[k] = 1;
            w.fragSum[k] += sign * ss.occlusion;
          });
        }
      for (size_t k : w.touchedPixels) {
        int add = w.fragSum[k];
        if (w.fragCount[k] > 1 || w.nearVisible[k]) {
          const int i = static_cast<int>(k % W), j = static_cast<int>(k / W);
          add = ss.occlusion * exactCrossings(rows, ss.surface, view, view.ray(i, j), zbuf[k] - bias, view.nearDist);
          ++w.stats.fragmentsRefined;
        }
        w.count[k] += add;
        w.fragCount[k] = 0;
        w.fragSum[k] = 0;
        w.nearVisible[k] = 0;
      }
      w.touchedPixels.clear();
    };
    const int nThreads = std::max(1, std::min<int>(opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency()),
                                                    static_cast<int>(lights[li].shadows.size())));
    std::vector<Worker> workers(nThreads);
    for (Worker& w : workers) {
      w.count.assign(npix, 0);
      w.fragCount.assign(npix, 0);
      w.fragSum.assign(npix, 0);
      w.nearVisible.assign(npix, 0);
    }
    std::atomic<size_t> next{0};
    auto work = [&](Worker& w) {
      for (size_t k; (k = next.fetch_add(1)) < lights[li].shadows.size();) processSurface(lights[li].shadows[k], w);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < nThreads; ++t) pool.emplace_back(work, std::ref(workers[t]));
    work(workers[0]);
    for (auto& th : pool) th.join();
    std::vector<int> count(npix, eyeCount);
    int drawn = 0;
    for (const Worker& w : workers) {
      for (size_t k = 0; k < npix; ++k) count[k] += w.count[k];
      drawn += w.drawn;
      stats.shadowSurfaces += w.stats.shadowSurfaces;
      stats.shadowSurfacesCulled += w.stats.shadowSurfacesCulled;
      stats.shadowTriangles += w.stats.shadowTriangles;
      stats.fragmentsRefined += w.stats.fragmentsRefined;
      stats.nearPlaneCuts += w.stats.nearPlaneCuts;
    }
    if (drawn == 0) ++stats.lightsSkipped;  // every visible point keeps the eye's count
    for (size_t k = 0; k < npix; ++k)
      if (faceAt[k] >= 0 && count[k] > 0) img.shadowMask[k] |= static_cast<std::uint8_t>(1u << std::min<size_t>(li, 7));
  }
  stats.shadowMs = msSince(t0);

  // Shading: ambient + Lambert + Blinn-Phong, two-sided, lights left out where occluded.
  t0 = std::chrono::steady_clock::now();
  img.rgb.assign(npix * 3, 0);
  for (size_t k = 0; k < npix; ++k) {
    glm::dvec3 col = opt.background;
    if (faceAt[k] >= 0) {
      const Face& f = model.faces[faceAt[k]];
      const glm::dvec3 base = f.color ? glm::dvec3((*f.color)[0], (*f.color)[1], (*f.color)[2]) : opt.defaultColour;
      const glm::dvec3 p = posAt[k];
      glm::dvec3 n = nrmAt[k];
      const glm::dvec3 toEye = glm::normalize(view.eye - p);
      if (glm::length(n) == 0) n = toEye;
      n = glm::normalize(n);
      if (glm::dot(n, toEye) < 0) n = -n;
      col = base * opt.ambient;
      for (size_t li = 0; li < lights.size(); ++li) {
        if (li < 8 && (img.shadowMask[k] >> li) & 1u) continue;
        const Light& L = lights[li].light;
        const glm::dvec3 l = L.kind == Light::Kind::Directional ? -glm::normalize(L.v) : glm::normalize(L.v - p);
        const double nl = glm::dot(n, l);
        if (nl <= 0) continue;
        const glm::dvec3 h = glm::normalize(l + toEye);
        col += lights[li].colour * (base * (opt.diffuse * nl) + glm::dvec3(opt.specular * std::pow(std::max(0.0, glm::dot(n, h)), opt.shininess)));
      }
    }
    // Linear radiance to 8-bit sRGB-like output (gamma 2.2).
    for (int c = 0; c < 3; ++c)
      img.rgb[3 * k + c] = static_cast<std::uint8_t>(std::lround(255 * std::pow(std::clamp(col[c], 0.0, 1.0), 1 / kGamma)));
  }
  stats.shadeMs = msSince(t0);
  if (statsOut) *statsOut = stats;
  return img;
}

std::string writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) return "cannot create '" + tmp + "'";
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::remove(tmp.c_str());
    return "libpng failed to write the image";
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int j = 0; j < height; ++j) png_write_row(png, const_cast<png_bytep>(&rgb[static_cast<size_t>(j) * width * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0) {
    std::remove(tmp.c_str());
    return "cannot write '" + tmp + "'";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return "cannot rename the temporary file: " + ec.message();
  }
  return {};
}

}  // namespace sv::render
