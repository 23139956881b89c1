/// \file face_area_test.cpp
/// faceArea / faceAreaGreen against analytic areas and, on the teapot's patches (collapsed
/// edges, where BRepGProp misses by up to 4e-3), against an independent midpoint-rule
/// integration of |Su × Sv| over the patch refined by Richardson extrapolation.
#include <BRepAdaptor_Surface.hxx>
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

using sv::occ::detail::faceArea;
using sv::occ::detail::faceAreaGreen;

/// Relative accuracy asked of the Green integration, and the agreement asked of BRepGProp's rules.
constexpr double kEps = 1e-10, kAgree = 1e-9;
/// Analytic areas, relative.
constexpr double kAnalyticRel = 1e-9;
/// Against the extrapolated midpoint rule (its own error is O(h⁴) after extrapolation).
constexpr double kGridRel = 2e-9;
/// Midpoint grids (cells per side) of the extrapolation.
constexpr int kGridCoarse = 400, kGridFine = 800;
/// Newell's teapot: 32 Bézier patches.
constexpr int kTeapotPatches = 32;

double sumOfFaces(const TopoDS_Shape& s, bool green) {
  double a = 0;
  for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next())
    a += green ? faceAreaGreen(TopoDS::Face(ex.Current()), kEps) : faceArea(TopoDS::Face(ex.Current()), kAgree);
  return a;
}

TEST(FaceArea, NurbsSphereWithCollapsedPoles) {
  const double r = 1.7;
  const TopoDS_Shape s = BRepBuilderAPI_NurbsConvert(BRepPrimAPI_MakeSphere(r).Shape()).Shape();
  EXPECT_NEAR(sumOfFaces(s, true), 4 * M_PI * r * r, kAnalyticRel * 4 * M_PI * r * r);
  EXPECT_NEAR(sumOfFaces(s, false), 4 * M_PI * r * r, kAnalyticRel * 4 * M_PI * r * r);
}

TEST(FaceArea, NurbsConeWithItsApex) {
  const double r = 2, h = 3, lateral = M_PI * r * std::sqrt(r * r + h * h), total = lateral + M_PI * r * r;
  const TopoDS_Shape s = BRepBuilderAPI_NurbsConvert(BRepPrimAPI_MakeCone(r, 0, h).Shape()).Shape();
  EXPECT_NEAR(sumOfFaces(s, true), total, kAnalyticRel * total);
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
    EXPECT_NEAR(faceArea(f, kAgree), truth, kGridRel * truth) << "face " << index + 1;
    GProp_GProps g;
    BRepGProp::SurfaceProperties(f, g, kEps);
    if (std::abs(g.Mass() - truth) > kGridRel * truth) ++gpropOff;
  }
  EXPECT_EQ(checked, kTeapotPatches);
  // The reason for faceArea: BRepGProp alone misses on many of these patches.
  EXPECT_GT(gpropOff, 0);
}

}  // namespace
