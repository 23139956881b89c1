// Every committed sample reads back through the bridge with all faces converted, with the
// topology its scene promises: closed objects have no free edges, the teapot has its free
// edges (an open surface), the mug's body and handle share edges, every shared edge's two
// pcurves land on its 3D curve.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "occ_bridge/step_reader.h"

namespace sv {
namespace {

const std::string kSamples = std::string(SV_SOURCE_DIR) + "/samples/";
/// Both pcurves of a shared edge and its 3D curve agree to this, relative to the diagonal.
constexpr double kEdgeRel = 1e-7;

int countKind(const Model& m, EdgeKind k) {
  int n = 0;
  for (const auto& e : m.edges) n += e.kind == k;
  return n;
}

/// Largest distance between S(pcurve(t)) of any co-edge and its edge's 3D curve.
double worstEdgeGap(const Model& m) {
  double worst = 0;
  for (const auto& ce : m.coedges) {
    const Edge& e = m.edges[ce.edge];
    if (!e.curve || e.kind == EdgeKind::Degenerate) continue;
    const BSplineSurface& s = m.faces[ce.face].surface;
    for (int k = 0; k <= 16; ++k) {
      const double t = e.t0 + (e.t1 - e.t0) * k / 16;
      const glm::dvec2 uv = ce.pcurve.eval(t);
      worst = std::max(worst, glm::length(s.eval(uv.x, uv.y) - e.curve->eval(t)));
    }
  }
  return worst;
}

class SampleFile : public ::testing::TestWithParam<std::string> {};

TEST_P(SampleFile, ReadsBackWithItsTopology) {
  const auto r = occ::readStep(kSamples + GetParam());
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const Model& m = r.model;
  EXPECT_TRUE(m.problems.empty());
  EXPECT_GT(m.faces.size(), 0u);
  EXPECT_LE(worstEdgeGap(m), kEdgeRel * m.box.diagonal()) << GetParam();
  if (GetParam() == "teapot_mug.step") {
    EXPECT_GT(countKind(m, EdgeKind::Free), 0) << "the teapot is an open surface";
    // Every free edge belongs to the teapot (the mug and the slab are closed).
    for (const auto& e : m.edges) {
      if (e.kind != EdgeKind::Free) continue;
      const std::string& name = m.faces[m.coedges[e.coedges[0]].face].name;
      EXPECT_EQ(name.rfind("teapot", 0), 0u) << "free edge on " << name;
    }
  } else {
    EXPECT_EQ(countKind(m, EdgeKind::Free), 0) << GetParam() << " is closed";
  }
}

TEST(SampleFile, MugBodyAndHandleShareEdges) {
  const auto r = occ::readStep(kSamples + "teapot_mug.step");
  ASSERT_TRUE(r.ok()) << r.message;
  const Model& m = r.model;
  // The handle is the mug's B-spline face (the body is planes and cylinders).
  int shared = 0;
  for (const auto& e : m.edges) {
    if (e.kind != EdgeKind::Shared || e.coedges.size() != 2) continue;
    const Face& a = m.faces[m.coedges[e.coedges[0]].face];
    const Face& b = m.faces[m.coedges[e.coedges[1]].face];
    const bool mugA = a.name.rfind("mug", 0) == 0, mugB = b.name.rfind("mug", 0) == 0;
    if (mugA && mugB && ((a.originalType == SurfaceType::BSpline) != (b.originalType == SurfaceType::BSpline))) ++shared;
  }
  EXPECT_GE(shared, 2) << "the Boolean union leaves intersection edges between body and handle";
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleFile,
                         ::testing::Values("pawn.step", "torus_sphere.step", "teapot_mug.step", "part_undercut.step",
                                           "part_draft.step"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;
                           for (char& ch : n)
                             if (ch == '.') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace sv
