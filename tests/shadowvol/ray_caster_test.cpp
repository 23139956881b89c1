// The exact ray caster against independent oracles: closed-form hits of rational spheres
// (quadratic) and tori (a horizontal ray meets two circles; any ray: the quartic's real roots by
// dense sampling and bisection), Newton from a dense grid on bicubic and high-degree rational
// patches (BSplineSurface::derivs, not the caster's own evaluation), and special rays: through
// poles, along patch borders and corners, tangent (grazing), in a plane.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "analytic_surfaces.h"
#include "shadowvol/ray_caster.h"

namespace {

using glm::dvec3;
using sv::RayCaster;
using sv::RayHit;

sv::Model makeModel(const std::vector<sv::BSplineSurface>& surfaces) {
  sv::Model m;
  for (const auto& s : surfaces) {
    sv::Face f;
    f.surface = s;
    f.solid = 0;
    f.sourceIndex = static_cast<int>(m.faces.size());
    m.faces.push_back(f);
    m.box.add(s.poleBox());
  }
  m.solidCount = 1;
  return m;
}

dvec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  for (;;) {
    const dvec3 v(N(rng), N(rng), N(rng));
    if (glm::length(v) > 1e-3) return glm::normalize(v);
  }
}

/// Real roots of a*t^2 + b*t + c (numerically stable form), ascending.
std::vector<double> quadratic(double a, double b, double c) {
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return {};
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  std::vector<double> r = {q / a, c / q};
  std::sort(r.begin(), r.end());
  return r;
}

/// Each expected point has a hit within tol, and the counts agree.
void expectSameHits(const std::vector<RayHit>& got, const std::vector<dvec3>& want, double tol, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (const dvec3& w : want) {
    double best = INFINITY;
    for (const RayHit& h : got) best = std::min(best, glm::length(h.p - w));
    EXPECT_LE(best, tol) << what;
  }
}

// ---- Sphere --------------------------------------------------------------------------------
struct SphereCase {
  double r = 1.3;
  dvec3 c{0.3, -0.2, 0.1};
  sv::Model model = makeModel({sv::test::sphere(r, c)});
  double diag = model.box.diagonal();
  /// Exact hits of o + t·d with t > 0, and their cosines with the outward normal.
  std::vector<std::pair<double, double>> exact(const dvec3& o, const dvec3& d) const {
    const dvec3 q = o - c;
    std::vector<std::pair<double, double>> out;
    for (double t : quadratic(glm::dot(d, d), 2 * glm::dot(q, d), glm::dot(q, q) - r * r))
      if (t > 0) out.push_back({t, glm::dot(glm::normalize(q + t * d), glm::normalize(d))});
    return out;
  }
};

TEST(RayCaster, SphereRandomRaysMatchTheQuadratic) {
  SphereCase S;
  RayCaster rc(S.model);
  EXPECT_EQ(rc.stats().spans, 8);
  EXPECT_GE(rc.stats().patches, 8);
  std::mt19937 rng(20261219);
  std::uniform_real_distribution<double> U(-1, 1);
  int compared = 0, hitsSeen = 0;
  for (int k = 0; k < 3000; ++k) {
    const dvec3 o = S.c + 2.5 * S.r * dvec3(U(rng), U(rng), U(rng));
    const dvec3 target = S.c + 1.2 * S.r * dvec3(U(rng), U(rng), U(rng));
    const dvec3 d = (target - o) * (0.5 + 0.5 * (U(rng) + 1));  // not unit length
    const auto ex = S.exact(o, d);
    bool grazing = false;
    for (const auto& e : ex) grazing = grazing || std::abs(e.second) < 1e-4;
    if (grazing) continue;
    const auto hs = rc.hits(o, d, 0, INFINITY);
    ASSERT_EQ(hs.size(), ex.size()) << "ray " << k;
    for (size_t i = 0; i < ex.size(); ++i) {
      EXPECT_LE(glm::length(hs[i].p - (o + ex[i].first * d)), 1e-12 * S.diag) << "ray " << k;
      EXPECT_NEAR(hs[i].t, ex[i].first, 1e-12 * S.diag / glm::length(d));
      EXPECT_NEAR(hs[i].cosine, ex[i].second, 1e-9);
      EXPECT_EQ(hs[i].face, 0);
    }
    const auto first = rc.firstHit(o, d, 0, INFINITY);
    ASSERT_EQ(first.has_value(), !ex.empty());
    if (first) {
      EXPECT_EQ(first->t, hs.front().t);
    }
    ++compared;
    hitsSeen += static_cast<int>(hs.size());
  }
  EXPECT_GT(compared, 2900);
  EXPECT_GT(hitsSeen, 1000);
}

