#include "render/renderer.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "occlusion_counts.h"
#include "render_tolerances.h"
#include "scan_convert.h"
#include "shadowvol/knots.h"
#include "shadowvol/ray_caster.h"

namespace sv::render {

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

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The point where the ray o + w·d meets s near (u, v): Newton on S(u, v) − o − w·d = 0 in
/// (u, v, w), started from the tessellation's (u, v) and w. False when it does not settle
/// (kept at the tessellation's point) or leaves the domain.
bool rayOnSurface(const BSplineSurface& s, const glm::dvec3& o, const glm::dvec3& d, glm::dvec2& uv, double& w, glm::dvec3& p,
                  glm::dvec3& n) {
  SurfaceDerivs D = s.derivs(uv.x, uv.y);
  w = glm::dot(D.S - o, d);
  const double scale = std::max({std::abs(s.u1() - s.u0()), std::abs(s.v1() - s.v0())});
  for (int it = 0; it < tol::kRayNewton; ++it) {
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
    if (std::abs(du) + std::abs(dv) <= tol::kRayNewtonStepRel * scale) {
      p = D.S;
      const glm::dvec3 nn = glm::cross(D.Su, D.Sv);
      const double l = glm::length(nn);
      n = l > 0 ? nn / l : nn;
      return glm::length(D.S - o - w * d) <= tol::kRayNewtonResidualRel * (1 + std::abs(w));
    }
  }
  return false;
}

/// The shadow-map baseline: the model's triangles rasterised from the light into a depth map
/// (orthographic along V for a directional light; a perspective view from l toward the model for
/// a point light), each visible point shadowed when it lies behind the map's depth by more than
/// a bias of tol::kMapBiasTexels texels, or when it faces away from the light (the mask convention of
/// the shadow volumes).
void shadowMapPass(const std::vector<Mesh>& meshes, const Box& box, const Light& light, int n, const VisibleSurface& vis,
                   const glm::dvec3& eye, std::vector<std::uint8_t>& occluded) {
  const std::vector<int>& faceAt = vis.face;
  const std::vector<glm::dvec3>&posAt = vis.pos, &nrmAt = vis.nrm;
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
  const double bias = tol::kMapBiasTexels * texel;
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
    occluded[k] = shadowed ? 1 : 0;
  }
}

/// The model's faces tessellated for this view (no global polygonal approximation).
std::vector<Mesh> tessellateFaces(const Model& model, const View& view, double tolPixels, const CancelToken* cancel) {
  std::vector<Mesh> meshes;
  for (const Face& f : model.faces) {
    if (stopRequested(cancel)) {  // the faces left untessellated are not drawn
      meshes.emplace_back();
      continue;
    }
    const TrimRegion trim(f, model);
    meshes.push_back(tessellate(f.surface, &trim, f.reversed, view, tolPixels));
  }
  return meshes;
}

/// The faces' triangles scan-converted into the Z-buffer: per pixel the nearest fragment's
/// depth, face, and interpolated position, normal and (u, v).
VisibleSurface rasterFaces(const std::vector<Mesh>& meshes, const View& view, RenderStats& stats) {
  const int W = view.width, H = view.height;
  const size_t npix = static_cast<size_t>(W) * H;
  VisibleSurface vis;
  vis.width = W;
  vis.height = H;
  vis.depth.assign(npix, std::numeric_limits<double>::infinity());
  vis.face.assign(npix, -1);
  vis.pos.resize(npix);
  vis.nrm.resize(npix);
  vis.uv.resize(npix);
  for (size_t fi = 0; fi < meshes.size(); ++fi) {
    const Mesh& m = meshes[fi];
    stats.modelTriangles += static_cast<long>(m.tri.size());
    if (!m.tri.empty()) ++stats.facesDrawn;
    for (const auto& t : m.tri)
      for (const auto& st : clipNear(view, m, t))
        scanTriangle(st, W, H, [&](int i, int j, double z, const glm::dvec3& w) {
          const size_t k = static_cast<size_t>(j) * W + i;
          if (z >= vis.depth[k]) return;
          vis.depth[k] = z;
          vis.face[k] = static_cast<int>(fi);
          vis.pos[k] = w.x * st[0].p + w.y * st[1].p + w.z * st[2].p;
          vis.nrm[k] = w.x * st[0].n + w.y * st[1].n + w.z * st[2].n;
          vis.uv[k] = w.x * st[0].uv + w.y * st[1].uv + w.z * st[2].uv;
        });
  }
  return vis;
}

