// The committed samples (samples/*.step, *.scene) match what sv_make_samples writes today, and
// the models have the properties the scenes rely on. The oracles below (free edges from the
// edge-face map, outward normals from the surface derivatives) use OCCT's topology directly and
// share no code with the generator.

#include "sv_samples/sample_set.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GeomAbs_SurfaceType.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopTools_MapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec.hxx>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// Bounding boxes agree to this fraction of their diagonal.
constexpr double kBoxRelativeTolerance = 1e-6;
/// An object rests on or floats above the slab if its lowest point is above -kPlacementTolerance.
constexpr double kPlacementTolerance = 1e-6;
/// Samples per face side for the normal oracle.
constexpr int kNormalSamples = 24;
/// A sampled normal points down if its z component is below -kDownwardNormal (unit normal).
constexpr double kDownwardNormal = 0.5;
/// A point lies on the bottom plane z = 0 if |z| is below this.
constexpr double kOnBottomTolerance = 1e-6;

const std::vector<std::string> kStems = {"pawn", "torus_sphere", "teapot_mug", "part_undercut", "part_draft"};

/// One free shape of a STEP file read through XCAF, with its product name and the faces that
/// carry a colour of their own.
struct LoadedObject {
  std::string name;
  TopoDS_Shape shape;
  int ownColouredFaces = 0;
};

/// Read a STEP file through XCAF; the free shapes in file order. Empty with a failure on error.
std::vector<LoadedObject> readStep(const fs::path& path) {
  std::vector<LoadedObject> objects;
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  STEPCAFControl_Reader reader;
  reader.SetNameMode(Standard_True);
  reader.SetColorMode(Standard_True);
  if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone || !reader.Transfer(doc)) {
    ADD_FAILURE() << "cannot read " << path;
    app->Close(doc);
    return objects;
  }
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  TDF_LabelSequence labels;
  shapes->GetFreeShapes(labels);
  for (int i = 1; i <= labels.Length(); ++i) {
    LoadedObject o;
    Handle(TDataStd_Name) name;
    if (labels(i).FindAttribute(TDataStd_Name::GetID(), name)) o.name = TCollection_AsciiString(name->Get()).ToCString();
    o.shape = XCAFDoc_ShapeTool::GetShape(labels(i));
    Quantity_Color objectColour;
    const bool hasObjectColour = colours->GetColor(labels(i), XCAFDoc_ColorSurf, objectColour);
    for (TopExp_Explorer f(o.shape, TopAbs_FACE); f.More(); f.Next()) {
      Quantity_Color c;
      if (colours->GetColor(f.Current(), XCAFDoc_ColorSurf, c) && (!hasObjectColour || !c.IsEqual(objectColour))) {
        ++o.ownColouredFaces;
      }
    }
    objects.push_back(o);
  }
  app->Close(doc);
  return objects;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<GeomAbs_SurfaceType> surfaceTypes(const TopoDS_Shape& shape) {
  std::vector<GeomAbs_SurfaceType> types;
  for (TopExp_Explorer f(shape, TopAbs_FACE); f.More(); f.Next()) {
    types.push_back(BRepAdaptor_Surface(TopoDS::Face(f.Current())).GetType());
  }
  return types;
}

std::string typeName(GeomAbs_SurfaceType t) {
  switch (t) {
    case GeomAbs_Plane: return "plane";
    case GeomAbs_Cylinder: return "cylinder";
    case GeomAbs_Cone: return "cone";
    case GeomAbs_Sphere: return "sphere";
    case GeomAbs_Torus: return "torus";
    case GeomAbs_BezierSurface: return "bezier";
    case GeomAbs_BSplineSurface: return "bspline";
    case GeomAbs_SurfaceOfRevolution: return "revolution";
    case GeomAbs_SurfaceOfExtrusion: return "extrusion";
    case GeomAbs_OffsetSurface: return "offset";
    default: return "other";
  }
}

Bnd_Box tightBox(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::AddOptimal(shape, box, Standard_False, Standard_False);
  return box;
}

/// Edges with exactly one adjacent face that are neither degenerated nor a seam of that face.
int countFreeEdges(const TopoDS_Shape& shape) {
  TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
  TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edgeFaces);
  int free = 0;
  for (int i = 1; i <= edgeFaces.Extent(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(edgeFaces.FindKey(i));
    if (BRep_Tool::Degenerated(e)) continue;
    TopTools_MapOfShape faces;
    for (TopTools_ListOfShape::Iterator it(edgeFaces(i)); it.More(); it.Next()) faces.Add(it.Value());
    if (faces.Extent() != 1) continue;
    if (BRep_Tool::IsClosed(e, TopoDS::Face(edgeFaces(i).First()))) continue;  // seam
    ++free;
  }
  return free;
}

