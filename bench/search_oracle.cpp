// sv_search_oracle: the oracle of `access --search` (issue #16): the undercut area of the mould
// pair (d, −d) for every one of N Fibonacci directions of the sphere (default 4,000), each
// evaluated on its own by the tests' mesh oracle (tests/access/mesh_oracle.h: area-weighted
// stratified samples of every face classified by the definition on a BRepMesh triangulation of
// the part with a ray hierarchy of its own — independent of the product's ray caster), then the
// direction `access --search` chose (read from its report) evaluated by the same oracle.
//
// A point is undercut for (d, −d) when it faces one of them and is hidden from it along the
// pull (an edge-on point, n·d = 0, is zero draft, not undercut); the two facings are disjoint,
// so a face's undercut area is A·(f(d) − a(d) + f(−d) − a(−d)), f(·) the fraction of its samples
// facing the direction and a(·) the accessible fraction, both on the same weighted samples. The search passes when its direction's undercut is within
// `--bar` (default 1 %) of the part's area of the least undercut over the N directions.
//
// Usage: sv_search_oracle PART.step SEARCH_REPORT.json [--directions N] [--grid G] [--bar F]
//   (SEARCH_REPORT.json: `shadowvol access PART.step --search -o OUT.step --report R.json`)
// Prints one line per part: oracle best direction and undercut, the search's direction and its
// undercut (both as fractions of the total area), the gap, PASS/FAIL, and the time taken.
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mesh_oracle.h"
#include "shadowvol/pull_search.h"
#include "step_loading.h"

namespace {

struct Undercut {
  double area = 0, total = 0;
};

/// Undercut of (d, −d) by the oracle: Σ_f A_f (f_f(d) − a_f(d) + f_f(−d) − a_f(−d)), A_f from
/// the samples' weights.
Undercut undercutOf(sv::test::FaceSampler& sampler, sv::test::MeshOracle& mesh, const std::vector<double>& faceArea,
                    const glm::dvec3& d, int grid) {
  const glm::dvec3 u = glm::normalize(d);
  const std::vector<sv::test::OracleFace> plus = mesh.run(gp_Dir(u.x, u.y, u.z), grid, grid, 1.0);
  const std::vector<sv::test::OracleFace> minus = mesh.run(gp_Dir(-u.x, -u.y, -u.z), grid, grid, 1.0);
  Undercut c;
  for (size_t f = 0; f < faceArea.size(); ++f) {
    c.total += faceArea[f];
    if (!(faceArea[f] > 0)) continue;
    double facePlus = 0, faceMinus = 0;
    for (const sv::test::FaceSample& s : sampler.samples(f, grid).samples) {
      const double nd = s.n.X() * u.x + s.n.Y() * u.y + s.n.Z() * u.z;
      if (nd < -sv::test::kFacing) facePlus += s.w;
      else if (nd > sv::test::kFacing) faceMinus += s.w;
    }
    const double hidden = facePlus / faceArea[f] - plus[f].fraction + faceMinus / faceArea[f] - minus[f].fraction;
    c.area += faceArea[f] * std::max(0.0, hidden);
  }
  return c;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: sv_search_oracle PART.step SEARCH_REPORT.json [--directions N] [--grid G] [--bar F]\n");
    return 2;
  }
  int directions = 4000, grid = 24;
  double bar = 0.01;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--directions") directions = std::atoi(argv[i + 1]);
    else if (a == "--grid") grid = std::atoi(argv[i + 1]);
    else if (a == "--bar") bar = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "sv_search_oracle: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::ifstream in(argv[2]);
  if (!in) {
    std::fprintf(stderr, "sv_search_oracle: %s: cannot open the search report\n", argv[2]);
    return 2;
  }
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (report.is_discarded() || !report.contains("direction")) {
    std::fprintf(stderr, "sv_search_oracle: %s: not an access --search report\n", argv[2]);
    return 2;
  }
  const glm::dvec3 chosen(report["direction"][0].get<double>(), report["direction"][1].get<double>(),
                          report["direction"][2].get<double>());
  const auto t0 = std::chrono::steady_clock::now();
  const sv::occ::detail::LoadedStep loaded = sv::occ::detail::loadStep(argv[1], {});
  if (loaded.status != sv::occ::ReadStatus::Ok) {
    std::fprintf(stderr, "sv_search_oracle: %s: %s\n", argv[1], loaded.message.c_str());
    return 3;
  }
  sv::test::FaceSampler sampler(loaded.shape, 12345u);
  sv::test::MeshOracle::Options mo;
  // The bar is 1 % of the part: the mesh's ambiguous few are left to it, not re-tested with
  // OpenCASCADE's intersector (at ~3 ms a ray, the teapot's grazing samples took 3 s a direction).
  mo.occtRetest = false;
  mo.grazing = false;
  sv::test::MeshOracle mesh(sampler, mo);
  std::vector<double> faceArea(sampler.size(), 0.0);
  for (size_t f = 0; f < sampler.size(); ++f)
    for (const sv::test::FaceSample& s : sampler.samples(f, grid).samples) faceArea[f] += s.w;

  // Step 1: every Fibonacci direction, one by one.
  const std::vector<glm::dvec3> dirs = sv::fibonacciSphere(directions);
  Undercut best;
  best.area = INFINITY;
  glm::dvec3 bestDir(0, 0, 1);
  for (size_t k = 0; k < dirs.size(); ++k) {
    const Undercut c = undercutOf(sampler, mesh, faceArea, dirs[k], grid);
    if (c.area < best.area) best = c, bestDir = dirs[k];
    if (k % 500 == 499) std::fprintf(stderr, "  %zu / %zu directions (%.0f s)\n", k + 1, dirs.size(), seconds(t0));
  }
  // Step 2: the search's own direction by the same oracle.
  const Undercut mine = undercutOf(sampler, mesh, faceArea, chosen, grid);
  const double gap = (mine.area - best.area) / best.total;
  std::printf("%s: oracle best (%.4f,%.4f,%.4f) undercut %.5f; search (%.4f,%.4f,%.4f) undercut %.5f; gap %+.5f of the "
              "area: %s (%d directions, grid %d, %.0f s)\n",
              argv[1], bestDir.x, bestDir.y, bestDir.z, best.area / best.total, chosen.x, chosen.y, chosen.z,
              mine.area / mine.total, gap, gap <= bar ? "PASS" : "FAIL", directions, grid, seconds(t0));
  return gap <= bar ? 0 : 1;
}