/// Cracks: faces are tessellated one by one, so along an edge shared by two faces their
/// polygons differ by up to the tolerance, and a pixel centre can fall between them. Such a
/// pixel sees past both (or nothing) while its two neighbours across it show the two faces (or
/// one): it takes the nearer neighbour's point. Only faces that share an edge qualify, so a
/// real one-pixel gap between separate parts stays open.
void fillCracks(const Model& model, VisibleSurface& vis, RenderStats& stats) {
  const int W = vis.width, H = vis.height;
  std::vector<std::vector<int>> adjacent(model.faces.size());
  for (const Edge& e : model.edges)
    for (int a : e.coedges)
      for (int b : e.coedges) adjacent[model.coedges[a].face].push_back(model.coedges[b].face);
  auto joined = [&](int fa, int fb) {
    return fa == fb || std::find(adjacent[fa].begin(), adjacent[fa].end(), fb) != adjacent[fa].end();
  };
  const std::vector<double> z0 = vis.depth;
  const std::vector<int> f0 = vis.face;
  for (int j = 1; j + 1 < H; ++j)
    for (int i = 1; i + 1 < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      for (const auto& [a, b] : {std::pair<size_t, size_t>{k - 1, k + 1}, {k - W, k + W}}) {
        if (f0[a] < 0 || f0[b] < 0 || !joined(f0[a], f0[b])) continue;
        const double znear = std::min(z0[a], z0[b]), zfar = std::max(z0[a], z0[b]);
        if (f0[k] >= 0 && (f0[k] == f0[a] || f0[k] == f0[b] || z0[k] <= zfar * (1 + tol::kCrackDepthRel))) continue;
        const size_t from = z0[a] == znear ? a : b;
        vis.depth[k] = z0[from];
        vis.face[k] = f0[from];
        vis.pos[k] = vis.pos[from];
        vis.nrm[k] = vis.nrm[from];
        vis.uv[k] = vis.uv[from];
        ++stats.cracksFilled;
        break;
      }
    }
}

/// Visible points onto the true surfaces: the ray through each pixel's centre meets the face
/// where Newton from the tessellation's (u, v) settles.
void refineVisiblePoints(const Model& model, const View& view, VisibleSurface& vis, RenderStats& stats) {
  for (int j = 0; j < vis.height; ++j)
    for (int i = 0; i < vis.width; ++i) {
      const size_t k = static_cast<size_t>(j) * vis.width + i;
      if (vis.face[k] < 0) continue;
      const Face& f = model.faces[vis.face[k]];
      glm::dvec2 uv = vis.uv[k];
      double w;
      glm::dvec3 p, n;
      if (rayOnSurface(f.surface, view.eye, view.ray(i, j), uv, w, p, n)) {
        vis.depth[k] = w * glm::dot(view.ray(i, j), view.forward);
        vis.pos[k] = p;
        vis.nrm[k] = f.reversed ? -n : n;
        ++stats.pixelsRefined;
      }
    }
}

/// Per light, per pixel: 1 where the light is occluded at the visible point — from the shadow
/// volumes (section 5: the eye's count, then the shadow surfaces' counts; occlusion_counts.h),
/// or from a shadow map when RenderOptions::shadowMapSize > 0.
std::vector<std::vector<std::uint8_t>> shadowPass(const Model& model, const std::vector<Mesh>& meshes,
                                                  const std::vector<SceneLight>& lights, const View& view,
                                                  const VisibleSurface& vis, const RenderOptions& opt, RenderStats& stats) {
  const double diag = std::max(model.box.diagonal(), 1e-300);
  std::vector<std::vector<std::uint8_t>> occluded(lights.size(), std::vector<std::uint8_t>(vis.size(), 0));
  if (!opt.shadows) return occluded;
  if (opt.shadowMapSize > 0) {
    for (size_t li = 0; li < lights.size(); ++li)
      shadowMapPass(meshes, model.box, lights[li].light, opt.shadowMapSize, vis, view.eye, occluded[li]);
    return occluded;
  }
  const RayCaster caster(model);
  CountingOptions co;
  co.tolPixels = opt.tolPixels;
  co.bias = opt.depthBiasRel * diag;
  co.band = opt.refineBandRel * diag;
  co.threads = opt.threads;
  co.cancel = opt.cancel;
  for (size_t li = 0; li < lights.size() && !stopRequested(opt.cancel); ++li) {
    const int eyeCount = eyeOcclusionCount(caster, view.eye, lights[li].light, diag);
    stats.eyeCounts.push_back(eyeCount);
    const std::vector<int> count = occlusionCounts(lights[li].shadows, eyeCount, view, vis, co, stats);
    for (size_t k = 0; k < vis.size(); ++k) occluded[li][k] = vis.face[k] >= 0 && count[k] > 0;
  }
  return occluded;
}