/// Lowest z of a face point whose outward unit normal has z < -kDownwardNormal, sampled on a grid
/// over the face's parameter box and kept only inside the face; +infinity if none.
double lowestDownwardFacingZ(const TopoDS_Face& face) {
  BRepAdaptor_Surface surface(face);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  BRepTopAdaptor_FClass2d classifier(face, 1e-9);
  const double sign = face.Orientation() == TopAbs_REVERSED ? -1.0 : 1.0;
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kNormalSamples; ++i) {
    for (int j = 0; j <= kNormalSamples; ++j) {
      const double u = u0 + (u1 - u0) * (i + 0.5) / (kNormalSamples + 1);
      const double v = v0 + (v1 - v0) * (j + 0.5) / (kNormalSamples + 1);
      if (classifier.Perform(gp_Pnt2d(u, v)) != TopAbs_IN) continue;
      gp_Pnt p;
      gp_Vec du, dv;
      surface.D1(u, v, p, du, dv);
      // outward normal: du x dv, flipped for a reversed face
      gp_Vec n = du.Crossed(dv);
      if (n.Magnitude() < 1e-12) continue;
      n.Normalize();
      if (sign * n.Z() < -kDownwardNormal) lowest = std::min(lowest, p.Z());
    }
  }
  return lowest;
}

class SampleFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (Message_SequenceOfPrinters::Iterator it(Message::DefaultMessenger()->Printers()); it.More(); it.Next()) {
      it.Value()->SetTraceLevel(Message_Fail);
    }
    freshDir_ = fs::temp_directory_path() / ("sv_samples_test_" + std::to_string(::getpid()));
    fs::create_directories(freshDir_);
    result_ = sv::samples::writeSampleSet(freshDir_.string());
    for (const std::string& stem : kStems) {
      committed_[stem] = readStep(fs::path(SV_SAMPLES_DIR) / (stem + ".step"));
      if (result_.ok) fresh_[stem] = readStep(freshDir_ / (stem + ".step"));
    }
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(freshDir_, ignored);
  }

  /// The committed object `name` of sample `stem`; fails the test if absent.
  static const LoadedObject* committed(const std::string& stem, const std::string& name) {
    for (const LoadedObject& o : committed_[stem]) {
      if (o.name == name) return &o;
    }
    ADD_FAILURE() << stem << ".step has no object named " << name;
    return nullptr;
  }

  static fs::path freshDir_;
  static sv::samples::WriteResult result_;
  static std::map<std::string, std::vector<LoadedObject>> committed_;
  static std::map<std::string, std::vector<LoadedObject>> fresh_;
};

fs::path SampleFiles::freshDir_;
sv::samples::WriteResult SampleFiles::result_;
std::map<std::string, std::vector<LoadedObject>> SampleFiles::committed_;
std::map<std::string, std::vector<LoadedObject>> SampleFiles::fresh_;

TEST_F(SampleFiles, GeneratorWritesEveryFile) {
  ASSERT_TRUE(result_.ok) << result_.message;
  EXPECT_EQ(result_.files.size(), 2 * kStems.size());
}

TEST_F(SampleFiles, ScenePresetsMatchCommitted) {
  ASSERT_TRUE(result_.ok) << result_.message;
  for (const std::string& stem : kStems) {
    const fs::path committedScene = fs::path(SV_SAMPLES_DIR) / (stem + ".scene");
    ASSERT_TRUE(fs::exists(committedScene)) << committedScene;
    EXPECT_EQ(readText(committedScene), readText(freshDir_ / (stem + ".scene")))
        << stem << ".scene differs from the generator's; rerun sv_make_samples samples";
  }
}

TEST_F(SampleFiles, ObjectNamesAreTheExpectedOnes) {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"pawn", {"ground_slab", "pawn"}},
      {"torus_sphere", {"ground_slab", "torus", "sphere"}},
      {"teapot_mug", {"ground_slab", "teapot", "mug"}},
      {"part_undercut", {"part_undercut"}},
      {"part_draft", {"part_draft"}},
  };
  for (const std::string& stem : kStems) {
    std::vector<std::string> names;
    for (const LoadedObject& o : committed_[stem]) names.push_back(o.name);
    EXPECT_EQ(names, expected.at(stem)) << stem << ".step";
  }
}

