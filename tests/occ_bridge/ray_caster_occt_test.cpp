// The exact ray caster against OpenCASCADE's IntCurvesFace_ShapeIntersector on the same STEP
// files (the bridge's healed shape: face indices are Face::sourceIndex). Every OCCT hit with
// |cosine| > 1e-3 and farther than 1e-6·diag from its face's edges (and farther than the edge's
// own tolerance, BRep_Tool::Tolerance, within which OCCT's classification is ambiguous: one hit
// of wrenchnut.stp lies 1e-6..1e-4 diag from an edge, inside for OCCT, outside the pcurves) must
// be found by ours on the same face within 1e-9·diag, and vice versa; the excluded grazing and
// near-boundary hits are counted and printed. SV_RAY_OCCT_RAYS (2000) and SV_RAY_OCCT_SEED set the
// rays; SV_RAY_DEBUG prints diagnostics of disagreements.
#include <BRepBndLib.hxx>
#include <Bnd_Box.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <TopoDS_Solid.hxx>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "occ_bridge/step_reader.h"
#include "occt_rays.h"
#include "shadowvol/ray_caster.h"
#include "shadowvol/trim.h"
#include "shared_step_dir.h"
#include "step_loading.h"

namespace {

namespace fs = std::filesystem;

constexpr double kGrazingCos = 1e-3;  ///< hits below this |cosine| are left out
constexpr double kBoundaryRel = 1e-6; ///< hits this near a face edge (× diag) are left out
constexpr double kMatchRel = 1e-9;    ///< matched hits agree within this (× diag)

int rayCount() {
  const char* e = std::getenv("SV_RAY_OCCT_RAYS");
  return e ? std::max(1, std::atoi(e)) : 2000;
}

void compareOnFile(const std::string& path) {
  SCOPED_TRACE(path);
  const sv::occ::ReadResult rr = sv::occ::readStep(path);
  if (!sv::occ::hasModel(rr.status)) {
    std::printf("%s: not read (%s), skipped\n", path.c_str(), rr.message.c_str());
    return;
  }
  const sv::Model& model = rr.model;
  const auto loaded = sv::occ::detail::loadStep(path, {});
  ASSERT_EQ(loaded.status, sv::occ::ReadStatus::Ok) << loaded.message;
  const sv::test::OcctFaces faces(loaded.shape);
  const double diag = model.box.diagonal();
  sv::RayCaster rc(model);
  IntCurvesFace_ShapeIntersector inter;
  inter.Load(loaded.shape, 1e-7 * diag);
  // Our face of each explorer index (−1: a face the bridge could not convert).
  std::vector<int> ours(faces.faces.size(), -1);
  for (size_t i = 0; i < model.faces.size(); ++i)
    if (model.faces[i].sourceIndex >= 0 && model.faces[i].sourceIndex < static_cast<int>(ours.size()))
      ours[model.faces[i].sourceIndex] = static_cast<int>(i);
  sv::test::EdgeDistance edges(faces);

  const char* seedEnv = std::getenv("SV_RAY_OCCT_SEED");
  const auto rays = sv::test::raysThroughBox(model.box.lo, model.box.hi, rayCount(), seedEnv ? unsigned(std::atoi(seedEnv)) : 4242u);
  long occtHits = 0, ourHits = 0, grazing = 0, nearEdge = 0, unconverted = 0, missed = 0, extra = 0, occtMissed = 0;
  double maxDev = 0;
  int printed = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    const auto& r = rays[k];
    const auto oh = sv::test::occtHits(inter, faces, r);
    const auto mh = rc.hits(r.o, r.d, 0, INFINITY);
    occtHits += static_cast<long>(oh.size());
    ourHits += static_cast<long>(mh.size());
    // OCCT → ours.
    for (const auto& h : oh) {
      if (h.face < 0 || ours[h.face] < 0) {
        ++unconverted;
        continue;
      }
      if (std::abs(sv::test::occtCosine(faces.faces[h.face], h.u, h.v, r.d)) <= kGrazingCos) {
        ++grazing;
        continue;
      }
      if (edges.near(h.face, h.p, kBoundaryRel * diag)) {
        ++nearEdge;
        continue;
      }
      double best = INFINITY;
      for (const auto& m : mh)
        if (m.face == ours[h.face]) best = std::min(best, glm::length(m.p - h.p));
      if (best <= kMatchRel * diag) {
        maxDev = std::max(maxDev, best / diag);
      } else {
        ++missed;
        if (printed++ < 8)
          std::printf("  missed: ray %zu face %d (ours %d) t %.9g nearest ours %.3g diag, cos %.3g, %s\n", k, h.face, ours[h.face],
                      h.t, best / diag, sv::test::occtCosine(faces.faces[h.face], h.u, h.v, r.d),
                      edges.near(h.face, h.p, 1e-4 * diag) ? "within 1e-4 diag of an edge" : "not within 1e-4 diag of an edge");
        if (std::getenv("SV_RAY_DEBUG")) {
          sv::Model untrimmed = model;
          untrimmed.faces[ours[h.face]].loops.clear();
          const sv::RayCaster rc2(untrimmed);
          double b2 = INFINITY;
          glm::dvec2 uv(0.0);
          for (const auto& m : rc2.hits(r.o, r.d, 0, INFINITY))
            if (m.face == ours[h.face] && glm::length(m.p - h.p) < b2) b2 = glm::length(m.p - h.p), uv = m.uv;
          const sv::TrimRegion tr(model.faces[ours[h.face]], model);
          const auto nb = tr.nearestBoundary(uv);
          const auto [ed, etol] = edges.distance(h.face, h.p);
          std::printf("    debug: distance to the face's edges %.3g diag, largest edge tolerance %.3g diag\n", ed / diag, etol / diag);
          std::printf("    debug: untrimmed face: nearest hit %.3g diag at uv (%.17g, %.17g); TrimRegion inside %d, "
                      "polygon distance %.3g\n", b2 / diag, uv.x, uv.y, int(tr.inside(uv)), nb.distance);
        }
      }
    }
    // Ours → OCCT.
    for (const auto& m : mh) {
      const int src = model.faces[m.face].sourceIndex;
      if (std::abs(m.cosine) <= kGrazingCos) {
        ++grazing;
        continue;
      }
      if (edges.near(src, m.p, kBoundaryRel * diag)) {
        ++nearEdge;
        continue;
      }
      double best = INFINITY;
      for (const auto& h : oh)
        if (h.face == src) best = std::min(best, glm::length(m.p - h.p));
      if (best > kMatchRel * diag) {
        // Not among OCCT's hits: a second OCCT oracle decides — the point on the OCCT face
        // (BRepExtrema) and inside its trim (BRepClass_FaceClassifier) is a hit OCCT's
        // intersector missed; anything else is an extra hit of ours.
        const gp_Pnt q(m.p.x, m.p.y, m.p.z);
        BRepExtrema_DistShapeShape dss(BRepBuilderAPI_MakeVertex(q).Vertex(), faces.faces[src]);
        BRepClass_FaceClassifier fc(faces.faces[src], q, 1e-7 * diag);
        if (dss.IsDone() && dss.Value() <= kMatchRel * diag && fc.State() == TopAbs_IN) {
          ++occtMissed;
          continue;
        }
        ++extra;
        if (printed++ < 8)
          std::printf("  extra: ray %zu face %d (src %d) t %.9g cos %.3g nearest occt %.3g diag, off the OCCT face %.3g diag, state %d\n",
                      k, m.face, src, m.t, m.cosine, best / diag, dss.IsDone() ? dss.Value() / diag : -1.0, int(fc.State()));
      }
    }
  }
  std::printf("%s: %zu rays, OCCT %ld hits, ours %ld; left out: %ld grazing, %ld near an edge, %ld on unconverted faces; "
              "missed %ld, extra %ld, ours only but verified on the OCCT face %ld; max deviation %.3g diag\n",
              fs::path(path).filename().string().c_str(), rays.size(), occtHits, ourHits, grazing, nearEdge, unconverted,
              missed, extra, occtMissed, maxDev);
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(extra, 0);
  EXPECT_GT(occtHits, 0);
}