/// Shading: ambient + Lambert + Blinn-Phong, two-sided, each light left out where occluded;
/// 8-bit RGB with display gamma.
std::vector<std::uint8_t> shade(const Model& model, const std::vector<SceneLight>& lights, const View& view,
                                const VisibleSurface& vis, const std::vector<std::vector<std::uint8_t>>& occluded,
                                const RenderOptions& opt) {
  std::vector<std::uint8_t> rgb(vis.size() * 3, 0);
  for (size_t k = 0; k < vis.size(); ++k) {
    glm::dvec3 col = opt.background;
    if (vis.face[k] >= 0) {
      const Face& f = model.faces[vis.face[k]];
      const glm::dvec3 base = f.color ? glm::dvec3((*f.color)[0], (*f.color)[1], (*f.color)[2]) : opt.defaultColour;
      const glm::dvec3 p = vis.pos[k];
      glm::dvec3 n = vis.nrm[k];
      const glm::dvec3 toEye = glm::normalize(view.eye - p);
      if (glm::length(n) == 0) n = toEye;
      n = glm::normalize(n);
      if (glm::dot(n, toEye) < 0) n = -n;
      col = base * opt.ambient;
      for (size_t li = 0; li < lights.size(); ++li) {
        if (occluded[li][k]) continue;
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
      rgb[3 * k + c] = static_cast<std::uint8_t>(std::lround(255 * std::pow(std::clamp(col[c], 0.0, 1.0), 1 / tol::kGamma)));
  }
  return rgb;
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
  int nu = std::max(2, tol::kStartCellsPerSpan * static_cast<int>(distinctKnots(s.knotsU).size() - 1));
  int nv = std::max(2, tol::kStartCellsPerSpan * static_cast<int>(distinctKnots(s.knotsV).size() - 1));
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
            refineU = dev > tolPixels || (trimmed && size > tol::kTrimCellPixels);
          }
        }
        if (j < nv && !refineV) {
          const glm::dvec3& b = S[i * (nv + 1) + j + 1];
          if (visible(a) && visible(b)) {
            const glm::dvec3 m = view.project(s.eval(uAt(i), 0.5 * (vAt(j) + vAt(j + 1))));
            const double dev = glm::length(glm::dvec2(m) - 0.5 * (glm::dvec2(a) + glm::dvec2(b)));
            const double size = glm::length(glm::dvec2(b) - glm::dvec2(a));
            refineV = dev > tolPixels || (trimmed && size > tol::kTrimCellPixels);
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
  const View view = makeView(camera, tol::kNearRel * diag);
  // Tessellate: the model's faces, for this view.
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<Mesh> meshes = tessellateFaces(model, view, opt.tolPixels, opt.cancel);
  stats.tessellateMs = msSince(t0);
  // Raster: the Z-buffer, its cracks filled, its visible points on the true surfaces.
  t0 = std::chrono::steady_clock::now();
  VisibleSurface vis = rasterFaces(meshes, view, stats);
  fillCracks(model, vis, stats);
  refineVisiblePoints(model, view, vis, stats);
  stats.rasterMs = msSince(t0);
  // Counts: per light, which visible points it does not reach (section 5).
  t0 = std::chrono::steady_clock::now();
  Image img;
  img.width = camera.width;
  img.height = camera.height;
  img.occluded = shadowPass(model, meshes, lights, view, vis, opt, stats);
  stats.shadowMs = msSince(t0);
  // Shade, and the mask: no surface, lit by every light, or in some light's shadow.
  t0 = std::chrono::steady_clock::now();
  img.rgb = shade(model, lights, view, vis, img.occluded, opt);
  img.covered.assign(vis.size(), 0);
  img.mask.assign(vis.size(), kMaskNoSurface);
  for (size_t k = 0; k < vis.size(); ++k) {
    if (vis.face[k] < 0) continue;
    img.covered[k] = 1;
    const bool inShadow = std::any_of(img.occluded.begin(), img.occluded.end(), [&](const auto& o) { return o[k] != 0; });
    img.mask[k] = inShadow ? kMaskShadowed : kMaskLit;
  }
  stats.shadeMs = msSince(t0);
  stats.cancelled = stopRequested(opt.cancel);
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
