#include "render/renderer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "occlusion_counts.h"
#include "parallel_rows.h"
#include "render_tolerances.h"
#include "scan_convert.h"
#include "shadowvol/knots.h"
#include "shadowvol/ray_caster.h"

namespace sv::render {

/// The raster stage looks at the cancellation token once per this many triangles of a face.
constexpr size_t kTrianglesPerCheck = 1024;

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
  SurfaceDerivs D = s.firstDerivs(uv.x, uv.y);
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
    D = s.firstDerivs(uv.x, uv.y);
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
      const glm::dvec3 a = toMap(m.pos[t[0]]), b = toMap(m.pos[t[1]]), c = toMap(m.pos[t[2]]);
      if (!(a.z > 0 && b.z > 0 && c.z > 0)) continue;
      scanTriangle(a, b, c, n, 0, n, [&](int i, int j, double iz) {
        double& d = depth[static_cast<size_t>(j) * n + i];
        d = std::min(d, 1 / iz);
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

/// The model's faces tessellated for this view (no global polygonal approximation), in
/// threads: one face at a time to each worker, each face's mesh in its own slot (the same
/// meshes for any thread count).
std::vector<Mesh> tessellateFaces(const Model& model, const View& view, double tolPixels, int threads, const CancelToken* cancel) {
  std::vector<Mesh> meshes(model.faces.size());
  parallelRows(static_cast<int>(model.faces.size()), threads, [&](int fi, int) {
    if (stopRequested(cancel)) return;  // the faces left untessellated are not drawn
    const Face& f = model.faces[fi];
    const TrimRegion trim(f, model);
    meshes[fi] = tessellate(f.surface, &trim, f.reversed, view, tolPixels, 512, 1.0, 0.0, cancel);
  });
  return meshes;
}

/// The model's triangles on the screen: each mesh's vertices projected once (View::project);
/// the triangles that reach the image, in the meshes' order, as (face, triangle, piece): piece
/// −1 for a triangle wholly in front of the near plane, else the index of one of its parts in
/// front of it (clipNear) in `pieces`.
struct ScreenTriangles {
  std::vector<std::vector<glm::dvec3>> screen;
  struct Entry {
    int face, tri, piece;
  };
  std::vector<Entry> entries;
  std::vector<std::array<glm::dvec3, 3>> pieces;
  template <class F>
  void corners(const std::vector<Mesh>& meshes, const Entry& e, F&& f) const {
    if (e.piece >= 0) return f(pieces[e.piece][0], pieces[e.piece][1], pieces[e.piece][2]);
    const std::vector<glm::dvec3>& s = screen[e.face];
    const std::array<int, 3>& t = meshes[e.face].tri[e.tri];
    f(s[t[0]], s[t[1]], s[t[2]]);
  }
};

ScreenTriangles screenTriangles(const std::vector<Mesh>& meshes, const View& view, RenderStats& stats) {
  ScreenTriangles st;
  size_t total = 0;
  for (const Mesh& m : meshes) total += m.tri.size();
  st.entries.reserve(total);
  for (size_t fi = 0; fi < meshes.size(); ++fi) {
    const Mesh& m = meshes[fi];
    stats.modelTriangles += static_cast<long>(m.tri.size());
    if (!m.tri.empty()) ++stats.facesDrawn;
    st.screen.push_back(projectVertices(view, m));
    const std::vector<glm::dvec3>& screen = st.screen.back();
    for (size_t t = 0; t < m.tri.size(); ++t) {
      const glm::dvec3 &a = screen[m.tri[t][0]], &b = screen[m.tri[t][1]], &c = screen[m.tri[t][2]];
      const bool inFront = a.z > view.nearDist && b.z > view.nearDist && c.z > view.nearDist;
      forEachScreenPiece(view, m, screen, m.tri[t], [&](const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3& r) {
        if (std::max({p.x, q.x, r.x}) < 0 || std::min({p.x, q.x, r.x}) > view.width || std::max({p.y, q.y, r.y}) < 0 ||
            std::min({p.y, q.y, r.y}) > view.height)
          return;
        if (!inFront) st.pieces.push_back({p, q, r});
        st.entries.push_back({static_cast<int>(fi), static_cast<int>(t), inFront ? -1 : static_cast<int>(st.pieces.size()) - 1});
      });
    }
  }
  return st;
}

/// The faces' triangles scan-converted into the Z-buffer: per pixel the nearest fragment's
/// depth, face and triangle (the attributes come later, once per visible pixel:
/// resolveVisiblePoints). The image is cut into bands of tol::kRasterBandRows rows drawn in
/// parallel, each by the triangles that reach it in the meshes' order, so every pixel sees the
/// same fragments in the same order for any thread count; the nearest wins, the first on a tie.
/// A stopped token leaves the bands not begun and every kTrianglesPerCheck triangles empty.
VisibleSurface rasterFaces(const std::vector<Mesh>& meshes, const View& view, int threads, RenderStats& stats,
                           const CancelToken* cancel) {
  const int W = view.width, H = view.height, R = tol::kRasterBandRows;
  const size_t npix = static_cast<size_t>(W) * H;
  const ScreenTriangles st = screenTriangles(meshes, view, stats);
  const int bands = (H + R - 1) / R;
  std::vector<std::vector<int>> inBand(bands);
  for (size_t k = 0; k < st.entries.size(); ++k)
    st.corners(meshes, st.entries[k], [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
      const int j0 = static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}) - 0.5));
      const int j1 = static_cast<int>(std::floor(std::max({a.y, b.y, c.y}) - 0.5));
      for (int band = std::max(0, j0) / R; j1 >= 0 && band <= std::min(H - 1, j1) / R; ++band) inBand[band].push_back(static_cast<int>(k));
    });
  std::vector<double> invz(npix, 0.0);
  std::vector<int> id(npix, -1);
  parallelRows(bands, threads, [&](int band, int) {
    const int r0 = band * R, r1 = std::min(H, r0 + R);
    for (size_t n = 0; n < inBand[band].size() && !(n % kTrianglesPerCheck == 0 && stopRequested(cancel)); ++n)
      st.corners(meshes, st.entries[inBand[band][n]], [&, k = inBand[band][n]](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
        scanTriangle(a, b, c, W, r0, r1, [&](int i, int j, double iz) {
          const size_t p = static_cast<size_t>(j) * W + i;
          if (iz <= invz[p]) return;
          invz[p] = iz;
          id[p] = k;
        });
      });
  });
  VisibleSurface vis;
  vis.width = W;
  vis.height = H;
  vis.depth.assign(npix, std::numeric_limits<double>::infinity());
  vis.face.assign(npix, -1);
  vis.tri.assign(npix, -1);
  for (size_t p = 0; p < npix; ++p) {
    if (id[p] < 0) continue;
    vis.depth[p] = 1 / invz[p];
    vis.face[p] = st.entries[id[p]].face;
    vis.tri[p] = st.entries[id[p]].tri;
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
        vis.tri[k] = vis.tri[from];
        ++stats.cracksFilled;
        break;
      }
    }
}

