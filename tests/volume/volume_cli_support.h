#pragma once
/// Checks of `shadowvol volume` output files shared by the CLI and real-file tests.
#include <BRepCheck_Analyzer.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gtest/gtest.h>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "shadowvol/normal_field.h"

namespace sv::test {

/// Agreement of a surface's V = Vmin corners with the contour's reported ends, and the
/// tolerance of "parallel" for the rulings (relative to the lengths involved).
inline constexpr double kCornerRel = 1e-9;
inline constexpr double kRulingParallelRel = 1e-9;

inline glm::dvec3 vec(const nlohmann::json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }
inline glm::dvec3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

/// OUT.step holds surfaces.size() shadow faces (then `modelFaces` faces of the model): each
/// valid for BRepCheck_Analyzer, forward, on a Geom_BSplineSurface of degree 1 in V whose
/// V = Vmin isoline runs from the reported contour start to its end, with rulings along the
/// light's direction (away from it).
inline void expectVolumeFile(const std::string& path, const nlohmann::json& surfaces, const Light& light, int modelFaces) {
  STEPControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone) << path;
  reader.TransferRoots();
  const TopoDS_Shape shape = reader.OneShape();
  int i = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next(), ++i) {
    if (i >= static_cast<int>(surfaces.size())) continue;  // the model's faces
    const TopoDS_Face face = TopoDS::Face(ex.Current());
    const nlohmann::json& s = surfaces[i];
    EXPECT_EQ(s["face_index"].get<int>(), i + 1);
    EXPECT_NE(s["name"].get<std::string>().find(s["kind"].get<std::string>()), std::string::npos) << s.dump();
    EXPECT_TRUE(BRepCheck_Analyzer(face).IsValid()) << "face " << i + 1;
    EXPECT_EQ(face.Orientation(), TopAbs_FORWARD) << "face " << i + 1;
    const Handle(Geom_BSplineSurface) b = Handle(Geom_BSplineSurface)::DownCast(BRep_Tool::Surface(face));
    ASSERT_FALSE(b.IsNull()) << "face " << i + 1 << " is not on a B-spline surface";
    EXPECT_EQ(b->VDegree(), 1);
    double u0, u1, v0, v1;
    b->Bounds(u0, u1, v0, v1);
    const glm::dvec3 a = vec(b->Value(u0, v0)), e = vec(b->Value(u1, v0));
    const glm::dvec3 start = vec(s["contour_start"]), end = vec(s["contour_end"]);
    const double scale = 1 + glm::length(start) + glm::length(end);
    EXPECT_LE(glm::length(a - start), kCornerRel * scale) << "face " << i + 1;
    EXPECT_LE(glm::length(e - end), kCornerRel * scale) << "face " << i + 1;
    for (double f : {0.0, 0.37, 1.0}) {
      const double u = u0 + f * (u1 - u0);
      const glm::dvec3 p = vec(b->Value(u, v0)), q = vec(b->Value(u, v1));
      const glm::dvec3 V = light.kind == Light::Kind::Directional ? light.v : p - light.v;
      const glm::dvec3 r = q - p;
      EXPECT_GT(glm::dot(r, V), 0) << "face " << i + 1 << ": V does not grow away from the light";
      EXPECT_LE(glm::length(glm::cross(glm::normalize(r), glm::normalize(V))), kRulingParallelRel * scale) << "face " << i + 1;
    }
  }
  EXPECT_EQ(i, static_cast<int>(surfaces.size()) + modelFaces);
}

/// The report without its timings (which differ run to run) and its command line.
inline void dropTimings(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("timing_ms");
    j.erase("command_line");
    for (auto& [k, v] : j.items()) dropTimings(v);
  } else if (j.is_array()) {
    for (auto& v : j) dropTimings(v);
  }
}

}  // namespace sv::test
