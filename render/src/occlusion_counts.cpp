#include "occlusion_counts.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include "render_tolerances.h"
#include "shadowvol/bernstein_roots.h"
#include "shadowvol/bspline_curve.h"

namespace sv::render {

namespace {

/// The weight w(t) of a homogeneous curve (de Boor on the weights alone).
double homogeneousWeight(const Curve3& c, double t) {
  Curve1 w;
  w.degree = c.degree;
  w.knots = c.knots;
  for (const auto& P : c.poles) w.poles.push_back(glm::dvec2(P.w, 1.0));
  return w.eval(t).x;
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

/// The crossing polynomials of the rulings with the rays from the eye o, independent of the
/// ray: the ray o + w·d meets the ruling through a(t) and b(t) iff
/// (A − o·A_w)·((B − o·B_w) × d) = d·G(t) = 0 with G = (A − o·A_w) × (B − o·B_w), a vector
/// polynomial of degree 2p per Bézier segment, so a ray's polynomial is d·G's coefficients.
struct CrossingPolys {
  std::vector<std::vector<glm::dvec3>> g;  ///< per segment, G's Bernstein coefficients
  std::vector<double> mag;                 ///< per segment, max |A − o·A_w|·|B − o·B_w| (rounding scale)
};

CrossingPolys crossingPolys(const RuledRows& rows, const glm::dvec3& o) {
  CrossingPolys cp;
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
      const glm::dvec3 x = glm::dvec3(A.poles[k]) - o * A.poles[k].w, y = glm::dvec3(B.poles[k]) - o * B.poles[k].w;
      for (int c = 0; c < 3; ++c) {
        X[c][k] = x[c];
        Y[c][k] = y[c];
      }
      mag = std::max(mag, glm::length(x) * glm::length(y));
    }
    std::vector<glm::dvec3> G(2 * q + 1, glm::dvec3(0));
    for (int c = 0; c < 3; ++c) {
      const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      const std::vector<double> p = bernsteinProduct(X[c1], Y[c2]), m = bernsteinProduct(X[c2], Y[c1]);
      for (size_t k = 0; k < G.size(); ++k) G[k][c] = p[k] - m[k];
    }
    cp.g.push_back(std::move(G));
    cp.mag.push_back(mag);
  }
  return cp;
}

/// Σ (facing) over the exact crossings, at depths in (zmin, zmax), of the ray eye + w·d with the
/// ruled surface: the roots of d·G(t) (crossingPolys) the Bernstein isolator finds, each
/// within its ruling (s ∈ [0, 1]). Facing +1 where the surface's normal (pointing out of the
/// shadow) faces the eye.
int exactCrossings(const RuledRows& rows, const CrossingPolys& cp, const BSplineSurface& surf, const View& view,
                   const glm::dvec3& d, double zmax, double zmin) {
  const glm::dvec3 o = view.eye;
  int sum = 0;
  double last = -INFINITY;
  thread_local Bernstein1 f;
  for (size_t g = 0; g < rows.a.size(); ++g) {
    const Curve3& A = rows.a[g];
    const Curve3& B = rows.b[g];
    // The crossing polynomial in Bernstein form, with its rounding bound (|d| = 1).
    const std::vector<glm::dvec3>& G = cp.g[g];
    const double err = tol::kCrossingRoundingUlps * std::numeric_limits<double>::epsilon() * cp.mag[g];
    f.c.resize(G.size());
    bool positive = true, negative = true;
    for (size_t k = 0; k < G.size(); ++k) {
      f.c[k] = glm::dot(d, G[k]);
      positive = positive && f.c[k] > err;
      negative = negative && f.c[k] < -err;
    }
    if (positive || negative) continue;  // of one sign throughout (convex hull): no crossing
    f.err.assign(f.c.size(), err);
    f.a = A.firstParam();
    f.b = A.lastParam();
    // Each root: the crossing on its ruling, kept within the ruling and the depth range.
    for (const double t : signChangeRoots(f, tol::kCrossingRootTolRel)) {
      if (t - last <= tol::kCrossingRootTolRel * (f.b - f.a)) continue;  // a root at a segment joint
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

/// Where the visible points are: the rectangle of their pixels (pixel edges) and the farthest
/// visible depth (plus the refinement band).
struct VisibleExtent {
  glm::dvec2 lo, hi;
  double zMax = 0;
};

VisibleExtent visibleExtent(const VisibleSurface& vis, double band) {
  VisibleExtent e{glm::dvec2(vis.width, vis.height), glm::dvec2(0, 0), 0};
  for (int j = 0; j < vis.height; ++j)
    for (int i = 0; i < vis.width; ++i) {
      const size_t k = static_cast<size_t>(j) * vis.width + i;
      if (vis.face[k] < 0) continue;
      e.zMax = std::max(e.zMax, vis.depth[k] + band);
      e.lo = glm::min(e.lo, glm::dvec2(i, j));
      e.hi = glm::max(e.hi, glm::dvec2(i + 1, j + 1));
    }
  return e;
}

/// Culling, per stretch of the rulings (chunks in v, whose pole boxes are the rows lerped): a
/// stretch behind the eye, beyond every visible point, or wholly beside the rectangle of the
/// visible pixels can change no visible point's count. Returns the kept stretches' hull in v
/// as fractions [lo, hi] of the ruling (lo ≥ hi: nothing kept); it is drawn as one piece, so
/// its tessellation has no seam of its own.
std::pair<double, double> keptStretch(const BSplineSurface& s, const View& view, const VisibleExtent& ext) {
  double keepLo = 1, keepHi = 0;
  for (int c = 0; c < tol::kCullChunks; ++c) {
    const double va = static_cast<double>(c) / tol::kCullChunks, vb = static_cast<double>(c + 1) / tol::kCullChunks;
    Box cb;
    for (int i = 0; i < s.nu; ++i)
      for (double a : {va, vb}) {
        const glm::dvec4 P = (1 - a) * s.hpole(i, 0) + a * s.hpole(i, s.nv - 1);
        cb.add(glm::dvec3(P) / P.w);
      }
    bool allBehind = true, allBeyond = true, allLeft = true, allRight = true, allAbove = true, allBelow = true;
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 q((k & 1) ? cb.hi.x : cb.lo.x, (k & 2) ? cb.hi.y : cb.lo.y, (k & 4) ? cb.hi.z : cb.lo.z);
      const glm::dvec3 sp = view.project(q);
      allBeyond = allBeyond && sp.z > ext.zMax;
      if (sp.z > view.nearDist) {
        allBehind = false;
        allLeft = allLeft && sp.x < ext.lo.x;
        allRight = allRight && sp.x > ext.hi.x;
        allAbove = allAbove && sp.y < ext.lo.y;
        allBelow = allBelow && sp.y > ext.hi.y;
      } else {
        allLeft = allRight = allAbove = allBelow = false;
      }
    }
    if (allBehind || allBeyond || allLeft || allRight || allAbove || allBelow) continue;
    keepLo = std::min(keepLo, va);
    keepHi = std::max(keepHi, vb);
  }
  return {keepLo, keepHi};
}

/// How each triangle of a shadow surface's tessellation counts: +1 where it faces the eye (a
/// ray through it enters the shadow), −1 where it faces away, and how far along the viewing
/// direction the surface itself may lie from the triangle's fragments (model units; infinite
/// where the triangle is seen edge-on or its facing is unclear).
struct TriangleCount {
  int sign;
  double band;
};

/// The depth error of a fragment (the "error bound"): the tessellation is the grid of
/// tessellate() on the ruled surface, two triangles per cell, whose edges at constant u are
/// rulings (on the surface); across the rulings the surface strays from a cell's chords by its
/// sag, estimated at the chords' midpoints (d1, d2, taken twice: the largest sag of a smooth
/// arc between grid points is not far from the midpoint's, the grid being refined until that is
/// below the pixel tolerance), plus a quarter of the cell's twist (how far its bilinear patch
/// leaves the two triangles). Along a ray making the angle θ with the triangle's normal that
/// distance is at most dev / |cos θ|; |cos θ| is taken at the corners' rays (the least, the
/// triangle's plane not passing the eye).
std::vector<TriangleCount> triangleCounts(const BSplineSurface& s, const Mesh& m, const View& view) {
  std::vector<TriangleCount> out(m.tri.size(), {1, INFINITY});
  for (size_t c = 0; c + 1 < m.tri.size(); c += 2) {
    // The cell: corners (i, j), (i+1, j), (i+1, j+1), (i, j+1) as tessellate() emits them.
    const int a = m.tri[c][0], b = m.tri[c][1], b1 = m.tri[c][2], a1 = m.tri[c + 1][2];
    if (m.tri[c + 1][0] != a || m.tri[c + 1][1] != b1 || m.uv[a].y != m.uv[b].y || m.uv[a].x != m.uv[a1].x)
      continue;  // not that layout: no bound, the exact crossings decide
    const double um = 0.5 * (m.uv[a].x + m.uv[b].x);
    const double d1 = glm::length(s.eval(um, m.uv[a].y) - 0.5 * (m.pos[a] + m.pos[b]));
    const double d2 = glm::length(s.eval(um, m.uv[a1].y) - 0.5 * (m.pos[a1] + m.pos[b1]));
    const double dev = 2 * std::max(d1, d2) + 0.25 * glm::length(m.pos[a] - m.pos[b] - m.pos[a1] + m.pos[b1]);
    for (size_t t = c; t < c + 2; ++t) {
      const std::array<int, 3>& T = m.tri[t];
      glm::dvec3 n = glm::cross(m.pos[T[1]] - m.pos[T[0]], m.pos[T[2]] - m.pos[T[0]]);
      const glm::dvec3 ns = m.nrm[T[0]] + m.nrm[T[1]] + m.nrm[T[2]];
      const double ln = glm::length(n), ls = glm::length(ns);
      if (!(ln > 0) || !(ls > 0)) continue;
      n /= ln;
      if (glm::dot(n, ns) < 0) n = -n;  // oriented as the surface (out of the shadow)
      if (glm::dot(n, ns) < 0.5 * ls) continue;  // the normals disagree: unclear, exact
      double cmin = INFINITY, smin = INFINITY, smax = -INFINITY;
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 r = m.pos[T[k]] - view.eye;
        const double cs = glm::dot(n, r) / glm::length(r);
        cmin = std::min(cmin, std::abs(cs));
        smin = std::min(smin, cs);
        smax = std::max(smax, cs);
      }
      if (!(smin > 0 || smax < 0) || !(cmin > 0)) continue;  // the eye in (or near) its plane
      out[t] = {smax < 0 ? 1 : -1, dev / cmin};
    }
  }
  // Where the surface folds in the view (its facing flips between triangles that share a
  // corner) the tessellation's fold and the surface's differ: those triangles are exact.
  std::vector<std::uint8_t> facing(m.pos.size(), 0);  // bit 0: some +1 triangle, bit 1: some −1
  for (size_t t = 0; t < m.tri.size(); ++t)
    for (int v : m.tri[t]) facing[v] |= out[t].sign > 0 ? 1 : 2;
  for (size_t t = 0; t < m.tri.size(); ++t)
    for (int v : m.tri[t])
      if (facing[v] == 3) out[t].band = INFINITY;
  return out;
}

/// One worker's buffers: its counts, and the per-pixel scratch of the surface it draws.
struct Worker {
  std::vector<int> count, fragCount, fragSum;
  std::vector<std::uint8_t> nearVisible;
  std::vector<size_t> touchedPixels;
  RenderStats stats;
  int drawn = 0;
};

/// The signed counts of one shadow surface added into the worker's buffer.
void countSurface(const ShadowSurface& ss, const View& view, const VisibleSurface& vis, const VisibleExtent& ext,
                  const CountingOptions& opt, Worker& w) {
  ++w.stats.shadowSurfaces;
  const size_t npix = vis.size();
  const int W = vis.width, H = vis.height;
  const Box pb = ss.surface.poleBox();
  const bool nearEye = glm::length(glm::clamp(view.eye, pb.lo, pb.hi) - view.eye) <= tol::kNearSlack * view.nearDist / view.minCos;
  const auto [keepLo, keepHi] = keptStretch(ss.surface, view, ext);
  if (!nearEye && !(keepHi > keepLo)) {
    ++w.stats.shadowSurfacesCulled;
    return;
  }
  ++w.drawn;
  const Mesh m = keepHi > keepLo ? tessellate(ss.surface, nullptr, false, view, opt.tolPixels, 512, keepHi, keepLo) : Mesh{};
  w.stats.shadowTriangles += static_cast<long>(m.tri.size());
  const RuledRows rows = ruledRows(ss.surface);
  const CrossingPolys cp = crossingPolys(rows, view.eye);
  // Between the eye and the near plane: the near plane cuts the surface, that part is no
  // fragment, so its exact crossings there start the pixels' counts (the count of each pixel's
  // near-plane point, not the eye's).
  if (nearEye) {
    ++w.stats.nearPlaneCuts;
    for (size_t k = 0; k < npix; ++k) {
      if (vis.face[k] < 0) continue;
      const int i = static_cast<int>(k % W), j = static_cast<int>(k / W);
      w.count[k] += ss.occlusion * exactCrossings(rows, cp, ss.surface, view, view.ray(i, j),
                                                  std::min(view.nearDist, vis.depth[k] - opt.bias), 0.0);
    }
  }
  // Fragments (the classic z-pass count): each counts +occlusion where its triangle faces the
  // eye (the ray enters the shadow), −occlusion where it faces away, when it lies in front of
  // the visible point. Where its depth is within the error bounds of the two (the triangle's
  // band, and opt.band for a visible point Newton did not put on its face) the pixel is marked
  // for the exact crossings.
  const std::vector<TriangleCount> tc = triangleCounts(ss.surface, m, view);
  const std::vector<glm::dvec3> screen = projectVertices(view, m);
  for (size_t t = 0; t < m.tri.size(); ++t) {
    const int add = tc[t].sign * ss.occlusion;
    // A triangle the near plane cuts: its pieces and its neighbours' meet along cuts computed
    // apart (a sliver may be drawn twice or not at all), so its fragments take the exact crossings.
    const bool cut = std::min({screen[m.tri[t][0]].z, screen[m.tri[t][1]].z, screen[m.tri[t][2]].z}) <= view.nearDist;
    const double band = cut ? INFINITY : tc[t].band + opt.bias;
    forEachScreenPiece(view, m, screen, m.tri[t], [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
      scanTriangle(a, b, c, W, 0, H, [&](int i, int j, double iz) {
        const size_t k = static_cast<size_t>(j) * W + i;
        if (vis.face[k] < 0) return;
        const double z = 1 / iz, bk = vis.exact[k] ? band : band + opt.band;
        if (z >= vis.depth[k] + bk) return;
        if (w.fragCount[k]++ == 0) w.touchedPixels.push_back(k);
        if (z > vis.depth[k] - bk) w.nearVisible[k] = 1;
        w.fragSum[k] += add;
      });
    });
  }
  // The fragments decide where unambiguous (one fragment, well in front of the visible
  // point); elsewhere (the surface folds in the view, or passes near the visible point) the
  // ray's exact crossings do.
  for (size_t k : w.touchedPixels) {
    int add = w.fragSum[k];
    if (w.nearVisible[k]) {
      const int i = static_cast<int>(k % W), j = static_cast<int>(k / W);
      add = ss.occlusion * exactCrossings(rows, cp, ss.surface, view, view.ray(i, j), vis.depth[k] - opt.bias, view.nearDist);
      ++w.stats.fragmentsRefined;
    }
    w.count[k] += add;
    w.fragCount[k] = 0;
    w.fragSum[k] = 0;
    w.nearVisible[k] = 0;
  }
  w.touchedPixels.clear();
}

/// Unit vectors across d (orthogonal to it), in kEyeNudges fixed generic directions.
std::vector<glm::dvec3> nudgeDirections(const glm::dvec3& d) {
  const glm::dvec3 a = std::abs(d.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(d, a)), e2 = glm::cross(d, e1);
  std::vector<glm::dvec3> out;
  for (int k = 0; k < tol::kEyeNudges; ++k) {
    const double phi = 0.4142135623730951 + 2 * M_PI * k / tol::kEyeNudges;  // no axis, no simple angle
    out.push_back(std::cos(phi) * e1 + std::sin(phi) * e2);
  }
  return out;
}

}  // namespace

int eyeOcclusionCount(const RayCaster& caster, const glm::dvec3& eye, const Light& light, double diag) {
  // The segment toward the light: to infinity for a directional light, to the light for a point.
  glm::dvec3 d;
  double len;
  if (light.kind == Light::Kind::Directional) {
    d = -glm::normalize(light.v);
    len = std::numeric_limits<double>::infinity();
  } else {
    d = light.v - eye;
    len = glm::length(d);
    d /= len;
  }
  const std::vector<glm::dvec3> across = nudgeDirections(d);
  int count = 0;
  for (int attempt = 0; attempt <= tol::kEyeNudges; ++attempt) {
    const glm::dvec3 o = attempt == 0 ? eye : eye + tol::kEyeNudgeRel * diag * across[attempt - 1];
    const double far = light.kind == Light::Kind::Directional ? len : glm::length(light.v - o);
    const glm::dvec3 dir = light.kind == Light::Kind::Directional ? d : (light.v - o) / far;
    const std::vector<RayHit> hs = caster.hits(o, dir, 0.0, far);
    // Transversal crossings, coincident ones (shared edges, poles, seams) taken once; any such
    // coincidence or a grazing touch makes this try ambiguous.
    bool ambiguous = false;
    count = 0;
    double last = -INFINITY;
    for (const RayHit& h : hs) {
      if (std::abs(h.cosine) < tol::kEyeGrazingCos) {
        ambiguous = true;
        continue;
      }
      if (h.t - last <= tol::kEyeSameHitRel * diag) {
        ambiguous = true;
        continue;
      }
      last = h.t;
      ++count;
    }
    if (!ambiguous) return count;
  }
  return count;  // every try ambiguous: the last one's transversal crossings, coincident ones once
}

std::vector<int> occlusionCounts(const std::vector<ShadowSurface>& shadows, int eyeCount, const View& view,
                                 const VisibleSurface& visible, const CountingOptions& options, RenderStats& stats) {
  const size_t npix = visible.size();
  const VisibleExtent ext = visibleExtent(visible, options.band);
  // Workers take the surfaces one at a time, each adding into its own integer buffer.
  const int nThreads = std::max(1, std::min<int>(options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency()),
                                                  static_cast<int>(shadows.size())));
  std::vector<Worker> workers(nThreads);
  for (Worker& w : workers) {
    w.count.assign(npix, 0);
    w.fragCount.assign(npix, 0);
    w.fragSum.assign(npix, 0);
    w.nearVisible.assign(npix, 0);
  }
  std::atomic<size_t> next{0};
  auto work = [&](Worker& w) {
    for (size_t k; !stopRequested(options.cancel) && (k = next.fetch_add(1)) < shadows.size();)
      countSurface(shadows[k], view, visible, ext, options, w);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < nThreads; ++t) pool.emplace_back(work, std::ref(workers[t]));
  work(workers[0]);
  for (auto& th : pool) th.join();
  // The sum over the workers (integers: independent of the order).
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
  return count;
}

}  // namespace sv::render
