/// \file pull_search.cpp
#include "shadowvol/pull_search.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "shadowvol/parallel_for.h"
#include "shadowvol/tolerances.h"
#include "shadowvol/trim.h"
#include "shadowvol/uv_regions.h"

namespace sv {
namespace {

using tol::kFacing;  // within ±kFacing: edge-on (zero draft), neither plate's
using tol::kGraze;
using tol::kLiftRel;
/// Samples per face at least (a face of tiny area still gets its own points).
constexpr int kMinFaceGrid = 2;
/// The normals of this many largest planar faces join the first pass.
constexpr int kPlaneCandidates = 3;
/// Directions closer than this (1 − |d̂₁·d̂₂|) are one candidate.
constexpr double kSameDirection = 1e-9;


/// Directions in a cap of angular radius r around c (a Fibonacci spiral on the cap).
std::vector<glm::dvec3> capDirections(const glm::dvec3& c, double r, int n) {
  const glm::dvec3 a = std::abs(c.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(c, a)), e2 = glm::cross(c, e1);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<glm::dvec3> out;
  for (int k = 0; k < n; ++k) {
    // Uniform in area on the cap: cos θ from 1 to cos r.
    const double z = 1.0 - (1.0 - std::cos(r)) * (k + 0.5) / n, s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * k;
    out.push_back(glm::normalize(z * c + s * (std::cos(phi) * e1 + std::sin(phi) * e2)));
  }
  return out;
}

/// The outward normals of the k largest planar faces (by their trimmed area; ties by index).
std::vector<glm::dvec3> largestPlaneNormals(const Model& model, int k) {
  std::vector<std::pair<double, int>> planes;
  for (int f = 0; f < static_cast<int>(model.faces.size()); ++f)
    if (model.faces[f].originalType == SurfaceType::Plane) planes.push_back({-trimmedFaceArea(model, f), f});
  std::sort(planes.begin(), planes.end());
  std::vector<glm::dvec3> out;
  for (int i = 0; i < k && i < static_cast<int>(planes.size()); ++i) {
    const BSplineSurface& S = model.faces[planes[i].second].surface;
    const glm::dvec3 n = outwardUnitNormal(model.faces[planes[i].second], 0.5 * (S.u0() + S.u1()), 0.5 * (S.v0() + S.v1()));
    if (glm::length(n) > 0) out.push_back(n);
  }
  return out;
}

}  // namespace

std::vector<glm::dvec3> fibonacciSphere(int n) {
  std::vector<glm::dvec3> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / n, s = std::sqrt(std::max(0.0, 1.0 - z * z));
    out.push_back({s * std::cos(golden * k), s * std::sin(golden * k), z});
  }
  return out;
}

