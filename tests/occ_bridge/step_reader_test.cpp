/// \file step_reader_test.cpp
/// readStep on shapes built here with OpenCASCADE and written to STEP.
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "glm_occt.h"
#include "occ_bridge/step_reader.h"
#include "step_loading.h"
#include "test_support.h"

namespace sv::test {
namespace {

// A wavy 5×5-pole bicubic face, optionally rational, on its natural domain: an open face.
TopoDS_Shape makeWavyFace(bool rational) {
  TColgp_Array2OfPnt poles(1, 5, 1, 5);
  TColStd_Array2OfReal weights(1, 5, 1, 5);
  for (int i = 1; i <= 5; ++i)
    for (int j = 1; j <= 5; ++j) {
      poles.SetValue(i, j, gp_Pnt(i, j, 0.4 * std::sin(1.3 * i) * std::cos(0.9 * j)));
      weights.SetValue(i, j, rational ? 1.0 + 0.25 * ((i + 2 * j) % 3) : 1.0);
    }
  TColStd_Array1OfReal knots(1, 3);
  TColStd_Array1OfInteger mults(1, 3);
  knots.SetValue(1, 0.0), knots.SetValue(2, 0.4), knots.SetValue(3, 1.0);
  mults.SetValue(1, 4), mults.SetValue(2, 1), mults.SetValue(3, 4);
  Handle(Geom_BSplineSurface) s = rational ? new Geom_BSplineSurface(poles, weights, knots, knots, mults, mults, 3, 3)
                                           : new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  return BRepBuilderAPI_MakeFace(s, 1e-9).Face();
}

struct Primitive {
  std::string name;
  std::function<TopoDS_Shape()> make;
  int faces;
  int shared, free, seam, degenerate;
  bool solid;
};

std::ostream& operator<<(std::ostream& os, const Primitive& p) { return os << p.name; }

class PrimitiveTest : public ::testing::TestWithParam<Primitive> {
 protected:
  void SetUp() override {
    const Primitive& p = GetParam();
    path_ = writeStepFile(p.make(), p.name + ".step");
    result_ = occ::readStep(path_);
    loaded_ = occ::detail::loadStep(path_, {});
    ASSERT_EQ(loaded_.status, occ::ReadStatus::Ok) << loaded_.message;
  }
  std::string path_;
  occ::ReadResult result_;
  occ::detail::LoadedStep loaded_;
};

TEST_P(PrimitiveTest, ReadsEveryFace) {
  const Primitive& p = GetParam();
  ASSERT_EQ(result_.status, occ::ReadStatus::Ok) << result_.message;
  EXPECT_EQ(static_cast<int>(result_.model.faces.size()), p.faces);
  EXPECT_TRUE(result_.model.problems.empty());
  EXPECT_FALSE(result_.model.box.empty());
  EXPECT_EQ(result_.model.source, path_);
  EXPECT_EQ(result_.model.solidCount, p.solid ? 1 : 0);
}

TEST_P(PrimitiveTest, SurfacesEvaluateLikeOcct) {
  ASSERT_EQ(result_.status, occ::ReadStatus::Ok) << result_.message;
  expectSurfacesMatchOcct(loaded_.shape, result_.model, 200, 20240601u);
}

TEST_P(PrimitiveTest, PcurvesAndCurvesAgree) {
  ASSERT_EQ(result_.status, occ::ReadStatus::Ok) << result_.message;
  const EdgeAgreement a = measureEdgeAgreement(result_.model, 64);
  EXPECT_LE(a.pcurves, kEdgeAgreement) << "worst edge " << a.worstEdge;
  EXPECT_LE(a.curve3, kEdgeAgreement);
  for (const CoEdge& ce : result_.model.coedges) EXPECT_TRUE(ce.pcurve.isValid());
}

TEST_P(PrimitiveTest, EdgeKinds) {
  const Primitive& p = GetParam();
  ASSERT_EQ(result_.status, occ::ReadStatus::Ok) << result_.message;
  const Model& m = result_.model;
  EXPECT_EQ(countEdges(m, EdgeKind::Shared), p.shared);
  EXPECT_EQ(countEdges(m, EdgeKind::Free), p.free);
  EXPECT_EQ(countEdges(m, EdgeKind::Seam), p.seam);
  EXPECT_EQ(countEdges(m, EdgeKind::Degenerate), p.degenerate);
  EXPECT_EQ(countEdges(m, EdgeKind::NonManifold), 0);
  for (const Edge& e : m.edges) {
    const size_t uses = e.kind == EdgeKind::Free || e.kind == EdgeKind::Degenerate ? 1 : 2;
    EXPECT_EQ(e.coedges.size(), uses) << toString(e.kind);
    EXPECT_EQ(e.curve.has_value(), e.kind != EdgeKind::Degenerate);
  }
  // Seam co-edges: same face, opposite directions, distinct pcurves.
  for (const Edge& e : m.edges) {
    if (e.kind != EdgeKind::Seam) continue;
    const CoEdge& a = m.coedges[e.coedges[0]];
    const CoEdge& b = m.coedges[e.coedges[1]];
    EXPECT_EQ(a.face, b.face);
    EXPECT_NE(a.reversed, b.reversed);
    EXPECT_GT(glm::length(a.pcurve.eval(e.t0) - b.pcurve.eval(e.t0)), 1e-3);
  }
}

// The outward normal (−Su×Sv for reversed faces) leaves the solid: an OpenCASCADE classifier
// puts a point just outside along it OUT and just inside IN.
TEST_P(PrimitiveTest, ReversedGivesOutwardNormal) {
  if (!GetParam().solid) GTEST_SKIP() << "not a solid";
  ASSERT_EQ(result_.status, occ::ReadStatus::Ok) << result_.message;
  const Model& m = result_.model;
  const double delta = 1e-3 * m.box.diagonal();
  for (const Face& f : m.faces) {
    const double u = 0.5 * (f.surface.u0() + f.surface.u1()), v = 0.5 * (f.surface.v0() + f.surface.v1());
    const SurfaceDerivs d = f.surface.derivs(u, v);
    const glm::dvec3 n = (f.reversed ? -1.0 : 1.0) * glm::normalize(glm::cross(d.Su, d.Sv));
    BRepClass3d_SolidClassifier out(loaded_.shape, occ::detail::toPnt(d.S + delta * n), 1e-9);
    BRepClass3d_SolidClassifier in(loaded_.shape, occ::detail::toPnt(d.S - delta * n), 1e-9);
    EXPECT_EQ(out.State(), TopAbs_OUT) << "face " << f.sourceIndex;
    EXPECT_EQ(in.State(), TopAbs_IN) << "face " << f.sourceIndex;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, PrimitiveTest,
    ::testing::Values(
        Primitive{"box", [] { return BRepPrimAPI_MakeBox(1.0, 2.0, 3.0).Shape(); }, 6, 12, 0, 0, 0, true},
        Primitive{"sphere", [] { return BRepPrimAPI_MakeSphere(1.5).Shape(); }, 1, 0, 0, 1, 2, true},
        Primitive{"torus", [] { return BRepPrimAPI_MakeTorus(2.0, 0.5).Shape(); }, 1, 0, 0, 2, 0, true},
        Primitive{"cylinder", [] { return BRepPrimAPI_MakeCylinder(1.0, 2.0).Shape(); }, 3, 2, 0, 1, 0, true},
        Primitive{"wavy", [] { return makeWavyFace(false); }, 1, 0, 4, 0, 0, false},
        Primitive{"wavy_rational", [] { return makeWavyFace(true); }, 1, 0, 4, 0, 0, false}),
    [](const ::testing::TestParamInfo<Primitive>& p) { return p.param.name; });

TEST(StepReader, OriginalSurfaceTypes) {
  const occ::ReadResult r = occ::readStep(writeStepFile(BRepPrimAPI_MakeCylinder(1.0, 2.0).Shape(), "types.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  int planes = 0, cylinders = 0;
  for (const Face& f : r.model.faces) {
    planes += f.originalType == SurfaceType::Plane;
    cylinders += f.originalType == SurfaceType::Cylinder;
  }
  EXPECT_EQ(planes, 2);
  EXPECT_EQ(cylinders, 1);
}

TEST(StepReader, BoxIsTight) {
  const occ::ReadResult r = occ::readStep(writeStepFile(BRepPrimAPI_MakeSphere(1.5).Shape(), "tight.step"));
  ASSERT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  const double d = 1e-6;
  EXPECT_NEAR(r.model.box.lo.x, -1.5, d);
  EXPECT_NEAR(r.model.box.hi.z, 1.5, d);
}

}  // namespace
}  // namespace sv::test