/// The tessellation's point seen through pixel (i, j): the ray meets the plane of its triangle
/// (Möller–Trumbore); the position, normal and (u, v) interpolated there, the depth along forward.
void pointOnTriangle(const Mesh& m, const std::array<int, 3>& t, const View& view, const glm::dvec3& d, VisibleSurface& vis,
                     size_t k) {
  const glm::dvec3 &p0 = m.pos[t[0]], e1 = m.pos[t[1]] - p0, e2 = m.pos[t[2]] - p0;
  const glm::dvec3 pv = glm::cross(d, e2), tv = view.eye - p0, qv = glm::cross(tv, e1);
  const double det = glm::dot(e1, pv);
  double b1 = 1.0 / 3, b2 = 1.0 / 3;  // the ray along the triangle's plane: its centroid
  if (std::abs(det) > 0) {
    b1 = glm::dot(tv, pv) / det;
    b2 = glm::dot(d, qv) / det;
  }
  const double b0 = 1 - b1 - b2;
  vis.pos[k] = b0 * p0 + b1 * m.pos[t[1]] + b2 * m.pos[t[2]];
  vis.nrm[k] = b0 * m.nrm[t[0]] + b1 * m.nrm[t[1]] + b2 * m.nrm[t[2]];
  vis.uv[k] = b0 * m.uv[t[0]] + b1 * m.uv[t[1]] + b2 * m.uv[t[2]];
  if (std::abs(det) > 0) vis.depth[k] = glm::dot(vis.pos[k] - view.eye, view.forward);
}