std::vector<SurfaceSample> surfaceSamples(const Model& model, int count, unsigned seed) {
  const int nf = static_cast<int>(model.faces.size());
  std::vector<double> areas(nf, 0.0);
  double total = 0;
  for (int f = 0; f < nf; ++f) total += areas[f] = trimmedFaceArea(model, f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<SurfaceSample> out;
  for (int f = 0; f < nf; ++f) {
    if (!(areas[f] > 0)) continue;
    // A jittered grid over the face's domain, about count · (area share) points inside its trim.
    const Face& face = model.faces[f];
    const BSplineSurface& S = face.surface;
    const TrimRegion trim(face, model);
    const int g = std::max(kMinFaceGrid, static_cast<int>(std::ceil(std::sqrt(count * areas[f] / total))));
    std::vector<SurfaceSample> mine;
    double w = 0;
    for (int i = 0; i < g; ++i)
      for (int j = 0; j < g; ++j) {
        const double u = S.u0() + (S.u1() - S.u0()) * (i + U(rng)) / g, v = S.v0() + (S.v1() - S.v0()) * (j + U(rng)) / g;
        if (!trim.inside({u, v})) continue;
        const double wk = glm::length(S.normal(u, v));
        if (!(wk > 0)) continue;
        mine.push_back({f, u, v, wk});
        w += wk;
      }
    // Weights scaled to the face's exact area (the estimate's total is exact).
    for (SurfaceSample& s : mine) s.weight *= areas[f] / w;
    out.insert(out.end(), mine.begin(), mine.end());
  }
  return out;
}

double undercutEstimate(const Model& model, const RayCaster& rc, const std::vector<SurfaceSample>& samples,
                        const glm::dvec3& dIn) {
  const glm::dvec3 d = glm::normalize(dIn);
  const double lift = kLiftRel * model.box.diagonal();
  auto accept = [](const RayHit& h) { return std::abs(h.cosine) >= kGraze; };
  double a = 0;
  for (const SurfaceSample& s : samples) {
    const Face& face = model.faces[s.face];
    const glm::dvec3 n = outwardUnitNormal(face, s.u, s.v);
    const double c = glm::dot(n, d);
    if (std::abs(c) <= kFacing) continue;  // zero draft, not an undercut
    // Facing d (c < 0) it is reached along d, from the plate on −d's side: the ray towards −d.
    const glm::dvec3 toward = c < 0 ? -d : d;
    const glm::dvec3 p = face.surface.eval(s.u, s.v) + lift * n;
    if (rc.firstHit(p, toward, 0.0, INFINITY, accept)) a += s.weight;
  }
  return a;
}

PullSearchResult searchPullDirections(const Model& model, const RayCaster& rc, const PullSearchOptions& opt) {
  PullSearchResult out;
  const std::vector<SurfaceSample> samples = surfaceSamples(model, opt.samples, opt.seed);
  out.samples = static_cast<int>(samples.size());
  for (const SurfaceSample& s : samples) out.totalArea += s.weight;
  std::vector<PullCandidate> all;
  auto evaluate = [&](const std::vector<glm::dvec3>& dirs, const std::string& stage) {
    std::vector<PullCandidate> c(dirs.size());
    std::atomic<int> done{0};
    std::mutex mu;
    parallelFor(
        static_cast<int>(dirs.size()), opt.threads,
        [&](int k) {
          c[k] = {dirs[k], undercutEstimate(model, rc, samples, dirs[k])};
          if (!opt.progress) return;
          std::lock_guard<std::mutex> lock(mu);
          opt.progress(stage, ++done, static_cast<int>(dirs.size()));
        },
        opt.cancel);
    out.rays += static_cast<long>(dirs.size() * samples.size());
    all.insert(all.end(), c.begin(), c.end());
    return c;
  };
  auto byArea = [](const PullCandidate& a, const PullCandidate& b) {
    if (a.undercutArea != b.undercutArea) return a.undercutArea < b.undercutArea;
    if (a.d.x != b.d.x) return a.d.x < b.d.x;
    if (a.d.y != b.d.y) return a.d.y < b.d.y;
    return a.d.z < b.d.z;
  };

  // Coarse pass: the whole sphere, and the directions a part's design singles out — the axes
  // and the normals of its largest planes, where walls are edge-on (zero draft is no undercut,
  // so the exact axis can beat every direction near it).
  std::vector<glm::dvec3> first = fibonacciSphere(opt.coarseDirections);
  for (const glm::dvec3& a : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)}) first.push_back(a);
  for (const glm::dvec3& n : largestPlaneNormals(model, kPlaneCandidates)) first.push_back(n);
  std::vector<PullCandidate> coarse = evaluate(first, "pull search: sphere");
  std::sort(coarse.begin(), coarse.end(), byArea);
  // Refinement: caps of the coarse spacing's radius around the best.
  const double spacing = std::sqrt(4.0 * M_PI / std::max(1, opt.coarseDirections));
  std::vector<glm::dvec3> caps;
  for (int k = 0; k < opt.keep && k < static_cast<int>(coarse.size()); ++k) {
    const std::vector<glm::dvec3> c = capDirections(coarse[k].d, spacing, opt.refineDirections);
    caps.insert(caps.end(), c.begin(), c.end());
  }
  if (!stopRequested(opt.cancel)) evaluate(caps, "pull search: refining");

  // Ranked, one entry per direction (d and −d are one mould pair: the one kept is the first).
  std::sort(all.begin(), all.end(), byArea);
  for (const PullCandidate& c : all) {
    bool dup = false;
    for (const PullCandidate& r : out.ranked)
      if (1.0 - std::abs(glm::dot(r.d, c.d)) < kSameDirection) dup = true;
    if (!dup) out.ranked.push_back(c);
  }
  return out;
}

}  // namespace sv