TEST_F(SampleFiles, GeometryMatchesCommitted) {
  ASSERT_TRUE(result_.ok) << result_.message;
  for (const std::string& stem : kStems) {
    const std::vector<LoadedObject>& a = committed_[stem];
    const std::vector<LoadedObject>& b = fresh_[stem];
    ASSERT_EQ(a.size(), b.size()) << stem << ": number of objects; rerun sv_make_samples samples";
    for (size_t k = 0; k < a.size(); ++k) {
      SCOPED_TRACE(stem + ".step, object " + a[k].name);
      EXPECT_EQ(a[k].name, b[k].name);
      const std::vector<GeomAbs_SurfaceType> ta = surfaceTypes(a[k].shape);
      const std::vector<GeomAbs_SurfaceType> tb = surfaceTypes(b[k].shape);
      EXPECT_EQ(ta.size(), tb.size()) << "face count";
      EXPECT_EQ(ta, tb) << "surface types per face";
      const Bnd_Box ba = tightBox(a[k].shape);
      const Bnd_Box bb = tightBox(b[k].shape);
      const double tol = kBoxRelativeTolerance * std::sqrt(ba.SquareExtent());
      EXPECT_LT(ba.CornerMin().Distance(bb.CornerMin()), tol) << "bounding box, low corner";
      EXPECT_LT(ba.CornerMax().Distance(bb.CornerMax()), tol) << "bounding box, high corner";
    }
  }
}

TEST_F(SampleFiles, EveryShapeIsValid) {
  for (const std::string& stem : kStems) {
    for (const LoadedObject& o : committed_[stem]) {
      int solids = 0;
      for (TopExp_Explorer s(o.shape, TopAbs_SOLID); s.More(); s.Next()) {
        ++solids;
        EXPECT_TRUE(BRepCheck_Analyzer(s.Current()).IsValid()) << stem << ": solid of " << o.name << " is invalid";
      }
      if (o.name == "teapot") {
        EXPECT_EQ(solids, 0) << "the teapot is an open surface";
        EXPECT_TRUE(BRepCheck_Analyzer(o.shape).IsValid()) << "teapot shells are invalid";
      } else {
        EXPECT_EQ(solids, 1) << stem << ": " << o.name << " should be one solid";
      }
    }
  }
}

TEST_F(SampleFiles, ClosedObjectsHaveNoFreeEdgesAndTheTeapotHas) {
  for (const std::string& stem : kStems) {
    for (const LoadedObject& o : committed_[stem]) {
      const int free = countFreeEdges(o.shape);
      if (o.name == "teapot") {
        EXPECT_GT(free, 0) << "the teapot must stay open";
      } else {
        EXPECT_EQ(free, 0) << stem << ": " << o.name;
      }
    }
  }
}

TEST_F(SampleFiles, SurfaceTypesAreTheIntendedOnes) {
  const auto typesOf = [](const LoadedObject* o) {
    std::multiset<std::string> names;
    if (o != nullptr) {
      for (GeomAbs_SurfaceType t : surfaceTypes(o->shape)) names.insert(typeName(t));
    }
    return names;
  };
  const auto only = [](const std::multiset<std::string>& types, const std::string& t) {
    return !types.empty() && types.count(t) == types.size();
  };
  EXPECT_TRUE(only(typesOf(committed("pawn", "ground_slab")), "plane"));
  EXPECT_EQ(typesOf(committed("pawn", "ground_slab")).size(), 6u);
  EXPECT_TRUE(only(typesOf(committed("pawn", "pawn")), "bspline")) << "the pawn is all B-spline";
  EXPECT_TRUE(only(typesOf(committed("torus_sphere", "torus")), "torus"));
  EXPECT_TRUE(only(typesOf(committed("torus_sphere", "sphere")), "sphere"));
  const std::multiset<std::string> teapot = typesOf(committed("teapot_mug", "teapot"));
  EXPECT_EQ(teapot.size(), 32u) << "one face per Newell patch";
  EXPECT_TRUE(only(teapot, "bspline") || only(teapot, "bezier"));
  for (const char* part : {"part_undercut", "part_draft"}) {
    const std::multiset<std::string> types = typesOf(committed(part, part));
    EXPECT_GT(types.count("plane"), 0u) << part;
    EXPECT_GT(types.count("cylinder"), 0u) << part;
    EXPECT_GT(types.count("bspline"), 0u) << part;
  }
}