/// Visible points, once per visible pixel (in rows, threads): the tessellation's point of the
/// pixel's triangle (pointOnTriangle), then the face itself where the ray through the pixel's
/// sample (View::ray) meets it, Newton from the tessellation's (u, v) (`exact` set when it
/// settles).
void resolveVisiblePoints(const Model& model, const std::vector<Mesh>& meshes, const View& view, VisibleSurface& vis, int threads,
                          RenderStats& stats) {
  const size_t npix = vis.size();
  vis.pos.resize(npix);
  vis.nrm.resize(npix);
  vis.uv.resize(npix);
  vis.exact.assign(npix, 0);
  std::vector<long> refined(workerCount(threads, vis.height), 0);
  parallelRows(vis.height, threads, [&](int j, int worker) {
    for (int i = 0; i < vis.width; ++i) {
      const size_t k = static_cast<size_t>(j) * vis.width + i;
      if (vis.face[k] < 0) continue;
      const glm::dvec3 d = view.ray(i, j);
      const Mesh& m = meshes[vis.face[k]];
      pointOnTriangle(m, m.tri[vis.tri[k]], view, d, vis, k);
      const Face& f = model.faces[vis.face[k]];
      glm::dvec2 uv = vis.uv[k];
      double w;
      glm::dvec3 p, n;
      if (rayOnSurface(f.surface, view.eye, d, uv, w, p, n)) {
        vis.depth[k] = w * glm::dot(d, view.forward);
        vis.pos[k] = p;
        vis.nrm[k] = f.reversed ? -n : n;
        vis.exact[k] = 1;
        ++refined[worker];
      }
    }
  });
  for (long r : refined) stats.pixelsRefined += r;
}

/// Per light, the count the eye starts from (section 5; occlusion_counts.h): empty without
/// shadow volumes (no shadows, or a shadow map).
std::vector<int> eyeCounts(const Model& model, const std::vector<SceneLight>& lights, const View& view, const RenderOptions& opt) {
  std::vector<int> counts;
  if (!opt.shadows || opt.shadowMapSize > 0) return counts;
  const RayCaster caster(model);
  const double diag = std::max(model.box.diagonal(), 1e-300);
  for (const SceneLight& l : lights) counts.push_back(eyeOcclusionCount(caster, view.eye, l.light, diag));
  return counts;
}

