/// \file face_area_test.cpp
/// faceAreaGreen against analytic areas and, on the teapot's patches (collapsed
/// edges, where BRepGProp misses by up to 4e-3), against an independent midpoint-rule
/// integration of |Su × Sv| over the patch refined by Richardson extrapolation.
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Splitter.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopTools_ListOfShape.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom_Surface.hxx>
#include <GProp_GProps.hxx>
#include <Geom_Plane.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <gtest/gtest.h>

#include <cmath>

#include "face_area.h"
#include "step_loading.h"

namespace {

using sv::occ::detail::faceAreaGreen;

/// Relative accuracy asked of the Green integration.
constexpr double kEps = 1e-10;
/// Analytic areas, relative.
constexpr double kAnalyticRel = 1e-9;
/// Against the extrapolated midpoint rule (its own error is O(h⁴) after extrapolation).
constexpr double kGridRel = 2e-9;
/// Midpoint grids (cells per side) of the extrapolation.
constexpr int kGridCoarse = 400, kGridFine = 800;
/// The split test: the cut curve's fit tolerance and the splitter's fuzzy value (model units),
/// and how well the pieces must sum (relative).
constexpr double kFitTol = 1e-6, kFuzzy = 1e-5, kSplitSumRel = 1e-9;
/// Newell's teapot: 32 Bézier patches.
constexpr int kTeapotPatches = 32;

double sumOfFaces(const TopoDS_Shape& s) {
  double a = 0;
  for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next()) a += faceAreaGreen(TopoDS::Face(ex.Current()), kEps);
  return a;
}

TEST(FaceArea, NurbsSphereWithCollapsedPoles) {
  const double r = 1.7;
  const TopoDS_Shape s = BRepBuilderAPI_NurbsConvert(BRepPrimAPI_MakeSphere(r).Shape()).Shape();
  EXPECT_NEAR(sumOfFaces(s), 4 * M_PI * r * r, kAnalyticRel * 4 * M_PI * r * r);
}

TEST(FaceArea, NurbsConeWithItsApex) {
  const double r = 2, h = 3, lateral = M_PI * r * std::sqrt(r * r + h * h), total = lateral + M_PI * r * r;
  const TopoDS_Shape s = BRepBuilderAPI_NurbsConvert(BRepPrimAPI_MakeCone(r, 0, h).Shape()).Shape();
  EXPECT_NEAR(sumOfFaces(s), total, kAnalyticRel * total);
}

TEST(FaceArea, PlaneWithAHole) {
  const double L = 4, r = 1.25;
  BRepBuilderAPI_MakeFace mf(gp_Pln(), -L / 2, L / 2, -L / 2, L / 2);
  const TopoDS_Wire hole = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(gp_Circ(gp::XOY(), r)).Edge()).Wire();
  mf.Add(TopoDS::Wire(hole.Reversed()));
  const double exact = L * L - M_PI * r * r;
  EXPECT_NEAR(faceAreaGreen(mf.Face(), kEps), exact, kAnalyticRel * exact);
}

/// ∬ |Su × Sv| over the face's uv bounds by the midpoint rule on n × n cells (the teapot's
/// patches are untrimmed).
double midpoint(const TopoDS_Face& f, int n) {
  double u0, u1, v0, v1;
  BRepTools::UVBounds(f, u0, u1, v0, v1);
  BRepAdaptor_Surface s(f);
  double a = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      gp_Pnt p;
      gp_Vec du, dv;
      s.D1(u0 + (u1 - u0) * (i + 0.5) / n, v0 + (v1 - v0) * (j + 0.5) / n, p, du, dv);
      a += du.Crossed(dv).Magnitude();
    }
  return a * (u1 - u0) * (v1 - v0) / (static_cast<double>(n) * n);
}

