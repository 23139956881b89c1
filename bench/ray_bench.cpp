// sv_ray_bench: first hits of the same seeded rays (from a sphere of radius diag about the box
// centre towards uniform points of the model's box) with shadowvol's exact RayCaster::firstHit
// and with OpenCASCADE's IntCurvesFace_ShapeIntersector (Perform, then the least WParameter) on
// the same STEP file, per model: rays per second of each, their ratio, the largest distance
// between the two first hits relative to the diagonal, and the rays where only one of them hits.
// Usage: sv_ray_bench [rays per model = 2000] [STEP files... (default: samples and real parts)]
//
// sv_ray_bench --contour [rays per model = 2000] [STEP files...]: contour-like rays, as
// accessibility casts them (rulings of silhouettes and edges): from points of the faces (uniform
// in (u, v), kept inside the trim) offset by 1e-9·diag (even rays) or 1e-5·diag (odd rays) along
// the outward normal, in the direction tangent to the face there (the projection of the fixed
// direction (0.3, 0.5, −0.8) onto the tangent plane); firstHit on (−1e-9·diag, ∞) as
// ContourTracer calls it. Prints rays/s per offset and a checksum of the first hits; with
// SV_RAY_BENCH_DUMP=dir the hits (face, t, u, v per ray) go to dir/<model>.hits for comparing
// two builds exactly.
#include <BRepBndLib.hxx>
#include <Bnd_Box.hxx>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"
#include "occt_rays.h"
#include "shadowvol/ray_caster.h"
#include "shadowvol/trim.h"
#include "shared_step_dir.h"
#include "step_loading.h"

namespace fs = std::filesystem;