/// Per light, per pixel: 1 where the light is occluded at the visible point — from the shadow
/// volumes (section 5: the eye's count, then the shadow surfaces' counts; occlusion_counts.h),
/// or from a shadow map when RenderOptions::shadowMapSize > 0.
std::vector<std::vector<std::uint8_t>> shadowPass(const Model& model, const std::vector<Mesh>& meshes,
                                                  const std::vector<SceneLight>& lights, const std::vector<int>& eyeCount,
                                                  const View& view, const VisibleSurface& vis, const RenderOptions& opt,
                                                  RenderStats& stats) {
  const double diag = std::max(model.box.diagonal(), 1e-300);
  std::vector<std::vector<std::uint8_t>> occluded(lights.size(), std::vector<std::uint8_t>(vis.size(), 0));
  if (!opt.shadows) return occluded;
  if (opt.shadowMapSize > 0) {
    for (size_t li = 0; li < lights.size(); ++li)
      shadowMapPass(meshes, model.box, lights[li].light, opt.shadowMapSize, vis, view.eye, occluded[li]);
    return occluded;
  }
  CountingOptions co;
  co.tolPixels = opt.tolPixels;
  co.bias = opt.depthBiasRel * diag;
  co.band = opt.refineBandRel * diag;
  co.threads = opt.threads;
  co.cancel = opt.cancel;
  for (size_t li = 0; li < lights.size() && !stopRequested(opt.cancel); ++li) {
    if (opt.progress) opt.progress("shadows", static_cast<int>(li), static_cast<int>(lights.size()));
    const std::vector<int> count = occlusionCounts(lights[li].shadows, eyeCount[li], view, vis, co, stats);
    for (size_t k = 0; k < vis.size(); ++k) occluded[li][k] = vis.face[k] >= 0 && count[k] > 0;
  }
  return occluded;
}

/// One visible point's linear radiance: ambient + Lambert + Blinn-Phong, two-sided, each light
/// left out where occluded.
glm::dvec3 shadePoint(const Model& model, const std::vector<SceneLight>& lights, const View& view, const VisibleSurface& vis,
                      const std::vector<std::vector<std::uint8_t>>& occluded, const RenderOptions& opt, size_t k) {
  if (vis.face[k] < 0) return opt.background;
  const Face& f = model.faces[vis.face[k]];
  const glm::dvec3 base = f.color ? glm::dvec3((*f.color)[0], (*f.color)[1], (*f.color)[2]) : opt.defaultColour;
  const glm::dvec3 p = vis.pos[k];
  glm::dvec3 n = vis.nrm[k];
  const glm::dvec3 toEye = glm::normalize(view.eye - p);
  if (glm::length(n) == 0) n = toEye;
  n = glm::normalize(n);
  if (glm::dot(n, toEye) < 0) n = -n;
  glm::dvec3 col = base * opt.ambient;
  for (size_t li = 0; li < lights.size(); ++li) {
    if (occluded[li][k]) continue;
    const Light& L = lights[li].light;
    const glm::dvec3 l = L.kind == Light::Kind::Directional ? -glm::normalize(L.v) : glm::normalize(L.v - p);
    const double nl = glm::dot(n, l);
    if (nl <= 0) continue;
    const glm::dvec3 h = glm::normalize(l + toEye);
    col += lights[li].colour * (base * (opt.diffuse * nl) + glm::dvec3(opt.specular * std::pow(std::max(0.0, glm::dot(n, h)), opt.shininess)));
  }
  return col;
}

/// Shading of every pixel (in rows, threads), linear radiance.
std::vector<glm::dvec3> shade(const Model& model, const std::vector<SceneLight>& lights, const View& view,
                              const VisibleSurface& vis, const std::vector<std::vector<std::uint8_t>>& occluded,
                              const RenderOptions& opt) {
  std::vector<glm::dvec3> col(vis.size());
  parallelRows(vis.height, opt.threads, [&](int j, int) {
    for (size_t k = static_cast<size_t>(j) * vis.width; k < static_cast<size_t>(j + 1) * vis.width; ++k)
      col[k] = shadePoint(model, lights, view, vis, occluded, opt, k);
  });
  return col;
}

/// Linear radiance to 8-bit sRGB-like output (gamma 2.2): the byte lround(255·c^(1/γ)), found
/// among the 255 radiances where it steps, ((k − ½)/255)^γ, by bisection (no pow per channel).
std::vector<std::uint8_t> toRgb(const std::vector<glm::dvec3>& col) {
  std::array<double, 256> step;  // step[k]: the least radiance given byte k (k ≥ 1)
  step[0] = -INFINITY;
  for (int k = 1; k < 256; ++k) step[k] = std::pow((k - 0.5) / 255, tol::kGamma);
  std::vector<std::uint8_t> rgb(col.size() * 3);
  for (size_t k = 0; k < col.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const double x = std::clamp(col[k][c], 0.0, 1.0);
      rgb[3 * k + c] = static_cast<std::uint8_t>(std::upper_bound(step.begin(), step.end(), x) - step.begin() - 1);
    }
  return rgb;
}

