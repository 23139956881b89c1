/// \file step_writer_test.cpp
/// writeCurvesStep / writeSurfacesStep, read back with OpenCASCADE's own XCAF reader.
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_ChildIterator.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "occ_bridge/step_reader.h"
#include "occ_bridge/step_writer.h"
#include "test_support.h"

namespace sv::test {
namespace {

Curve3 cubic(double z) {
  Curve3 c;
  c.degree = 3;
  c.knots = {0, 0, 0, 0, 1, 1, 1, 1};
  c.poles = {{0, 0, z, 1}, {1, 1, z, 1}, {2, -1, z, 1}, {3, 0, z, 1}};
  return c;
}

// A quarter circle of radius r: rational quadratic, middle weight √2/2 (homogeneous pole).
Curve3 quarterCircle(double r) {
  Curve3 c;
  c.degree = 2;
  c.knots = {0, 0, 0, 1, 1, 1};
  const double w = std::sqrt(0.5);
  c.poles = {{r, 0, 0, 1}, {w * r, w * r, 0, w}, {0, r, 0, 1}};
  c.rational = true;
  return c;
}

// A bilinear patch over [0,1]² at height z (shifted by dx).
BSplineSurface patch(double dx, double z) {
  BSplineSurface s;
  s.degreeU = s.degreeV = 1;
  s.knotsU = s.knotsV = {0, 0, 1, 1};
  s.nu = s.nv = 2;
  s.poles = {{dx, 0, z, 1}, {dx, 1, z, 1}, {dx + 1, 0, z, 1}, {dx + 1, 1, z + 0.5, 1}};
  return s;
}

std::string name(const TDF_Label& l) {
  Handle(TDataStd_Name) n;
  return l.FindAttribute(TDataStd_Name::GetID(), n) ? TCollection_AsciiString(n->Get()).ToCString() : "";
}

// Top-level names, edge/face counts and all sub-shape names of a STEP file, read by XCAF.
struct ReadBack {
  std::vector<std::string> groups;
  std::vector<int> edges, faces;
  std::set<std::string> subNames;
};

ReadBack readBack(const std::string& path) {
  ReadBack out;
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  STEPCAFControl_Reader reader;  // registers the XCAF parameters
  Interface_Static::SetIVal("read.stepcaf.subshapes.name", 1);
  reader.SetNameMode(true);
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
  EXPECT_TRUE(reader.Transfer(doc));
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  TDF_LabelSequence roots;
  tool->GetFreeShapes(roots);
  for (int i = 1; i <= roots.Length(); ++i) {
    out.groups.push_back(name(roots(i)));
    const TopoDS_Shape s = XCAFDoc_ShapeTool::GetShape(roots(i));
    int e = 0, f = 0;
    for (TopExp_Explorer ex(s, TopAbs_EDGE); ex.More(); ex.Next()) ++e;
    for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next()) ++f;
    out.edges.push_back(e);
    out.faces.push_back(f);
    for (TDF_ChildIterator it(roots(i), true); it.More(); it.Next())
      if (!name(it.Value()).empty()) out.subNames.insert(name(it.Value()));
    TDF_LabelSequence components;
    XCAFDoc_ShapeTool::GetComponents(roots(i), components);
    for (int c = 1; c <= components.Length(); ++c) {
      TDF_Label part;
      if (XCAFDoc_ShapeTool::GetReferredShape(components(c), part) && !name(part).empty()) out.subNames.insert(name(part));
    }
  }
  app->Close(doc);
  return out;
}

bool hasLeftovers(const std::string& folder, const std::string& stem) {
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename().string().rfind(stem, 0) == 0) return true;
  return false;
}

TEST(StepWriter, CurvesRoundTrip) {
  const std::string path = tempFolder() + "/curves.step";
  const std::vector<occ::CurveGroup> groups = {
      {"silhouette", {{"loop-a", cubic(0)}, {"loop-b", cubic(1)}, {"arc", quarterCircle(2)}}},
      {"boundary", {{"edge-1", cubic(5)}}}};
  const occ::WriteResult w = occ::writeCurvesStep(path, groups);
  ASSERT_TRUE(w.ok()) << w.message;
  const ReadBack r = readBack(path);
  ASSERT_EQ(r.groups.size(), 2u);
  EXPECT_EQ(r.groups[0], "silhouette");
  EXPECT_EQ(r.groups[1], "boundary");
  EXPECT_EQ(r.edges[0], 3);
  EXPECT_EQ(r.edges[1], 1);
  for (const char* n : {"loop-a", "loop-b", "arc", "edge-1"}) EXPECT_EQ(r.subNames.count(n), 1u) << n;
}

