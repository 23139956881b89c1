/// \file test_support.cpp
#include "test_support.h"

#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS_Edge.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Vec.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <random>
#include <unistd.h>
#include <vector>

#include "glm_occt.h"
#include "shape_conversion.h"

namespace sv::test {

std::string tempFolder() {
  static const std::string folder = [] {
    const auto p = std::filesystem::temp_directory_path() / ("sv_occ_tests_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return folder;
}

std::string writeStepFile(const TopoDS_Shape& shape, const std::string& name) {
  const std::string path = tempFolder() + "/" + name;
  STEPControl_Writer writer;
  EXPECT_EQ(writer.Transfer(shape, STEPControl_AsIs), IFSelect_RetDone);
  EXPECT_EQ(writer.Write(path.c_str()), IFSelect_RetDone);
  return path;
}

void expectSurfacesMatchOcct(const TopoDS_Shape& shape, const Model& model, int samples, std::uint32_t seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::vector<TopoDS_Face> faces;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) faces.push_back(TopoDS::Face(ex.Current()));
  std::mt19937 rng(seed);
  for (size_t fi = 0; fi < model.faces.size(); ++fi) {
    const Face& face = model.faces[fi];
    SCOPED_TRACE("face " + std::to_string(fi) + " (source " + std::to_string(face.sourceIndex) + ")");
    ASSERT_GE(face.sourceIndex, 0);
    ASSERT_LT(face.sourceIndex, static_cast<int>(faces.size()));
    // The bridge's NurbsConvert result, or its projection fallback when that is what it used.
    occ::detail::ConvertedFace cf = occ::detail::convertFace(faces[face.sourceIndex]);
    if (!cf.error.empty() || cf.surface->NbUPoles() != face.surface.nu || cf.surface->NbVPoles() != face.surface.nv ||
        cf.surface->UKnot(1) != face.surface.u0() || cf.surface->VKnot(1) != face.surface.v0())
      cf = occ::detail::convertFaceByProjection(faces[face.sourceIndex]);
    ASSERT_TRUE(cf.error.empty()) << cf.error;
    ASSERT_TRUE(face.surface.isValid());
    EXPECT_EQ(face.reversed, cf.reversed);
    EXPECT_EQ(face.surface.nu, cf.surface->NbUPoles());
    EXPECT_EQ(face.surface.nv, cf.surface->NbVPoles());

    // Sample both evaluations at the same (u, v).
    double ua, ub, va, vb;
    cf.surface->Bounds(ua, ub, va, vb);
    EXPECT_DOUBLE_EQ(face.surface.u0(), ua);
    EXPECT_DOUBLE_EQ(face.surface.u1(), ub);
    std::uniform_real_distribution<double> U(ua, ub), V(va, vb);
    using Six = std::array<glm::dvec3, 6>;
    std::vector<Six> ours, theirs;
    std::vector<std::pair<double, double>> where;
    std::array<double, 6> scale{};
    for (int k = 0; k < samples; ++k) {
      const double u = k == 0 ? ua : k == 1 ? ub : U(rng), v = k == 0 ? va : k == 1 ? vb : V(rng);
      gp_Pnt P;
      gp_Vec Du, Dv, Duu, Dvv, Duv;
      cf.surface->D2(u, v, P, Du, Dv, Duu, Dvv, Duv);
      const SurfaceDerivs d = face.surface.derivs(u, v);
      ours.push_back({d.S, d.Su, d.Sv, d.Suu, d.Suv, d.Svv});
      theirs.push_back({occ::detail::toGlm(P), occ::detail::toGlm(Du), occ::detail::toGlm(Dv), occ::detail::toGlm(Duu),
                        occ::detail::toGlm(Duv), occ::detail::toGlm(Dvv)});
      where.emplace_back(u, v);
      for (int q = 0; q < 6; ++q) scale[q] = std::max(scale[q], glm::length(theirs.back()[q]));
    }
    // Compare relative to each quantity's magnitude on the face, floored by the magnitude a
    // surface spanning the box diagonal over the face's domain would have for that derivative
    // (diag / Lu^a Lv^b), so that identically-zero derivatives compare against rounding noise.
    const double diag = model.box.diagonal(), Lu = ub - ua, Lv = vb - va;
    const std::array<double, 6> floors{diag, diag / Lu, diag / Lv, diag / (Lu * Lu), diag / (Lu * Lv), diag / (Lv * Lv)};
    for (int q = 0; q < 6; ++q) scale[q] = std::max(scale[q], floors[q]);
    static const char* names[6] = {"S", "Su", "Sv", "Suu", "Suv", "Svv"};
    int reported = 0;
    for (size_t k = 0; k < ours.size() && reported < 3; ++k)
      for (int q = 0; q < 6; ++q) {
        const double err = glm::length(ours[k][q] - theirs[k][q]);
        if (err > (q == 0 ? kEvalRelative : q < 3 ? kEvalRelativeFirst : kEvalRelativeSecond) * std::max(scale[q], 1e-300)) {
          ADD_FAILURE() << names[q] << " at (u, v) = (" << where[k].first << ", " << where[k].second
                        << "): relative error " << err / scale[q];
          ++reported;
        }
      }
  }
}

EdgeAgreement measureEdgeAgreement(const Model& model, int samplesPerEdge) {
  EdgeAgreement out;
  const double diag = std::max(model.box.diagonal(), 1e-300);
  auto onSurface = [&](const CoEdge& ce, double t) {
    const glm::dvec2 uv = ce.pcurve.eval(t);
    return model.faces[ce.face].surface.eval(uv.x, uv.y);
  };
  for (size_t ei = 0; ei < model.edges.size(); ++ei) {
    const Edge& e = model.edges[ei];
    if (e.coedges.empty()) continue;
    for (int k = 0; k <= samplesPerEdge; ++k) {
      const double t = e.t0 + (e.t1 - e.t0) * k / samplesPerEdge;
      const glm::dvec3 p0 = onSurface(model.coedges[e.coedges[0]], t);
      for (size_t c = 1; c < e.coedges.size(); ++c) {
        const double d = glm::length(onSurface(model.coedges[e.coedges[c]], t) - p0) / diag;
        if (d > out.pcurves) out.pcurves = d, out.worstEdge = static_cast<int>(ei);
      }
      if (e.curve) {
        for (int c : e.coedges) {
          const double d = glm::length(e.curve->eval(t) - onSurface(model.coedges[c], t)) / diag;
          if (d > out.curve3) out.curve3 = d;
        }
      }
    }
  }
  return out;
}

std::vector<double> occtEdgeGaps(const TopoDS_Shape& shape, int samplesPerEdge) {
  TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
  TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edgeFaces);
  std::vector<double> gaps(edgeFaces.Extent(), 0.0);
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const occ::detail::ConvertedFace cf = occ::detail::convertFace(TopoDS::Face(ex.Current()));
    if (!cf.error.empty()) continue;
    const Handle(Geom_Surface) S(cf.surface);  // the clamped surface the model holds
    double su0, su1, sv0, sv1;
    S->Bounds(su0, su1, sv0, sv1);
    for (TopExp_Explorer ee(cf.converted, TopAbs_EDGE); ee.More(); ee.Next()) {
      const TopoDS_Edge e = TopoDS::Edge(ee.Current());
      if (!cf.origin.IsBound(e) || BRep_Tool::Degenerated(e)) continue;
      const int index = edgeFaces.FindIndex(cf.origin.Find(e)) - 1;
      double t0, t1, a, b;
      const Handle(Geom_Curve) C = BRep_Tool::Curve(e, t0, t1);
      const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(e, cf.converted, a, b);
      if (index < 0 || C.IsNull() || pc.IsNull()) continue;
      for (int k = 0; k <= samplesPerEdge; ++k) {
        const double t = t0 + (t1 - t0) * k / samplesPerEdge;
        gp_Pnt2d uv = pc->Value(t);
        uv.SetCoord(std::clamp(uv.X(), su0, su1), std::clamp(uv.Y(), sv0, sv1));
        gaps[index] = std::max(gaps[index], S->Value(uv.X(), uv.Y()).Distance(C->Value(t)));
      }
    }
  }
  return gaps;
}

int countEdges(const Model& model, EdgeKind kind) {
  return static_cast<int>(std::count_if(model.edges.begin(), model.edges.end(), [&](const Edge& e) { return e.kind == kind; }));
}

}  // namespace sv::test
