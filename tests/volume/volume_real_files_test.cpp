/// Every file of ../shared/data/step through `shadowvol volume` (a directional and a point
/// light): a result, or a one-line error naming what failed — never a crash; a written result
/// reads back valid (volume_cli_support.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "occ_bridge/step_reader.h"
#include "shadowvol/casting.h"
#include "shadowvol/contours.h"
#include "shadow_oracle.h"
#include "shared_step_dir.h"
#include "volume_cli_support.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

TEST(VolumeRealFiles, EveryFileGivesAResultOrAClearError) {
  SV_SKIP_WITHOUT_SHARED_STEP();
  std::vector<fs::path> files;
  for (const std::string& f : sharedStepFiles()) files.push_back(f);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    const std::string step = cliFolder() + "/real.step", json = cliFolder() + "/real.json";
    fs::remove(step);
    fs::remove(json);
    const Outcome o = runShadowvol("volume " + quoted(f.string()) + " --light dir:-0.3,-0.5,-0.8 --light point:1000,800,1200" +
                                   " --face-timeout 10 -o " + quoted(step) + " --report " + quoted(json));
    // 0: complete; 4: written, with faces or contours reported as not done; 3: unreadable input.
    ASSERT_TRUE(o.code == 0 || o.code == 3 || o.code == 4) << o.code << ": " << o.err;
    if (o.code == 3) {
      EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
      EXPECT_NE(o.err.find(f.filename().string()), std::string::npos) << o.err;
      EXPECT_FALSE(fs::exists(step));
      continue;
    }
    ASSERT_TRUE(fs::exists(json)) << o.err;
    const nlohmann::json report = nlohmann::json::parse(slurp(json));
    nlohmann::json all = nlohmann::json::array();
    for (const auto& light : report["lights"]) {
      EXPECT_FALSE(light["surfaces"].empty()) << light["spec"];
      for (const auto& s : light["surfaces"]) all.push_back(s);
    }
    // One check over both lights' compounds (face_index runs on across them); the rulings of
    // the second light point away from it, so check each light's range on its own.
    const auto& first = report["lights"][0]["surfaces"];
    STEPControl_Reader reader;
    ASSERT_EQ(reader.ReadFile(step.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    int faces = 0;
    for (TopExp_Explorer ex(reader.OneShape(), TopAbs_FACE); ex.More(); ex.Next()) ++faces;
    EXPECT_EQ(faces, static_cast<int>(all.size()));
    expectVolumeFile(step, first, Light::directional(glm::dvec3(-0.3, -0.5, -0.8)),
                     faces - static_cast<int>(first.size()));
  }
}

TEST(VolumeRealFiles, LinkrodsFacesWithFoldedBandsOutsideTheirTrimsFinish) {
  // Issue 18: linkrods.step's faces 21, 23, 34 and 36 fold over in a thin band of v (3.601 to
  // 3.616 on face 21: Su and Sv turn nearly parallel, the normal swings round) that their trims
  // cut away; the subdivision spent its work bound (50,000 patches) there, and the four faces
  // were reported unfinished for every light. The patches wholly outside the trims are no
  // longer solved.
  if (const std::string missing = sharedStepFileMissing("linkrods.step"); !missing.empty()) GTEST_SKIP() << missing;
  const fs::path file = sharedStepFile("linkrods.step");
  const std::string step = cliFolder() + "/linkrods.step", json = cliFolder() + "/linkrods.json";
  const Outcome o = runShadowvol("volume " + quoted(file.string()) + " --light dir:-0.3,-0.5,-0.8 --light point:1000,800,1200 -o " +
                                 quoted(step) + " --report " + quoted(json));
  EXPECT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(fs::exists(json)) << o.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  for (const auto& light : report["lights"]) {
    EXPECT_TRUE(light["faces_unfinished"].empty()) << light["spec"] << ": " << light["faces_unfinished"].dump();
    EXPECT_GT(light["stats"]["patches_outside_trim"].get<long>(), 0) << light["spec"];
  }
}

/// A file of ../shared/data/step read twice — the model by the bridge, the oracle's shape by
/// plain STEPControl_Reader — with its contours for `light` and the index of the shared-edge
/// piece between faces `lit` and `unlit` (1-based, as in the file) whose interval holds edge
/// parameter t; `failure` says what went wrong, if anything.
struct EdgePieceCase {
  Model model;
  TopoDS_Shape shape;
  LightContours contours;
  int piece = -1;
  std::string failure;
  const Contour& contour() const { return contours.contours[piece]; }
  int faceNo(int f) const { return f >= 0 ? model.faces[f].sourceIndex + 1 : -1; }
};

EdgePieceCase edgePieceCase(const std::string& name, const Light& light, int lit, int unlit, double t) {
  EdgePieceCase k;
  const fs::path file = sharedStepFile(name);
  const occ::ReadResult r = occ::readStep(file.string());
  STEPControl_Reader reader;
  if (!occ::hasModel(r.status)) k.failure = r.message;
  else if (reader.ReadFile(file.c_str()) != IFSelect_RetDone || reader.TransferRoots() == 0) k.failure = "OCCT reads no shape";
  if (!k.failure.empty()) return k;
  k.model = r.model;
  k.shape = reader.OneShape();
  k.contours = modelContours(k.model, light);
  const auto& cs = k.contours.contours;
  for (size_t j = 0; j < cs.size() && k.piece < 0; ++j)
    if (cs[j].kind == ContourKind::SharedEdge && k.faceNo(cs[j].sourceFace) == lit && k.faceNo(cs[j].otherFace) == unlit &&
        cs[j].ta < t && cs[j].tb > t)
      k.piece = static_cast<int>(j);
  if (k.piece < 0)
    k.failure = "no shared-edge piece of faces " + std::to_string(lit) + " and " + std::to_string(unlit) + " at t " + std::to_string(t);
  return k;
}

/// The sheet count of OCCT's rays toward the light (ShadowOracle, on the file's own shape)
/// from X + a·N.
int sheetsAt(ShadowOracle& oracle, const glm::dvec3& X, const glm::dvec3& N, double a) {
  oracle.shadowed(X + a * N);
  return oracle.hits();
}

/// Where contour c's shadow surface (directional light V) crosses the line X + a·N, |a| < reach:
/// the values of a (its points in the plane of V and N through X, found on a dense polygon and
/// bisected), each with the sign of its normal C' × V along N.
std::vector<std::pair<double, int>> crossingsOfLine(const Contour& c, const glm::dvec3& V, const glm::dvec3& X,
                                                    const glm::dvec3& N, double reach) {
  std::vector<std::pair<double, int>> out;
  const glm::dvec3 W = glm::cross(V, N);
  const Curve3& C = c.xyz;
  const int n = 4096;
  const double t0 = C.firstParam(), dt = (C.lastParam() - t0) / n;
  auto f = [&](double t) { return glm::dot(C.eval(t) - X, W); };
  for (int i = 0; i < n; ++i) {
    double lo = t0 + i * dt, hi = lo + dt;
    const double flo = f(lo);
    if ((flo > 0) == (f(hi) > 0)) continue;
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (lo + hi);
      ((f(m) > 0) == (flo > 0) ? lo : hi) = m;
    }
    const double t = 0.5 * (lo + hi);
    const glm::dvec3 P = C.eval(t);
    const double a = glm::dot(P - X, N);
    if (std::abs(a) < reach && glm::dot(P - X, V) < 0)
      out.push_back({a, glm::dot(glm::cross(C.derivs(t, 1)[1], V), N) > 0 ? 1 : -1});
  }
  return out;
}