/// One sample of every pixel (or of the pixels `only` marks): the Z-buffer, its cracks filled,
/// its visible points refined; each light's occlusion; the linear colours. Stage times and
/// counts go to stats.
struct Sample {
  VisibleSurface vis;
  std::vector<std::vector<std::uint8_t>> occluded;
  std::vector<glm::dvec3> colour;
};

Sample renderSample(const Model& model, const std::vector<Mesh>& meshes, const std::vector<SceneLight>& lights,
                    const std::vector<int>& eyeCount, const View& view, const RenderOptions& opt,
                    const std::vector<std::uint8_t>* only, RenderStats& stats) {
  Sample s;
  // Raster: the Z-buffer, its cracks filled, its visible points on the true surfaces.
  auto t0 = std::chrono::steady_clock::now();
  s.vis = rasterFaces(meshes, view, opt.threads, stats, opt.cancel);
  if (stopRequested(opt.cancel)) {  // stopped: no refinement, counts or shading (the image is not used)
    s.colour.assign(s.vis.size(), glm::dvec3(0));
    return s;
  }
  fillCracks(model, s.vis, stats);
  if (only)
    for (size_t k = 0; k < s.vis.size(); ++k)
      if (!(*only)[k]) s.vis.face[k] = -1;  // not needed: no refinement, no count, no shading
  resolveVisiblePoints(model, meshes, view, s.vis, opt.threads, stats);
  stats.rasterMs += msSince(t0);
  // Counts: per light, which visible points it does not reach (section 5).
  t0 = std::chrono::steady_clock::now();
  s.occluded = shadowPass(model, meshes, lights, eyeCount, view, s.vis, opt, stats);
  stats.shadowMs += msSince(t0);
  t0 = std::chrono::steady_clock::now();
  if (opt.progress) opt.progress("shade", 0, 1);
  s.colour = shade(model, lights, view, s.vis, s.occluded, opt);
  stats.shadeMs += msSince(t0);
  return s;
}

/// The pixels anti-aliasing samples again: an edge in the centres' 3×3 neighbourhood — two
/// faces, a face beside no face, or a light occluded at one centre and not at another.
std::vector<std::uint8_t> edgePixels(const Sample& centre) {
  const VisibleSurface& vis = centre.vis;
  const int W = vis.width, H = vis.height;
  std::vector<std::uint8_t> edge(vis.size(), 0);
  auto differ = [&](size_t a, size_t b) {
    if (vis.face[a] != vis.face[b]) return true;
    for (const auto& o : centre.occluded)
      if (o[a] != o[b]) return true;
    return false;
  };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      // Right and down neighbours: an edge between two centres marks both and their 3×3 rings.
      for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}, {1, 1}, {-1, 1}}) {
        const int a = i + di, b = j + dj;
        if (a < 0 || a >= W || b >= H || !differ(k, static_cast<size_t>(b) * W + a)) continue;
        for (int y = std::max(0, std::min(j, b) - 1); y <= std::min(H - 1, std::max(j, b) + 1); ++y)
          for (int x = std::max(0, std::min(i, a) - 1); x <= std::min(W - 1, std::max(i, a) + 1); ++x)
            edge[static_cast<size_t>(y) * W + x] = 1;
      }
    }
  return edge;
}

