/// \file brep_exchange.cpp
#include "occ_bridge/brep_exchange.h"

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_FormatVersion.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <sstream>

#include "occt_guard.h"
#include "quiet_messages.h"
#include "step_document.h"
#include "step_loading.h"

namespace sv::occ {

using detail::guarded;

namespace {
/// Every BREP text of BRepTools::Write starts with this header (after an optional
/// "DBRep_DrawableShape" line, as Draw writes), within its first bytes.
constexpr const char* kBrepHeader = "CASCADE Topology V";
constexpr size_t kBrepHeaderProbe = 256;
}  // namespace

WriteResult writeBrepAsStep(const std::string& brep, const std::string& path, const std::string& label) {
  // BRepTools::Read prints to std::cout and accepts anything without its header: check it here.
  if (brep.substr(0, kBrepHeaderProbe).find(kBrepHeader) == std::string::npos)
    return {WriteStatus::InvalidInput, label + ": not BREP text (no '" + std::string(kBrepHeader) + "' header)"};

  // Parse the text; a shape with neither a face nor an edge has nothing to compute on.
  TopoDS_Shape shape;
  std::string error;
  bool hasGeometry = false;
  const bool parsed = guarded(
      [&] {
        const detail::QuietMessages quiet;
        std::istringstream in(brep);
        BRep_Builder builder;
        BRepTools::Read(shape, in, builder);
        hasGeometry = !shape.IsNull() && (TopExp_Explorer(shape, TopAbs_FACE).More() ||
                                          TopExp_Explorer(shape, TopAbs_EDGE).More());
      },
      error);
  if (!parsed) return {WriteStatus::InvalidInput, label + ": not BREP text (" + error + ")"};
  if (shape.IsNull()) return {WriteStatus::InvalidInput, label + ": not BREP text (no shape in it)"};
  if (!hasGeometry) return {WriteStatus::InvalidInput, label + ": the BREP shape has no face and no edge"};

  // Write it as one top-level shape.
  return detail::writeDocument(path, [&](const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)&,
                                         std::string&) {
    shapes->AddShape(shape, false);
    return true;
  });
}

StepAsBrep readStepAsBrep(const std::string& path) {
  StepAsBrep out;
  ReadOptions options;
  options.heal = false;  // the commands' outputs, read as written
  detail::LoadedStep loaded = detail::loadStep(path, options);
  out.status = loaded.status;
  out.message = loaded.message;
  if (loaded.status != ReadStatus::Ok) return out;

  // Every top-level shape as text, with the attributes of its faces in map order.
  std::string error;
  const bool ran = guarded(
      [&] {
        for (size_t i = 0; i < loaded.roots.size(); ++i) {
          const TopoDS_Shape& root = loaded.roots[i];
          BrepShape s;
          s.name = loaded.rootNames[i];
          std::ostringstream text;
          BRepTools::Write(root, text, Standard_False, Standard_False, TopTools_FormatVersion_CURRENT);
          s.brep = text.str();
          TopTools_IndexedMapOfShape faces, edges;
          TopExp::MapShapes(root, TopAbs_FACE, faces);
          TopExp::MapShapes(root, TopAbs_EDGE, edges);
          for (int k = 1; k <= faces.Extent(); ++k) {
            const detail::FaceAttributes* a = loaded.attributes.Seek(faces(k));
            s.faceNames.push_back(a != nullptr ? a->name : std::string());
            s.faceColors.push_back(a != nullptr ? a->color : std::nullopt);
          }
          s.edgeCount = edges.Extent();
          out.shapes.push_back(std::move(s));
        }
      },
      error);
  if (!ran) {
    out.status = ReadStatus::Failed;
    out.shapes.clear();
    out.message = path + ": writing the shapes as BREP text failed: " + error;
  }
  return out;
}

}  // namespace sv::occ