TEST(VolumeRealFiles, WrenchnutEdgeBesideFoldingFacesFacesOutOfItsShadowAtTheFaces) {
  // Issue 18: the volume orientation sweep reads wrenchnut.stp's shared-edge pieces on edges 17
  // and 22 reversed (20 faces over the full sweep, seed 1). Rays counted by OpenCASCADE on the
  // file's shape show why, here for light 62 of the sweep and the piece of edge 17 between
  // faces 11 (lit) and 6 (t 17.9..65.5, 0.12 of the diagonal long): the two faces meet at a
  // shallow concave crease, both grazing the light, and both fold back across the piece's shadow
  // surface within 4e-3 of the edge (1e-5 of the diagonal), so each has its own silhouette
  // beside the edge; the file's 3D edge curve lies 3e-4..7e-4 off the faces' boundaries (its
  // tolerance 1.4e-3). Across the bundle the count falls by 2 from the piece's −N side to its
  // +N side — what the sweep's probes 1e-5 of the diagonal off read — but the piece itself is
  // oriented as the step at the faces' boundaries (2 more sheets on its −N side), and the two
  // count-2 steps on its −N side are the faces' silhouettes, oriented out of their shadow.
  // Flipping the piece (what the sweep asks for) makes the count wrong everywhere beside it.
  // A guard, not a regression test: it passes before the unlit-fold rule too, and fails when
  // the piece is turned round.
  if (const std::string missing = sharedStepFileMissing("wrenchnut.stp"); !missing.empty()) GTEST_SKIP() << missing;
  const Light light = Light::directional({0.61583702164897569, -0.19167222783012777, 0.76420319277346294});
  const EdgePieceCase k = edgePieceCase("wrenchnut.stp", light, 11, 6, 41.7);
  ASSERT_TRUE(k.failure.empty()) << k.failure;
  const Model& model = k.model;
  const LightContours& lc = k.contours;
  const Contour* piece = &k.contour();
  const glm::dvec3 V = glm::normalize(light.v);
  const double diag = model.box.diagonal();
  const double tol = model.edges[piece->sourceEdge].tolerance;
  const CastResult cast = castContour(piece->xyz, light, castLength(model.box));
  ASSERT_TRUE(cast.ok) << cast.message;
  const BSplineSurface& S = cast.surface;
  ShadowOracle oracle(k.shape, light);
  // Beside the bundle (the sweep's largest offset) and just off the piece (inside the file's gap).
  const double far = 1e-5 * diag, near = 1e-7 * diag;
  for (double ft : {0.458, 0.542}) {
    SCOPED_TRACE("t " + std::to_string(ft));
    const double t = S.u0() + ft * (S.u1() - S.u0());
    const SurfaceDerivs D = S.derivs(t, 0.02 * diag / glm::length(S.eval(t, 1) - S.eval(t, 0)));
    const glm::dvec3 X = D.S, N = glm::normalize(glm::cross(D.Su, D.Sv));
    const int outFar = sheetsAt(oracle, X, N, far), inFar = sheetsAt(oracle, X, N, -far);
    const int outNear = sheetsAt(oracle, X, N, near), inNear = sheetsAt(oracle, X, N, -near);
    const int beyondFaces = sheetsAt(oracle, X, N, 2 * tol);
    // The bundle read as one: 2 fewer sheets on the piece's −N side (the sweep's "reversed").
    EXPECT_EQ(inFar - outFar, -2) << "inside " << inFar << ", outside " << outFar;
    // The piece: 2 more sheets on its −N side than beyond the faces' boundaries on its +N side.
    EXPECT_EQ(outNear, inNear);  // inside the file's gap: nothing between
    EXPECT_EQ(outNear - beyondFaces, 2) << "at the piece " << outNear << ", beyond the faces " << beyondFaces;
    EXPECT_EQ(beyondFaces, outFar);
    // The rest of the fall (4 sheets) on its −N side: the faces' own silhouettes, each with its
    // 2 sheets on the side toward the piece.
    EXPECT_EQ(inNear - inFar, 4);
    std::vector<std::pair<double, int>> silhouettes;  // (a, face)
    for (const Contour& c : lc.contours)
      if (c.kind == ContourKind::Silhouette)
        for (const auto& [a, sign] : crossingsOfLine(c, V, X, N, far))
          if (a < 0) {
            silhouettes.push_back({a, k.faceNo(c.sourceFace)});
            EXPECT_LT(sign, 0) << "silhouette of face " << k.faceNo(c.sourceFace) << " at " << a;
          }
    std::sort(silhouettes.begin(), silhouettes.end());
    ASSERT_EQ(silhouettes.size(), 2u);
    // Between them (away from both tangencies, where OCCT's intersector misses close pairs of
    // hits) the count is half-way down.
    EXPECT_EQ(sheetsAt(oracle, X, N, 0.5 * (silhouettes[0].first + silhouettes[1].first)), inNear - 2);
    std::vector<int> silhouettesOf{silhouettes[0].second, silhouettes[1].second};
    std::sort(silhouettesOf.begin(), silhouettesOf.end());
    EXPECT_EQ(silhouettesOf, (std::vector<int>{6, 11}));
  }
}