TEST(FaceArea, TeapotPatchesAgainstAnExtrapolatedMidpointRule) {
  const auto loaded = sv::occ::detail::loadStep(SV_SOURCE_DIR "/samples/teapot_mug.step", {});
  ASSERT_EQ(loaded.status, sv::occ::ReadStatus::Ok) << loaded.message;
  int index = 0, checked = 0, gpropOff = 0;
  for (TopExp_Explorer ex(loaded.shape, TopAbs_FACE); ex.More(); ex.Next(), ++index) {
    const TopoDS_Face f = TopoDS::Face(ex.Current());
    // The teapot's Bézier patches: untrimmed (the face's uv bounds are its surface's).
    if (BRepAdaptor_Surface(f).GetType() != GeomAbs_BSplineSurface) continue;
    double u0, u1, v0, v1, su0, su1, sv0, sv1;
    BRepTools::UVBounds(f, u0, u1, v0, v1);
    BRep_Tool::Surface(f)->Bounds(su0, su1, sv0, sv1);
    int edges = 0;
    for (TopExp_Explorer e(f, TopAbs_EDGE); e.More(); e.Next()) ++edges;
    if (edges != 4 || u0 != su0 || u1 != su1 || v0 != sv0 || v1 != sv1) continue;
    ++checked;
    const double coarse = midpoint(f, kGridCoarse), fine = midpoint(f, kGridFine);
    const double truth = (4 * fine - coarse) / 3;
    EXPECT_NEAR(faceAreaGreen(f, kEps), truth, kGridRel * truth) << "face " << index + 1;
    GProp_GProps g;
    BRepGProp::SurfaceProperties(f, g, kEps);
    if (std::abs(g.Mass() - truth) > kGridRel * truth) ++gpropOff;
  }
  EXPECT_EQ(checked, kTeapotPatches);
  // The reason for faceAreaGreen: BRepGProp alone misses on many of these patches.
  EXPECT_GT(gpropOff, 0);
}

/// A NURBS cone's lateral face split by a curve fitted through points on it (so lying only
/// within the fit's tolerance of it, as the accessibility cut lines do) with a fuzzy splitter:
/// the pieces' areas sum to the face's.
TEST(FaceArea, SplitPiecesSumToTheirFace) {
  const TopoDS_Shape cone = BRepBuilderAPI_NurbsConvert(BRepPrimAPI_MakeCone(3, 1, 4).Shape()).Shape();
  TopoDS_Face lateral;
  double best = 0;
  for (TopExp_Explorer ex(cone, TopAbs_FACE); ex.More(); ex.Next()) {
    const double a = faceAreaGreen(TopoDS::Face(ex.Current()), kEps);
    if (a > best) best = a, lateral = TopoDS::Face(ex.Current());
  }
  double u0, u1, v0, v1;
  BRepTools::UVBounds(lateral, u0, u1, v0, v1);
  BRepAdaptor_Surface s(lateral);
  // A path across the face from one side (v = v0) to the other (v = v1); the fit interpolates
  // its ends, which lie on the boundary.
  constexpr int kPoints = 40;
  TColgp_Array1OfPnt pts(1, kPoints);
  for (int i = 1; i <= kPoints; ++i) {
    const double t = (i - 1.0) / (kPoints - 1);
    pts.SetValue(i, s.Value(u0 + (u1 - u0) * (0.3 + 0.4 * t * t), v0 + (v1 - v0) * t));
  }
  GeomAPI_PointsToBSpline fit(pts, 3, 8, GeomAbs_C2, kFitTol);
  ASSERT_TRUE(fit.IsDone());
  BRepAlgoAPI_Splitter sp;
  TopTools_ListOfShape args, tools;
  args.Append(lateral);
  tools.Append(BRepBuilderAPI_MakeEdge(fit.Curve()).Edge());
  sp.SetArguments(args);
  sp.SetTools(tools);
  sp.SetFuzzyValue(kFuzzy);
  sp.Build();
  ASSERT_TRUE(sp.IsDone());
  const double whole = faceAreaGreen(lateral, kEps);
  double sum = 0;
  int pieces = 0;
  for (TopTools_ListIteratorOfListOfShape it(sp.Modified(lateral)); it.More(); it.Next(), ++pieces)
    sum += faceAreaGreen(TopoDS::Face(it.Value()), kEps);
  EXPECT_EQ(pieces, 2);
  EXPECT_NEAR(sum, whole, kSplitSumRel * whole);
}

}  // namespace