namespace {

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

struct Ray {
  glm::dvec3 o, d;
};

/// n contour-like rays on the faces of `model` (see the file comment); deterministic.
std::vector<Ray> contourRays(const sv::Model& model, int n) {
  std::vector<Ray> rays;
  if (model.faces.empty()) return rays;
  std::vector<sv::TrimRegion> trims;
  trims.reserve(model.faces.size());
  for (const auto& f : model.faces) trims.emplace_back(f, model);
  const double diag = model.box.diagonal();
  const glm::dvec3 g = glm::normalize(glm::dvec3(0.3, 0.5, -0.8));
  unsigned long long state = 0x9E3779B97F4A7C15ull;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  for (long attempt = 0; static_cast<int>(rays.size()) < n && attempt < 200L * n; ++attempt) {
    const size_t fi = static_cast<size_t>(uniform() * model.faces.size()) % model.faces.size();
    const sv::Face& f = model.faces[fi];
    const sv::BSplineSurface& s = f.surface;
    const glm::dvec2 uv(s.u0() + uniform() * (s.u1() - s.u0()), s.v0() + uniform() * (s.v1() - s.v0()));
    if (!trims[fi].inside(uv)) continue;
    glm::dvec3 nrm = s.normal(uv.x, uv.y);
    if (!(glm::length(nrm) > 0)) continue;
    nrm = glm::normalize(nrm) * (f.reversed ? -1.0 : 1.0);
    const glm::dvec3 d = g - glm::dot(g, nrm) * nrm;
    if (!(glm::length(d) > 1e-3)) continue;
    const double off = (rays.size() % 2 == 0 ? 1e-9 : 1e-5) * diag;
    rays.push_back({s.eval(uv.x, uv.y) + off * nrm, glm::normalize(d)});
  }
  return rays;
}

/// The contour-like mode: rays/s per offset, a checksum, optionally the hits dumped.
void contourBench(const std::vector<std::string>& files, int n) {
  std::printf("| model | faces | patches | rays | rays/s (1e-9 diag) | rays/s (1e-5 diag) | rays/s (all) | hits | checksum |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  const char* dump = std::getenv("SV_RAY_BENCH_DUMP");
  for (const auto& path : files) {
    const std::string name = fs::path(path).filename().string();
    const sv::occ::ReadResult rr = sv::occ::readStep(path);
    if (!sv::occ::hasModel(rr.status)) {
      std::printf("| %s | not read: %s | | | | | | | |\n", name.c_str(), rr.message.c_str());
      continue;
    }
    const sv::Model& model = rr.model;
    const double diag = model.box.diagonal();
    const sv::RayCaster rc(model);
    const auto rays = contourRays(model, n);
    std::vector<std::optional<sv::RayHit>> hit(rays.size());
    double rate[2] = {0, 0};
    for (int parity = 0; parity < 2; ++parity) {
      long done = 0;
      const auto t0 = std::chrono::steady_clock::now();
      do {
        for (size_t k = parity; k < rays.size(); k += 2) hit[k] = rc.firstHit(rays[k].o, rays[k].d, -1e-9 * diag, INFINITY);
        done += static_cast<long>((rays.size() + 1 - parity) / 2);
      } while (seconds(t0) < 0.3);
      rate[parity] = done / seconds(t0);
    }
    int hits = 0;
    double checksum = 0;
    FILE* out = nullptr;
    if (dump) out = std::fopen((std::string(dump) + "/" + name + ".hits").c_str(), "w");
    for (size_t k = 0; k < rays.size(); ++k) {
      if (hit[k]) ++hits, checksum += hit[k]->t / diag + hit[k]->face;
      if (out) {
        if (hit[k]) std::fprintf(out, "%zu %d %.17g %.17g %.17g\n", k, hit[k]->face, hit[k]->t, hit[k]->uv.x, hit[k]->uv.y);
        else std::fprintf(out, "%zu -1\n", k);
      }
    }
    if (out) std::fclose(out);
    const double all = 2.0 / (1.0 / std::max(rate[0], 1e-300) + 1.0 / std::max(rate[1], 1e-300));
    std::printf("| %s | %zu | %ld | %zu | %.4g | %.4g | %.4g | %d | %.12g |\n", name.c_str(), model.faces.size(), rc.stats().patches,
                rays.size(), rate[0], rate[1], all, hits, checksum);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int n = 2000;
  bool contour = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--contour") contour = true;
    else if (files.empty() && !a.empty() && std::all_of(a.begin(), a.end(), ::isdigit)) n = std::max(1, std::stoi(a));
    else files.push_back(a);
  }
  if (files.empty()) {
    files = sv::test::stepFiles(SV_SAMPLES_DIR);
    for (const auto& f : sv::test::sharedStepFiles()) files.push_back(f);
  }
  if (contour) {
    contourBench(files, n);
    return 0;
  }
  std::printf("| model | faces | patches | build ms | rays | ours rays/s | OCCT rays/s | ratio | max disagreement / diag | first hits differ > 1e-9 diag | one-sided |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& path : files) {
    const std::string name = fs::path(path).filename().string();
    const sv::occ::ReadResult rr = sv::occ::readStep(path);
    if (!sv::occ::hasModel(rr.status)) {
      std::printf("| %s | not read: %s | | | | | | | | | |\n", name.c_str(), rr.message.c_str());
      continue;
    }
    const auto loaded = sv::occ::detail::loadStep(path, {});
    const sv::Model& model = rr.model;
    const double diag = model.box.diagonal();
    const sv::RayCaster rc(model);
    if (std::getenv("SV_RAY_BENCH_FACES"))
      for (const auto& f : model.faces)
        std::fprintf(stderr, "%s face %d: %s degree %dx%d poles %dx%d rational %d loops %zu\n", name.c_str(), f.sourceIndex,
                     sv::toString(f.originalType), f.surface.degreeU, f.surface.degreeV, f.surface.nu, f.surface.nv,
                     int(f.surface.rational), f.loops.size());
    IntCurvesFace_ShapeIntersector inter;
    inter.Load(loaded.shape, 1e-7 * diag);
    const auto rays = sv::test::raysThroughBox(model.box.lo, model.box.hi, n, 777u);

    // Ours: repeated until at least 0.3 s for a stable rate.
    std::vector<std::optional<sv::RayHit>> ours(rays.size());
    long done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    do {
      for (size_t k = 0; k < rays.size(); ++k) ours[k] = rc.firstHit(rays[k].o, rays[k].d, 0, INFINITY);
      done += static_cast<long>(rays.size());
    } while (seconds(t0) < 0.3);
    const double oursRate = done / seconds(t0);

    // OCCT: once over the same rays.
    std::vector<glm::dvec3> occt(rays.size());
    std::vector<char> occtHit(rays.size());
    const auto t1 = std::chrono::steady_clock::now();
    for (size_t k = 0; k < rays.size(); ++k) occtHit[k] = sv::test::occtFirstHit(inter, rays[k], occt[k]);
    const double occtRate = rays.size() / seconds(t1);

    double maxDev = 0;
    int oneSided = 0, differ = 0;
    for (size_t k = 0; k < rays.size(); ++k) {
      if (bool(ours[k]) != bool(occtHit[k])) {
        ++oneSided;
      } else if (ours[k]) {
        const double dev = glm::length(ours[k]->p - occt[k]) / diag;
        maxDev = std::max(maxDev, dev);
        if (dev > 1e-9) {
          ++differ;
          if (std::getenv("SV_RAY_BENCH_DIFF"))
            std::fprintf(stderr, "%s ray %zu: ours t %.12g face %d cos %.3g, OCCT t %.12g\n", name.c_str(), k, ours[k]->t,
                         model.faces[ours[k]->face].sourceIndex, ours[k]->cosine, glm::dot(occt[k] - rays[k].o, rays[k].d));
        }
      }
    }
    std::printf("| %s | %zu | %ld | %.1f | %zu | %.4g | %.4g | %.0f | %.2g | %d | %d |\n", name.c_str(), model.faces.size(),
                rc.stats().patches, rc.stats().buildMs, rays.size(), oursRate, occtRate, oursRate / occtRate, maxDev, differ, oneSided);
    std::fflush(stdout);
  }
  return 0;
}