/// insideSolid against BRepClass3d_SolidClassifier on every solid of the shape, at seeded points
/// of the box; points the classifier puts within 1e-6·diag of the boundary (state ON) are left out.
void compareInsideOnFile(const std::string& path, int points) {
  SCOPED_TRACE(path);
  const sv::occ::ReadResult rr = sv::occ::readStep(path);
  if (!sv::occ::hasModel(rr.status)) return;
  const auto loaded = sv::occ::detail::loadStep(path, {});
  ASSERT_EQ(loaded.status, sv::occ::ReadStatus::Ok) << loaded.message;
  const sv::Model& model = rr.model;
  const double diag = model.box.diagonal();
  sv::RayCaster rc(model);
  std::vector<TopoDS_Solid> solids;
  for (TopExp_Explorer ex(loaded.shape, TopAbs_SOLID); ex.More(); ex.Next()) solids.push_back(TopoDS::Solid(ex.Current()));
  if (solids.empty()) return;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> U(0, 1);
  int inside = 0, on = 0, wrong = 0;
  for (int k = 0; k < points; ++k) {
    const glm::dvec3 p = model.box.lo + glm::dvec3(U(rng), U(rng), U(rng)) * (model.box.hi - model.box.lo);
    bool in = false, near = false;
    for (const auto& so : solids) {
      BRepClass3d_SolidClassifier c(so, gp_Pnt(p.x, p.y, p.z), 1e-6 * diag);
      if (c.State() == TopAbs_ON) near = true;
      if (c.State() == TopAbs_IN) in = true;
    }
    if (near) {
      ++on;
      continue;
    }
    inside += in;
    if (rc.insideSolid(p) != in) {
      ++wrong;
      if (wrong <= 5) std::printf("  insideSolid wrong at (%.17g, %.17g, %.17g): OCCT %d\n", p.x, p.y, p.z, int(in));
    }
  }
  std::printf("%s: insideSolid at %d points: %d inside, %d on the boundary left out, %d disagree with OCCT\n",
              fs::path(path).filename().string().c_str(), points, inside, on, wrong);
  EXPECT_EQ(wrong, 0);
}

TEST(RayCasterOcct, InsideSolidOnSampleParts) {
  for (const auto& f : sv::test::stepFiles(std::string(SV_SOURCE_DIR) + "/samples")) compareInsideOnFile(f, 300);
}

TEST(RayCasterOcct, SampleParts) {
  const auto files = sv::test::stepFiles(std::string(SV_SOURCE_DIR) + "/samples");
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) compareOnFile(f);
}

TEST(RayCasterOcct, RealParts) {
  SV_SKIP_WITHOUT_SHARED_STEP();
  const auto files = sv::test::sharedStepFiles();
  for (const auto& f : files) compareOnFile(f);
}

}  // namespace
