/// \file heal_screen_test.cpp
/// The heal screen (heal_screen.h): ShapeFix_Shape's topological fixes run only when the screen
/// finds what they would fix.
/// - On every sample and real part, and the test data that read, the model read with the
///   screened heal is the model read with the full ShapeFix_Shape, bit for bit (modelToBytes,
///   names and colours included): the oracle is the heal the reader ran before the screen.
/// - On shapes built here with one defect each (a face reversed in a shell, a pcurve removed,
///   the same-parameter flag cleared, a wire left open, a face outside a shell) the screen names
///   it, and on the intact shapes it finds nothing; where ShapeFix_Shape repairs the defect, the
///   screen finds nothing in its result.
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <ShapeFix_Shape.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Iterator.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "heal_screen.h"
#include "shadowvol/model_io.h"
#include "shape_conversion.h"
#include "shared_step_dir.h"
#include "step_loading.h"

namespace sv::test {
namespace {

using occ::detail::healDefect;

std::vector<std::string> readableFiles() {
  std::vector<std::string> out;
  for (const char* name : {"pawn.step", "part_draft.step", "part_undercut.step", "torus_sphere.step", "teapot_mug.step"})
    out.push_back(std::string(SV_SOURCE_DIR) + "/samples/" + name);
  out.push_back(std::string(SV_SOURCE_DIR) + "/tests/cli/data/one_face.step");
  out.push_back(std::string(SV_SOURCE_DIR) + "/tests/fuzz/corpus/step/box.step");
  for (const std::string& f : sharedStepFiles()) out.push_back(f);
  return out;
}

std::string modelBytes(const occ::detail::LoadedStep& l) {
  return modelToBytes(occ::detail::convertShape(l.shape, l.attributes, true, 1));
}

TEST(HealScreen, TheScreenedHealGivesTheFullHealsModel) {
  int files = 0, screenedClean = 0;
  for (const std::string& path : readableFiles()) {
    SCOPED_TRACE(path);
    const occ::detail::LoadedStep screened = occ::detail::loadStep(path, {}, occ::detail::HealPass::Screened);
    const occ::detail::LoadedStep full = occ::detail::loadStep(path, {}, occ::detail::HealPass::Full);
    ASSERT_EQ(screened.status, full.status);
    if (screened.status != occ::ReadStatus::Ok) continue;  // bug29241.stp: no shape
    ++files;
    if (screened.healDefect.empty()) ++screenedClean;
    EXPECT_EQ(modelBytes(screened), modelBytes(full)) << "screen: '" << screened.healDefect << "'";
  }
  EXPECT_GE(files, 7);
  std::printf("%d files, %d without the topological fixes\n", files, screenedClean);
  if (!sharedStepMissing().empty()) std::printf("%s\n", sharedStepMissing().c_str());
}

/// The faces of a box's shell as a new shell, face `flip` reversed (none when < 0).
TopoDS_Shell boxShell(int flip) {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(1, 2, 3).Shape();
  BRep_Builder b;
  TopoDS_Shell shell;
  b.MakeShell(shell);
  int k = 0;
  for (TopExp_Explorer ex(box, TopAbs_FACE); ex.More(); ex.Next(), ++k)
    b.Add(shell, k == flip ? ex.Current().Reversed() : ex.Current());
  return shell;
}

TEST(HealScreen, IntactShapesHaveNoDefect) {
  EXPECT_EQ(healDefect(BRepPrimAPI_MakeBox(1, 2, 3).Shape()), "");
  EXPECT_EQ(healDefect(boxShell(-1)), "");
  EXPECT_EQ(healDefect(BRepPrimAPI_MakeCylinder(1, 2).Shape()), "");  // a seam on the closed surface
}

TEST(HealScreen, AFaceReversedInAShellIsFoundAndHealed) {
  const TopoDS_Shell shell = boxShell(2);
  EXPECT_NE(healDefect(shell).find("same direction"), std::string::npos) << healDefect(shell);
  Handle(ShapeFix_Shape) fix = new ShapeFix_Shape(shell);
  fix->Perform();
  EXPECT_EQ(healDefect(fix->Shape()), "") << "ShapeFix_Shell turns the face back";
}

TEST(HealScreen, EdgeDefectsAreFound) {
  // A pcurve removed from the cylinder's lateral face (not a plane: nothing computes it).
  {
    const TopoDS_Shape cyl = BRepPrimAPI_MakeCylinder(1, 2).Shape();
    TopoDS_Face lateral;
    for (TopExp_Explorer ex(cyl, TopAbs_FACE); ex.More(); ex.Next())
      if (BRep_Tool::Surface(TopoDS::Face(ex.Current()))->IsUClosed()) lateral = TopoDS::Face(ex.Current());
    ASSERT_FALSE(lateral.IsNull());
    TopoDS_Edge circle;
    for (TopExp_Explorer ex(lateral, TopAbs_EDGE); ex.More(); ex.Next())
      if (!BRep_Tool::IsClosed(TopoDS::Edge(ex.Current()), lateral)) circle = TopoDS::Edge(ex.Current());
    ASSERT_FALSE(circle.IsNull());
    BRep_Builder().UpdateEdge(circle, Handle(Geom2d_Curve)(), lateral, BRep_Tool::Tolerance(circle));
    EXPECT_NE(healDefect(cyl).find("no pcurve"), std::string::npos) << healDefect(cyl);
  }
  // The same-parameter flag cleared on an edge of a box.
  {
    const TopoDS_Shape box = BRepPrimAPI_MakeBox(1, 2, 3).Shape();
    BRep_Builder().SameParameter(TopoDS::Edge(TopExp_Explorer(box, TopAbs_EDGE).Current()), false);
    EXPECT_NE(healDefect(box).find("same-parameter"), std::string::npos) << healDefect(box);
  }
}

TEST(HealScreen, OpenWiresAndFreeFacesAreFound) {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(1, 2, 3).Shape();
  const TopoDS_Face face = TopoDS::Face(TopExp_Explorer(box, TopAbs_FACE).Current());
  BRep_Builder b;
  // The face's outer wire without its last edge, in a face of its own inside a shell.
  TopoDS_Wire open;
  b.MakeWire(open);
  std::vector<TopoDS_Shape> edges;
  for (TopoDS_Iterator it(TopExp_Explorer(face, TopAbs_WIRE).Current()); it.More(); it.Next()) edges.push_back(it.Value());
  ASSERT_EQ(edges.size(), 4u);
  for (size_t i = 0; i + 1 < edges.size(); ++i) b.Add(open, edges[i]);
  TopoDS_Face cut = TopoDS::Face(face.EmptyCopied());
  b.Add(cut, open);
  TopoDS_Shell shell;
  b.MakeShell(shell);
  b.Add(shell, cut);
  EXPECT_NE(healDefect(shell).find("does not close"), std::string::npos) << healDefect(shell);
  // A face alone (ShapeFix_Shape fixes free faces with settings of its own).
  EXPECT_NE(healDefect(face).find("outside any shell"), std::string::npos) << healDefect(face);
  TopoDS_Compound c;
  b.MakeCompound(c);
  b.Add(c, box);
  b.Add(c, face);
  EXPECT_NE(healDefect(c).find("outside any shell"), std::string::npos) << healDefect(c);
}

}  // namespace
}  // namespace sv::test
