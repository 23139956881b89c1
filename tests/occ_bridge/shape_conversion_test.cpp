/// \file shape_conversion_test.cpp
/// convertShape on faces built here whose seam is off the knots of OCCT's periodic B-spline
/// conversion (GeomConvert segments a full-period cylinder or cone in B-spline parameter, so
/// NurbsConvert's B-spline seam misses the face's seam; the projection fallback re-origins u).
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <gp_Ax3.hxx>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "shape_conversion.h"
#include "test_support.h"

namespace sv::test {
namespace {

struct SeamCase {
  std::string name;
  std::function<Handle(Geom_Surface)()> surface;
  double u0;  ///< the face spans [u0, u0 + 2π] × [0, 2]
};
std::ostream& operator<<(std::ostream& os, const SeamCase& c) { return os << c.name; }

class SeamOffKnotTest : public ::testing::TestWithParam<SeamCase> {};

TEST_P(SeamOffKnotTest, EveryCoEdgeMeetsItsCurve) {
  const SeamCase& c = GetParam();
  // MakeFace makes a seam only on the surface's own first period; sewing the face's two
  // coincident u-boundary edges makes the seam at u0.
  BRepBuilderAPI_Sewing sewing(1e-6);
  sewing.Add(BRepBuilderAPI_MakeFace(c.surface(), c.u0, c.u0 + 2 * M_PI, 0.0, 2.0, 1e-9).Face());
  sewing.Perform();
  const Model m = occ::detail::convertShape(sewing.SewedShape(), {}, false);
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_TRUE(m.problems.empty()) << m.problems.front().reason;
  EXPECT_EQ(countEdges(m, EdgeKind::Seam), 1);
  EXPECT_EQ(countEdges(m, EdgeKind::Free), 2);
  // Clamped evaluation (the project's) of every pcurve meets the 3D curve and the seam's two
  // co-edges meet each other.
  const EdgeAgreement a = measureEdgeAgreement(m, 64);
  EXPECT_LE(a.curve3, kEdgeAgreement) << "worst edge " << a.worstEdge;
  EXPECT_LE(a.pcurves, kEdgeAgreement) << "worst edge " << a.worstEdge;
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, SeamOffKnotTest,
    ::testing::Values(
        SeamCase{"cylinder_minus_half_pi", [] { return Handle(Geom_Surface)(new Geom_CylindricalSurface(gp_Ax3(), 10.0)); },
                 -M_PI / 2},
        SeamCase{"cylinder_half_pi", [] { return Handle(Geom_Surface)(new Geom_CylindricalSurface(gp_Ax3(), 10.0)); },
                 M_PI / 2},
        SeamCase{"cylinder_indirect_frame",
                 [] {
                   gp_Ax3 ax(gp_Pnt(1, 2, 3), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0));
                   ax.YReverse();
                   return Handle(Geom_Surface)(new Geom_CylindricalSurface(ax, 10.0));
                 },
                 1.0},
        SeamCase{"cone", [] { return Handle(Geom_Surface)(new Geom_ConicalSurface(gp_Ax3(), 0.3, 5.0)); }, -M_PI / 2}),
    [](const ::testing::TestParamInfo<SeamCase>& p) { return p.param.name; });

}  // namespace
}  // namespace sv::test