TEST(StepWriter, SurfacesRoundTrip) {
  const std::string path = tempFolder() + "/surfaces.step";
  std::vector<occ::SurfaceGroup> groups = {
      {"front", {{"p0", patch(0, 0), std::array<double, 3>{1.0, 0.0, 0.0}, false}, {"p1", patch(2, 0), std::nullopt, true}}},
      {"back", {{"p2", patch(4, 1), std::array<double, 3>{0.0, 0.5, 1.0}, false}}}};
  const occ::WriteResult w = occ::writeSurfacesStep(path, groups);
  ASSERT_TRUE(w.ok()) << w.message;

  // OpenCASCADE's reader sees the groups, faces and names.
  const ReadBack r = readBack(path);
  ASSERT_EQ(r.groups.size(), 2u);
  EXPECT_EQ(r.groups[0], "front");
  EXPECT_EQ(r.groups[1], "back");
  EXPECT_EQ(r.faces[0], 2);
  EXPECT_EQ(r.faces[1], 1);
  for (const char* n : {"p0", "p1", "p2"}) EXPECT_EQ(r.subNames.count(n), 1u) << n;

  // The bridge's reader gives back the surfaces, names, colours and orientations.
  const occ::ReadResult back = occ::readStep(path);
  ASSERT_EQ(back.status, occ::ReadStatus::Ok) << back.message;
  ASSERT_EQ(back.model.faces.size(), 3u);
  const Face& f0 = back.model.faces[0];
  const Face& f1 = back.model.faces[1];
  const Face& f2 = back.model.faces[2];
  EXPECT_EQ(f0.name, "p0");
  EXPECT_EQ(f1.name, "p1");
  EXPECT_EQ(f2.name, "p2");
  ASSERT_TRUE(f0.color.has_value());
  EXPECT_NEAR((*f0.color)[0], 1.0, 1e-6);
  EXPECT_NEAR((*f0.color)[1], 0.0, 1e-6);
  ASSERT_TRUE(f2.color.has_value());
  EXPECT_NEAR((*f2.color)[2], 1.0, 1e-6);
  EXPECT_FALSE(f0.reversed);
  EXPECT_TRUE(f1.reversed);
  for (int k = 0; k <= 4; ++k) {
    const double u = 0.25 * k, v = 1.0 - 0.25 * k;
    EXPECT_LT(glm::length(f0.surface.eval(u, v) - groups[0].items[0].surface.eval(u, v)), 1e-12);
  }
}

TEST(StepWriter, MissingFolderIsAnError) {
  const std::string path = tempFolder() + "/no/such/folder/out.step";
  const occ::WriteResult w = occ::writeCurvesStep(path, {{"g", {{"c", cubic(0)}}}});
  EXPECT_EQ(w.status, occ::WriteStatus::FolderMissing);
  EXPECT_NE(w.message.find(path), std::string::npos) << w.message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(StepWriter, InvalidInputLeavesNoFile) {
  const std::string path = tempFolder() + "/invalid_out.step";
  Curve3 bad = cubic(0);
  bad.knots.pop_back();  // knot vector too short
  const occ::WriteResult w = occ::writeCurvesStep(path, {{"g", {{"good", cubic(0)}, {"bad", bad}}}});
  EXPECT_EQ(w.status, occ::WriteStatus::InvalidInput);
  EXPECT_NE(w.message.find("bad"), std::string::npos) << w.message;
  EXPECT_FALSE(hasLeftovers(tempFolder(), "invalid_out.step"));
}

TEST(StepWriter, ReplacesExistingFileOnlyOnSuccess) {
  const std::string path = tempFolder() + "/replace.step";
  ASSERT_TRUE(occ::writeCurvesStep(path, {{"first", {{"c", cubic(0)}}}}).ok());
  Curve3 bad = cubic(0);
  bad.poles[1].w = -1;  // negative weight
  bad.rational = true;
  EXPECT_FALSE(occ::writeCurvesStep(path, {{"second", {{"c", bad}}}}).ok());
  const ReadBack r = readBack(path);
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_EQ(r.groups[0], "first");
}

}  // namespace
}  // namespace sv::test