TEST(RayCaster, SphereRaysThroughPolesBordersAndCorners) {
  SphereCase S;
  RayCaster rc(S.model);
  const double r = S.r;
  struct Ray {
    dvec3 o, d;
    const char* name;
  };
  const std::vector<Ray> rays = {
      {S.c + dvec3(0, 0, -3 * r), dvec3(0, 0, 1), "through both poles"},
      {S.c + dvec3(0, 0, 3 * r), dvec3(0, 0, -0.5), "through both poles, downwards"},
      {S.c + dvec3(0, -3 * r, 0), dvec3(0, 1, 0), "equator at u-knots: patch corners"},
      {S.c + dvec3(-3 * r, 0, 0), dvec3(1, 0, 0), "equator through the seam"},
      {S.c + dvec3(0, -3 * r, 0.2), dvec3(0, 1, 0), "along the u = 0.25/0.75 border plane"},
      {S.c + dvec3(0.4, -0.3, -3 * r), dvec3(0, 0, 1), "crossing the equator knot line"},
      {S.c + dvec3(0.5, 0, -3 * r), dvec3(0, 0, 1), "in the seam's plane"},
  };
  for (const Ray& ray : rays) {
    std::vector<dvec3> want;
    for (const auto& e : S.exact(ray.o, ray.d)) want.push_back(ray.o + e.first * ray.d);
    const auto hs = rc.hits(ray.o, ray.d, 0, INFINITY);
    expectSameHits(hs, want, 1e-12 * S.diag, ray.name);
    for (const auto& h : hs) EXPECT_GT(std::abs(h.cosine), 0.1) << ray.name;  // poles: the limit normal
  }
}

TEST(RayCaster, SphereGrazingRaysReturnAtMostTheTouch) {
  SphereCase S;
  RayCaster rc(S.model);
  std::mt19937 rng(7);
  int touches = 0;
  for (int k = 0; k < 200; ++k) {
    const dvec3 n = randomUnit(rng);
    dvec3 d = glm::normalize(glm::cross(n, randomUnit(rng)));
    const dvec3 q = S.c + S.r * n;  // tangent point
    const dvec3 o = q - 2.0 * S.r * d;
    const auto hs = rc.hits(o, d, 0, INFINITY);
    ASSERT_LE(hs.size(), 2u) << k;
    for (const auto& h : hs) {
      EXPECT_LE(glm::length(h.p - q), 1e-6 * S.diag) << k;
      EXPECT_LT(std::abs(h.cosine), 1e-3) << k;
    }
    if (!hs.empty()) ++touches;
    // A ray just outside misses; just inside gives two hits of small cosine near q.
    EXPECT_TRUE(rc.hits(o + 1e-6 * S.r * n, d, 0, INFINITY).empty()) << k;
    const auto in = rc.hits(o - 1e-6 * S.r * n, d, 0, INFINITY);
    EXPECT_EQ(in.size(), 2u) << k;
  }
  std::printf("grazing: %d of 200 exact tangent rays report the touch\n", touches);
}

TEST(RayCaster, InsideSolidOfASphere) {
  SphereCase S;
  RayCaster rc(S.model);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 500; ++k) {
    const dvec3 p = S.c + 1.5 * S.r * dvec3(U(rng), U(rng), U(rng));
    const double dist = glm::length(p - S.c) - S.r;
    if (std::abs(dist) < 1e-6) continue;
    EXPECT_EQ(rc.insideSolid(p), dist < 0) << k;
  }
  EXPECT_TRUE(rc.insideSolid(S.c));  // the centre: axis rays would pass the poles
}

// ---- Torus ---------------------------------------------------------------------------------
struct TorusCase {
  double R = 2, r = 0.5;
  dvec3 c{0.1, 0.2, -0.3};
  sv::Model model = makeModel({sv::test::torus(R, r, c)});
  double diag = model.box.diagonal();
  /// Real roots t of the quartic (|q|² + R² − r²)² − 4R²(qx² + qy²), q = o − c + t·d, on [0, T],
  /// by dense sign sampling and bisection (an oracle independent of the caster).
  std::vector<double> roots(const dvec3& o, const dvec3& d, double T) const {
    auto Q = [&](double t) {
      const dvec3 q = o - c + t * d;
      const double a = glm::dot(q, q) + R * R - r * r;
      return a * a - 4 * R * R * (q.x * q.x + q.y * q.y);
    };
    std::vector<double> out;
    const int n = 20000;
    double t0 = 0, q0 = Q(0);
    for (int i = 1; i <= n; ++i) {
      const double t1 = T * i / n, q1 = Q(t1);
      if ((q0 < 0) != (q1 < 0)) {
        double a = t0, b = t1, qa = q0;
        for (int it = 0; it < 200 && b - a > 0; ++it) {
          const double m = 0.5 * (a + b);
          if (m <= a || m >= b) break;
          const double qm = Q(m);
          if ((qm < 0) == (qa < 0)) a = m, qa = qm;
          else b = m;
        }
        out.push_back(0.5 * (a + b));
      }
      t0 = t1, q0 = q1;
    }
    return out;
  }
};