/// Anti-aliasing: samples 1..N−1 at their sub-pixel offsets added to the centre's colours
/// (where `edgePixels` marks, or everywhere without adaptiveSamples), then the average.
void addSamples(const Model& model, const std::vector<Mesh>& meshes, const std::vector<SceneLight>& lights,
                const std::vector<int>& eyeCount, const Camera& camera, double nearDist, const RenderOptions& opt,
                const Sample& centre, std::vector<glm::dvec3>& colour, RenderStats& stats) {
  const int n = opt.samplesPerPixel;
  const std::vector<std::uint8_t> edge = opt.adaptiveSamples ? edgePixels(centre) : std::vector<std::uint8_t>(colour.size(), 1);
  for (std::uint8_t e : edge) stats.pixelsResampled += e;
  RenderStats scratch;  // the counts stay the centre's; the times add up
  for (int si = 1; si < n; ++si) {
    RenderOptions so = opt;
    if (opt.progress)
      so.progress = [&opt, si, n](const std::string& stage, int done, int total) {
        opt.progress("sample " + std::to_string(si + 1) + "/" + std::to_string(n) + " " + stage, done, total);
      };
    const View view = makeView(camera, nearDist, sampleOffset(si));
    const Sample s = renderSample(model, meshes, lights, eyeCount, view, so, &edge, scratch);
    for (size_t k = 0; k < colour.size(); ++k) colour[k] += edge[k] ? s.colour[k] : centre.colour[k];
  }
  for (glm::dvec3& c : colour) c /= n;
  stats.rasterMs += scratch.rasterMs;
  stats.shadowMs += scratch.shadowMs;
  stats.shadeMs += scratch.shadeMs;
}

}  // namespace

glm::dvec3 View::project(const glm::dvec3& p) const {
  const glm::dvec3 d = p - eye;
  const double z = glm::dot(d, forward);
  return {0.5 * width - offset.x + focal * glm::dot(d, right) / z, 0.5 * height - offset.y - focal * glm::dot(d, up) / z, z};
}

glm::dvec3 View::ray(int i, int j) const {
  return glm::normalize(forward + ((i + 0.5 + offset.x - 0.5 * width) / focal) * right -
                        ((j + 0.5 + offset.y - 0.5 * height) / focal) * up);
}

View makeView(const Camera& c, double nearDist, glm::dvec2 offset) {
  View v;
  v.offset = offset;
  v.eye = c.eye;
  v.forward = glm::normalize(c.target - c.eye);
  v.right = glm::normalize(glm::cross(v.forward, c.up));
  v.up = glm::cross(v.right, v.forward);
  v.width = c.width;
  v.height = c.height;
  v.focal = 0.5 * c.height / std::tan(0.5 * c.fovDeg * M_PI / 180);
  v.nearDist = nearDist;
  // The widest pixel ray (a corner, half a pixel beyond it for any offset) makes at least
  // this cosine with the viewing direction.
  const double cx = 0.5 * c.width + 0.5, cy = 0.5 * c.height + 0.5;
  v.minCos = 1 / std::sqrt(1 + (cx * cx + cy * cy) / (v.focal * v.focal));
  return v;
}

glm::dvec2 sampleOffset(int sample) {
  // R2: frac(0.5 + n·(1/ρ, 1/ρ²)) − 0.5, ρ the plastic number (the real root of x³ = x + 1).
  const double rho = 1.32471795724474602596, a1 = 1 / rho, a2 = 1 / (rho * rho);
  auto frac = [](double x) { return x - std::floor(x); };
  return {frac(0.5 + sample * a1) - 0.5, frac(0.5 + sample * a2) - 0.5};
}