TEST_F(SampleFiles, MugBodyAndHandleShareIntersectionEdges) {
  const LoadedObject* mug = committed("teapot_mug", "mug");
  ASSERT_NE(mug, nullptr);
  // body faces are planes and cylinders; the swept handle is neither
  const auto isBody = [](const TopoDS_Shape& f) {
    const GeomAbs_SurfaceType t = BRepAdaptor_Surface(TopoDS::Face(f)).GetType();
    return t == GeomAbs_Plane || t == GeomAbs_Cylinder;
  };
  TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
  TopExp::MapShapesAndAncestors(mug->shape, TopAbs_EDGE, TopAbs_FACE, edgeFaces);
  int shared = 0;
  for (int i = 1; i <= edgeFaces.Extent(); ++i) {
    bool body = false, handle = false;
    for (TopTools_ListOfShape::Iterator it(edgeFaces(i)); it.More(); it.Next()) {
      (isBody(it.Value()) ? body : handle) = true;
    }
    if (body && handle) ++shared;
  }
  EXPECT_GE(shared, 2) << "the handle meets the outer wall in two closed curves";
  EXPECT_GT(mug->ownColouredFaces, 0) << "handle faces carry their own colour";
}

TEST_F(SampleFiles, SceneObjectsStandOnOrFloatAboveTheSlab) {
  for (const std::string stem : {"pawn", "torus_sphere", "teapot_mug"}) {
    for (const LoadedObject& o : committed_[stem]) {
      if (o.name == "ground_slab") {
        const Bnd_Box box = tightBox(o.shape);
        EXPECT_NEAR(box.CornerMax().Z(), 0.0, kPlacementTolerance) << "slab top at z = 0";
        continue;
      }
      const Bnd_Box box = tightBox(o.shape);
      EXPECT_GT(box.CornerMin().Z(), -kPlacementTolerance) << stem << ": " << o.name << " dips into the slab";
      EXPECT_GT(box.CornerMin().X(), -6.0) << stem << ": " << o.name;
      EXPECT_LT(box.CornerMax().X(), 6.0) << stem << ": " << o.name;
      EXPECT_GT(box.CornerMin().Y(), -6.0) << stem << ": " << o.name;
      EXPECT_LT(box.CornerMax().Y(), 6.0) << stem << ": " << o.name;
    }
  }
}

// Necessary condition of an undercut under a vertical pull: a face above the bottom looks down.
TEST_F(SampleFiles, UndercutPartLooksDownAboveTheBottomAndDraftPartDoesNot) {
  const auto downwardFacesAboveBottom = [](const LoadedObject* o) {
    int count = 0;
    if (o == nullptr) return count;
    for (TopExp_Explorer f(o->shape, TopAbs_FACE); f.More(); f.Next()) {
      const double z = lowestDownwardFacingZ(TopoDS::Face(f.Current()));
      if (z > kOnBottomTolerance && z < std::numeric_limits<double>::infinity()) ++count;
    }
    return count;
  };
  EXPECT_GT(downwardFacesAboveBottom(committed("part_undercut", "part_undercut")), 0) << "the lips of the T-slot look down";
  EXPECT_EQ(downwardFacesAboveBottom(committed("part_draft", "part_draft")), 0) << "nothing but the bottom looks down";
}

// Not a check: the face counts and surface types per object, for the record.
TEST_F(SampleFiles, PrintInventory) {
  for (const std::string& stem : kStems) {
    for (const LoadedObject& o : committed_[stem]) {
      std::map<std::string, int> counts;
      for (GeomAbs_SurfaceType t : surfaceTypes(o.shape)) ++counts[typeName(t)];
      std::ostringstream line;
      line << stem << ".step  " << o.name << ": ";
      int total = 0;
      for (const auto& [name, n] : counts) {
        line << n << " " << name << "  ";
        total += n;
      }
      const Bnd_Box box = tightBox(o.shape);
      int shells = 0;
      for (TopExp_Explorer sh(o.shape, TopAbs_SHELL); sh.More(); sh.Next()) ++shells;
      line << "(" << total << " faces, " << shells << " shells, " << countFreeEdges(o.shape) << " free edges, box " << box.CornerMin().X()
           << "," << box.CornerMin().Y() << "," << box.CornerMin().Z() << " .. " << box.CornerMax().X() << ","
           << box.CornerMax().Y() << "," << box.CornerMax().Z() << ")";
      std::cout << line.str() << "\n";
    }
  }
}

}  // namespace