TEST(RayCaster, TorusHorizontalRaysMeetTwoCircles) {
  TorusCase T;
  RayCaster rc(T.model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  int fours = 0;
  for (int k = 0; k < 1000; ++k) {
    const double z = 0.95 * T.r * U(rng), ang = M_PI * U(rng);
    const dvec3 d(std::cos(ang), std::sin(ang), 0);
    const dvec3 side(-d.y, d.x, 0);
    const double off = 2.6 * U(rng);
    const dvec3 o = T.c + dvec3(0, 0, z) + off * side - 4.0 * d;
    // Circles of radius R ± sqrt(r² − z²) about the axis in the plane of the ray.
    std::vector<double> ts;
    const double h = std::sqrt(T.r * T.r - z * z);
    bool grazing = false;
    for (double rho : {T.R - h, T.R + h}) {
      const dvec3 q = o - T.c;
      const double b = q.x * d.x + q.y * d.y, cc = q.x * q.x + q.y * q.y - rho * rho;
      if (b * b - cc >= 0 && b * b - cc < 1e-6) grazing = true;
      for (double t : quadratic(1, 2 * b, cc))
        if (t > 0) ts.push_back(t);
    }
    if (grazing || std::abs(z) > 0.9 * T.r) continue;
    std::sort(ts.begin(), ts.end());
    std::vector<dvec3> want;
    for (double t : ts) want.push_back(o + t * d);
    expectSameHits(rc.hits(o, d, 0, INFINITY), want, 1e-12 * T.diag, "torus ray " + std::to_string(k));
    if (ts.size() == 4) ++fours;
  }
  EXPECT_GT(fours, 100);
}

TEST(RayCaster, TorusRandomRaysMatchTheQuartic) {
  TorusCase T;
  RayCaster rc(T.model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  int compared = 0;
  for (int k = 0; k < 600; ++k) {
    const dvec3 o = T.c + 4.0 * dvec3(U(rng), U(rng), U(rng));
    const dvec3 target = T.c + dvec3(2.5 * U(rng), 2.5 * U(rng), 0.6 * U(rng));
    const dvec3 d = glm::normalize(target - o);
    const auto ts = T.roots(o, d, 12.0);
    const auto hs = rc.hits(o, d, 0, 12.0);
    // Skip near-tangent rays (close roots or small cosine): the sampling oracle may merge them.
    bool skip = false;
    for (size_t i = 0; i + 1 < ts.size(); ++i) skip = skip || ts[i + 1] - ts[i] < 1e-3;
    for (const auto& h : hs) skip = skip || std::abs(h.cosine) < 1e-3;
    if (skip) continue;
    std::vector<dvec3> want;
    for (double t : ts) want.push_back(o + t * d);
    // Bisection to rounding on the quartic: its root is accurate to ~1e-14 of its scale.
    expectSameHits(hs, want, 1e-12 * T.diag, "torus random ray " + std::to_string(k));
    ++compared;
  }
  EXPECT_GT(compared, 500);
}

// ---- Free-form patches: dense Newton from a grid ---------------------------------------------
/// Every root of the ray with s by Newton from a g×g grid on (u, v) (BSplineSurface::derivs).
std::vector<dvec3> gridNewtonHits(const sv::BSplineSurface& s, const dvec3& o, const dvec3& d, double diag,
                                  std::vector<double>* cosines) {
  const dvec3 dn = glm::normalize(d);
  const dvec3 a1 = glm::normalize(glm::cross(dn, std::abs(dn.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
  const dvec3 a2 = glm::cross(dn, a1);
  std::vector<dvec3> out;
  const int g = 24;
  for (int i = 0; i <= g; ++i)
    for (int j = 0; j <= g; ++j) {
      double u = s.u0() + (s.u1() - s.u0()) * i / g, v = s.v0() + (s.v1() - s.v0()) * j / g;
      bool ok = false;
      for (int it = 0; it < 50; ++it) {
        const sv::SurfaceDerivs D = s.derivs(u, v);
        const double f1 = glm::dot(a1, D.S - o), f2 = glm::dot(a2, D.S - o);
        const double j11 = glm::dot(a1, D.Su), j12 = glm::dot(a1, D.Sv), j21 = glm::dot(a2, D.Su), j22 = glm::dot(a2, D.Sv);
        const double det = j11 * j22 - j12 * j21;
        if (std::abs(det) < 1e-300) break;
        const double du = (j22 * f1 - j12 * f2) / det, dv = (j11 * f2 - j21 * f1) / det;
        u -= du, v -= dv;
        if (u < s.u0() - 0.5 || u > s.u1() + 0.5 || v < s.v0() - 0.5 || v > s.v1() + 0.5) break;
        if (std::abs(du) + std::abs(dv) < 1e-15 * (s.u1() - s.u0() + s.v1() - s.v0())) {
          ok = std::abs(f1) + std::abs(f2) < 1e-12 * diag;
          break;
        }
      }
      if (!ok || u < s.u0() || u > s.u1() || v < s.v0() || v > s.v1()) continue;
      const sv::SurfaceDerivs D = s.derivs(u, v);
      if (glm::dot(D.S - o, d) <= 0) continue;
      bool dup = false;
      for (const dvec3& p : out) dup = dup || glm::length(p - D.S) < 1e-8 * diag;
      if (!dup) {
        out.push_back(D.S);
        if (cosines) cosines->push_back(glm::dot(glm::normalize(glm::cross(D.Su, D.Sv)), dn));
      }
    }
  return out;
}

sv::BSplineSurface randomPatch(std::mt19937& rng, int p, int q, int spansU, int spansV, bool rational) {
  std::uniform_real_distribution<double> U(-1, 1);
  auto knots = [](int deg, int spans) {
    std::vector<double> k(deg + 1, 0.0);
    for (int i = 1; i < spans; ++i) k.push_back(double(i) / spans);
    k.insert(k.end(), deg + 1, 1.0);
    return k;
  };
  const int nu = p + spansU, nv = q + spansV;
  std::vector<dvec3> pts;
  std::vector<double> w;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      pts.push_back(dvec3(double(i) / (nu - 1), double(j) / (nv - 1), 0.3 * U(rng)) + 0.05 * dvec3(U(rng), U(rng), 0));
      w.push_back(rational ? std::exp(0.7 * U(rng)) : 1.0);
    }
  return sv::BSplineSurface::fromPoles(p, q, knots(p, spansU), knots(q, spansV), nu, nv, pts, w);
}

void checkAgainstGridNewton(const sv::BSplineSurface& s, unsigned seed, int rays, const char* name) {
  const sv::Model model = makeModel({s});
  RayCaster rc(model);
  const double diag = model.box.diagonal();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  int compared = 0, hitsSeen = 0;
  for (int k = 0; k < rays; ++k) {
    const dvec3 o = dvec3(0.5, 0.5, 0) + dvec3(1.5 * U(rng), 1.5 * U(rng), 1.5 + U(rng));
    const dvec3 target(0.5 + 0.55 * U(rng), 0.5 + 0.55 * U(rng), 0.3 * U(rng));
    const dvec3 d = target - o;
    std::vector<double> cosines;
    const auto want = gridNewtonHits(s, o, d, diag, &cosines);
    const auto hs = rc.hits(o, d, 0, INFINITY);
    bool skip = false;
    for (double c : cosines) skip = skip || std::abs(c) < 1e-3;
    for (const auto& h : hs) skip = skip || std::abs(h.cosine) < 1e-3;
    if (skip) continue;
    expectSameHits(hs, want, 1e-12 * diag, std::string(name) + " ray " + std::to_string(k));
    ++compared;
    hitsSeen += static_cast<int>(hs.size());
  }
  EXPECT_GT(compared, rays * 9 / 10) << name;
  EXPECT_GT(hitsSeen, rays / 3) << name;
}

TEST(RayCaster, BicubicPatchesMatchGridNewton) {
  std::mt19937 rng(101);
  for (int m = 0; m < 4; ++m) checkAgainstGridNewton(randomPatch(rng, 3, 3, 2, 3, false), 1000 + m, 150, "bicubic");
}

TEST(RayCaster, RationalHighDegreePatchesMatchGridNewton) {
  std::mt19937 rng(202);
  checkAgainstGridNewton(randomPatch(rng, 5, 4, 2, 1, true), 1, 150, "rational 5x4");
  checkAgainstGridNewton(randomPatch(rng, 9, 7, 1, 1, true), 2, 100, "rational 9x7");
  checkAgainstGridNewton(randomPatch(rng, 15, 15, 1, 1, true), 3, 60, "rational 15x15");
}

// ---- Planes --------------------------------------------------------------------------------
sv::BSplineSurface square(double z) {
  return sv::BSplineSurface::fromPoles(1, 1, {0, 0, 0.5, 1, 1}, {0, 0, 1, 1}, 3, 2,
                                       {dvec3(0, 0, z), dvec3(0, 1, z), dvec3(0.5, 0, z), dvec3(0.5, 1, z), dvec3(1, 0, z),
                                        dvec3(1, 1, z)});
}

TEST(RayCaster, RayAlongAPlaneHasNoHit) {
  const sv::Model model = makeModel({square(0.25)});
  RayCaster rc(model);
  EXPECT_TRUE(rc.hits(dvec3(-1, 0.3, 0.25), dvec3(1, 0, 0), 0, INFINITY).empty());
  EXPECT_TRUE(rc.hits(dvec3(-1, -1, 0.25), dvec3(1, 1.3, 0), 0, INFINITY).empty());
  EXPECT_FALSE(rc.firstHit(dvec3(-1, 0.5, 0.25), dvec3(1, 0, 0), 0, INFINITY));
  // Transversal: one hit, also on the inner patch border u = 0.5 (found by both patches once).
  for (double x : {0.3, 0.5, 0.0, 1.0}) {
    const auto hs = rc.hits(dvec3(x, 0.4, 1), dvec3(0, 0.05, -1), 0, INFINITY);
    ASSERT_EQ(hs.size(), 1u) << x;
    EXPECT_NEAR(hs[0].p.z, 0.25, 1e-15);
    EXPECT_NEAR(hs[0].p.x, x, 1e-15);
    EXPECT_NEAR(hs[0].cosine, -1 / std::sqrt(1 + 0.0025), 1e-12);
  }
  // Reversed face: the cosine flips.
  sv::Model rev = model;
  rev.faces[0].reversed = true;
  RayCaster rr(rev);
  const auto h = rr.firstHit(dvec3(0.3, 0.4, 1), dvec3(0, 0, -2), 0, INFINITY);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->cosine, 1.0, 1e-15);
  EXPECT_NEAR(h->t, 0.375, 1e-15);
}

TEST(RayCaster, FirstHitPicksTheNearestFaceAndHonoursAccept) {
  std::vector<sv::BSplineSurface> faces;
  for (int k = 0; k < 20; ++k) faces.push_back(square(0.05 * k));
  const sv::Model model = makeModel(faces);
  RayCaster rc(model);
  const auto h = rc.firstHit(dvec3(0.3, 0.3, 2), dvec3(0, 0, -1), 0, INFINITY);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->face, 19);
  const auto odd = rc.firstHit(dvec3(0.3, 0.3, 2), dvec3(0, 0, -1), 0, INFINITY, [](const RayHit& x) { return x.face % 2 == 0; });
  ASSERT_TRUE(odd);
  EXPECT_EQ(odd->face, 18);
  EXPECT_EQ(rc.hits(dvec3(0.3, 0.3, 2), dvec3(0, 0, -1), 0, INFINITY).size(), 20u);
  EXPECT_EQ(rc.hits(dvec3(0.3, 0.3, 2), dvec3(0, 0, -1), 1.0, 1.5).size(), 9u);  // z in (0.5, 1): 0.55 .. 0.95
}

TEST(RayCaster, ConcurrentQueriesAgree) {
  const TorusCase T;
  RayCaster rc(T.model);
  std::vector<dvec3> os, ds;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 400; ++k) os.push_back(4.0 * dvec3(U(rng), U(rng), U(rng))), ds.push_back(-os.back() + dvec3(U(rng), U(rng), 0.2 * U(rng)));
  std::vector<double> a(400), b(400);
  auto run = [&](std::vector<double>& out) {
    for (int k = 0; k < 400; ++k) {
      const auto h = rc.firstHit(os[k], ds[k], 0, INFINITY);
      out[k] = h ? h->t : -1;
    }
  };
  std::thread t1(run, std::ref(a)), t2(run, std::ref(b));
  t1.join(), t2.join();
  EXPECT_EQ(a, b);
}

}  // namespace