Camera frameBox(const Box& box, int width, int height, double fovDeg, double fill) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fovDeg = fovDeg;
  c.target = box.center();
  c.up = {0, 0, 1};
  const double r = 0.5 * std::max(box.diagonal(), 1e-300);
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.55, -0.75, 0.45));
  // The corners' projected extent about the centre, as a fraction of the image's half sides;
  // it falls as the eye moves away: bisection on the distance.
  auto filled = [&](double dist) {
    c.eye = c.target + dist * dir;
    const View v = makeView(c, 0.0);
    double f = 0;
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 q((k & 1) ? box.hi.x : box.lo.x, (k & 2) ? box.hi.y : box.lo.y, (k & 4) ? box.hi.z : box.lo.z);
      const glm::dvec3 sp = v.project(q);
      if (!(sp.z > 0)) return std::numeric_limits<double>::infinity();
      f = std::max({f, std::abs(sp.x - 0.5 * width) / (0.5 * width), std::abs(sp.y - 0.5 * height) / (0.5 * height)});
    }
    return f;
  };
  double lo = 1.01 * r, hi = lo;
  while (filled(hi) > fill && hi < 1e6 * r) hi *= 2;
  if (filled(lo) > fill) {
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (filled(mid) > fill ? lo : hi) = mid;
    }
  } else {
    hi = lo;  // even from the bounding sphere the corners fill less: as close as that
  }
  c.eye = c.target + hi * dir;
  return c;
}

Face groundFace(const Box& partBox, const glm::dvec3& colour) {
  const double d = std::max(partBox.diagonal(), 1e-300), h = 0.5 * kGroundSideRel * d;
  const glm::dvec3 c = partBox.center();
  const double z = partBox.lo.z - kGroundGapRel * d;
  Face f;
  // Poles row-major along u (x), then v (y): Su × Sv = +z, the face up.
  f.surface = BSplineSurface::fromPoles(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, 2, 2,
                                        {{c.x - h, c.y - h, z}, {c.x - h, c.y + h, z}, {c.x + h, c.y - h, z}, {c.x + h, c.y + h, z}});
  f.originalType = SurfaceType::Plane;
  f.name = "ground";
  f.color = std::array<double, 3>{colour.x, colour.y, colour.z};
  return f;
}

Mesh tessellate(const BSplineSurface& s, const TrimRegion* trim, bool reversed, const View& view, double tolPixels, int maxCells,
                double vFraction, double vStart, const CancelToken* cancel) {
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
    for (int i = 0; i <= nu; ++i) {
      if (stopRequested(cancel)) return Mesh();  // per grid row: a fine grid takes long
      for (int j = 0; j <= nv; ++j) {
        P[i * (nv + 1) + j] = s.eval(uAt(i), vAt(j));
        S[i * (nv + 1) + j] = view.project(P[i * (nv + 1) + j]);
      }
    }
    // Chord deviation in screen space at edge midpoints, per direction.
    bool refineU = false, refineV = false;
    auto visible = [&](const glm::dvec3& a) { return a.z > view.nearDist; };
    for (int i = 0; i <= nu && !(refineU && refineV); ++i) {
      if (stopRequested(cancel)) return Mesh();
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
  for (int i = 0; i <= nu; ++i) {
    if (stopRequested(cancel)) return Mesh();
    for (int j = 0; j <= nv; ++j) {
      const glm::dvec3 n = s.normal(uAt(i), vAt(j));
      const double l = glm::length(n);
      m.nrm[i * (nv + 1) + j] = l > 0 ? (reversed ? -n : n) / l : glm::dvec3(0);
    }
  }
  // The cells whose centre is in the trimmed domain, a row of centres (fixed v) at a time.
  std::vector<double> us(nu);
  for (int i = 0; i < nu; ++i) us[i] = 0.5 * (uAt(i) + uAt(i + 1));
  std::vector<std::vector<std::uint8_t>> keep(nv);
  for (int j = 0; j < nv; ++j) {
    if (stopRequested(cancel)) return Mesh();
    if (trimmed) trim->insideRow(0.5 * (vAt(j) + vAt(j + 1)), us, keep[j]);
    else keep[j].assign(nu, 1);
  }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      if (!keep[j][i]) continue;
      const int a = i * (nv + 1) + j, b = a + nv + 1;
      m.tri.push_back({a, b, b + 1});
      m.tri.push_back({a, b + 1, a + 1});
    }
  return m;
}