TEST(VolumeRealFiles, MamboCrossingWhereTheUnlitFaceFoldsBackFollowsTheSilhouettes) {
  // Issue 18: on mambo_s34.step, light 8 of the volume orientation sweep, a silhouette crosses
  // edge 33 between faces 9 (lit) and 10: the shared-edge piece between where it reaches the
  // edge on one face and leaves it on the other is 5e-3 long, the faces' normals 3e-3 apart (not
  // smooth to kSmoothEdgeSine), V·n within 2e-3 of zero on both. The lit face bends away from
  // the shadow surface, so its side held; the unlit face leaves on the other side and folds back
  // across the surface within 3e-5 of it (3e-7 of the diagonal), so the lit face's side decides
  // nothing beyond that sliver. No silhouette runs beside the piece (they meet its ends), and
  // OpenCASCADE's rays from 1e-4 and 1e-3 off it counted 2 more sheets on its +N side than on
  // its −N side at every probe: it was reversed. It is now oriented after the silhouettes
  // meeting its ends, like the other crossing pieces.
  if (const std::string missing = sharedStepFileMissing("mambo_s34.step"); !missing.empty()) GTEST_SKIP() << missing;
  const Light light = Light::directional({0.67667636534423159, 0.65378644375769146, 0.33863310904752086});
  const EdgePieceCase k = edgePieceCase("mambo_s34.step", light, 9, 10, 1.0636);
  ASSERT_TRUE(k.failure.empty()) << k.failure;
  const Model& model = k.model;
  const Contour* piece = &k.contour();
  const double diag = model.box.diagonal();
  const CastResult cast = castContour(piece->xyz, light, castLength(model.box));
  ASSERT_TRUE(cast.ok) << cast.message;
  const BSplineSurface& S = cast.surface;
  ShadowOracle oracle(k.shape, light);
  for (double ft : {0.25, 0.5, 0.75})
    for (double fd : {0.02, 0.2}) {
      const double t = S.u0() + ft * (S.u1() - S.u0());
      const SurfaceDerivs D = S.derivs(t, fd * diag / glm::length(S.eval(t, 1) - S.eval(t, 0)));
      const glm::dvec3 N = glm::normalize(glm::cross(D.Su, D.Sv));
      for (double rel : {1e-6, 1e-5}) {
        oracle.shadowed(D.S - rel * diag * N);
        const int in = oracle.hits();
        oracle.shadowed(D.S + rel * diag * N);
        EXPECT_EQ(in - oracle.hits(), 2) << "at t " << ft << ", ruling distance " << fd << ", offset " << rel << ": "
                                         << in << " sheets inside, " << oracle.hits() << " outside";
      }
    }
}

}  // namespace
}  // namespace sv::test
