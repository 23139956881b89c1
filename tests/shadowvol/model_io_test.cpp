// Tests of sv::modelToBytes / modelFromBytes on a small model built here (a random rational
// surface, an edge with and one without a 3D curve, a name, a colour, a problem): the bytes
// read back give the same bytes again; every strict prefix, a trailing byte, another version
// and an index out of range are refused.
#include <gtest/gtest.h>

#include <random>

#include "random_surfaces.h"
#include "shadowvol/model_io.h"

namespace sv {
namespace {

Model smallModel() {
  std::mt19937_64 rng(7);
  Model m;
  m.source = "small.step";
  Face f;
  f.sourceIndex = 0;
  f.surface = test::randomSurface(rng, 3, 2, true);
  f.reversed = true;
  f.originalType = SurfaceType::Torus;
  f.loops.push_back({{0, 1}, true});
  f.solid = 0;
  f.name = "face one";
  f.color = std::array<double, 3>{0.25, 0.5, 1.0};
  m.faces.push_back(f);
  Edge curved;
  curved.kind = EdgeKind::Free;
  curved.curve = test::randomCurve<3>(rng, 3, true);
  curved.t0 = curved.curve->firstParam(), curved.t1 = curved.curve->lastParam();
  curved.tolerance = 1e-7;
  curved.coedges = {0};
  Edge degenerate;
  degenerate.kind = EdgeKind::Degenerate;
  degenerate.t0 = 0, degenerate.t1 = 1;
  degenerate.coedges = {1};
  m.edges = {curved, degenerate};
  for (int i = 0; i < 2; ++i) {
    CoEdge c;
    c.edge = i, c.face = 0, c.reversed = i == 1;
    c.pcurve = test::randomCurve<2>(rng, 2, i == 0);
    m.coedges.push_back(c);
  }
  m.problems.push_back({3, "a reason"});
  m.box.add(glm::dvec3(-1, -2, -3));
  m.box.add(glm::dvec3(4, 5, 6));
  m.solidCount = 1, m.shellCount = 1;
  return m;
}

TEST(ModelBytes, RoundTripAndRefusals) {
  const std::string bytes = modelToBytes(smallModel());
  Model back;
  ASSERT_TRUE(modelFromBytes(bytes, back));
  EXPECT_EQ(modelToBytes(back), bytes);
  EXPECT_EQ(back.faces.at(0).name, "face one");
  EXPECT_TRUE(back.faces.at(0).color.has_value());
  EXPECT_FALSE(back.edges.at(1).curve.has_value());
  for (size_t n = 0; n < bytes.size(); ++n) {
    Model m;
    EXPECT_FALSE(modelFromBytes(bytes.substr(0, n), m)) << "prefix of " << n << " bytes";
  }
  Model m;
  EXPECT_FALSE(modelFromBytes(bytes + '\0', m)) << "a trailing byte";
  std::string otherVersion = bytes;
  otherVersion[0] = static_cast<char>(otherVersion[0] + 1);
  EXPECT_FALSE(modelFromBytes(otherVersion, m)) << "another version";
  Model bad = smallModel();
  bad.coedges[1].edge = 5;
  EXPECT_FALSE(modelFromBytes(modelToBytes(bad), m)) << "an edge index out of range";
}

}  // namespace
}  // namespace sv