/// The image of a render stopped by its token: the camera's size, no surface (white, mask
/// kMaskNoSurface); the stats say cancelled.
Image stoppedImage(const Camera& camera, RenderStats& stats, RenderStats* statsOut) {
  Image img;
  img.width = camera.width;
  img.height = camera.height;
  const size_t npix = static_cast<size_t>(camera.width) * camera.height;
  img.rgb.assign(3 * npix, 255);
  img.mask.assign(npix, kMaskNoSurface);
  img.covered.assign(npix, 0);
  stats.cancelled = true;
  if (statsOut) *statsOut = stats;
  return img;
}

Image renderScene(const Model& model, const std::vector<SceneLight>& lights, const Camera& camera, const RenderOptions& opt,
                  RenderStats* statsOut) {
  RenderStats stats;
  stats.samplesPerPixel = std::clamp(opt.samplesPerPixel, 1, kMaxSamplesPerPixel);
  RenderOptions o = opt;
  o.samplesPerPixel = stats.samplesPerPixel;
  // The ground: one more face to draw (the lights' counts and shadow surfaces are the part's;
  // the box stays the part's, for the near plane, the refinement band and the shadow map).
  Model withGround;
  if (o.ground) {
    withGround = model;
    withGround.faces.push_back(groundFace(model.box, o.groundColour));
  }
  const Model& scene = o.ground ? withGround : model;
  const double diag = std::max(scene.box.diagonal(), 1e-300);
  const double nearDist = tol::kNearRel * diag;
  const View view = makeView(camera, nearDist);
  // Tessellate: the model's faces, for this view (shared by every sample: the sub-pixel
  // offsets change no projected chord by more than a pixel's fraction).
  auto t0 = std::chrono::steady_clock::now();
  if (o.progress) o.progress("tessellate", 0, 1);
  const std::vector<Mesh> meshes = tessellateFaces(scene, view, o.tolPixels, o.threads, o.cancel);
  stats.tessellateMs = msSince(t0);
  if (stopRequested(o.cancel)) return stoppedImage(camera, stats, statsOut);  // no Z-buffer allocated
  // Raster, counts and shading of the pixels' centres; the eye's counts are the same for every
  // sample (the eye does not move).
  if (o.progress) o.progress("raster", 0, 1);
  t0 = std::chrono::steady_clock::now();
  stats.eyeCounts = eyeCounts(model, lights, view, o);
  stats.shadowMs += msSince(t0);
  const Sample centre = renderSample(scene, meshes, lights, stats.eyeCounts, view, o, nullptr, stats);
  if (stopRequested(o.cancel)) return stoppedImage(camera, stats, statsOut);
  std::vector<glm::dvec3> colour = centre.colour;
  if (o.samplesPerPixel > 1) addSamples(scene, meshes, lights, stats.eyeCounts, camera, nearDist, o, centre, colour, stats);
  // The image, and the mask of the centres: no surface, lit by every light, or in some light's shadow.
  t0 = std::chrono::steady_clock::now();
  Image img;
  img.width = camera.width;
  img.height = camera.height;
  img.rgb = toRgb(colour);
  img.occluded = centre.occluded;
  img.covered.assign(centre.vis.size(), 0);
  img.mask.assign(centre.vis.size(), kMaskNoSurface);
  for (size_t k = 0; k < centre.vis.size(); ++k) {
    if (centre.vis.face[k] < 0) continue;
    img.covered[k] = 1;
    const bool inShadow = std::any_of(img.occluded.begin(), img.occluded.end(), [&](const auto& oc) { return oc[k] != 0; });
    img.mask[k] = inShadow ? kMaskShadowed : kMaskLit;
  }
  stats.shadeMs += msSince(t0);
  stats.cancelled = stopRequested(opt.cancel);
  if (statsOut) *statsOut = stats;
  return img;
}

std::string writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> bytes;
  if (std::string problem = encodePng(width, height, rgb, bytes); !problem.empty()) return problem;
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) return "cannot create '" + tmp + "'";
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), fp) == bytes.size();
  if (std::fclose(fp) != 0 || !wrote) {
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
