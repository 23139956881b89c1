/// \file brep_exchange.cpp
#include "occ_bridge/brep_exchange.h"

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_FormatVersion.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TDocStd_Document.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <sstream>

#include "occt_guard.h"
#include "quiet_messages.h"
#include "step_document.h"
#include "step_loading.h"

namespace sv::occ {

using detail::guarded;

WriteResult writeBrepAsStep(const std::string& brep, const std::string& path, const std::string& label) {
  TopoDS_Shape shape;
  if (const std::string problem = detail::parseBrepText(brep, label, shape); !problem.empty())
    return {WriteStatus::InvalidInput, problem};
  // Write it as one top-level shape.
  return detail::writeDocument(path, [&](const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)&,
                                         std::string&) {
    shapes->AddShape(shape, false);
    return true;
  });
}

namespace {

/// Every top-level shape of `loaded` as BREP text with the attributes of its faces in map
/// order (readStepAsBrep, documentAsBrep); `label` names the input in messages.
StepAsBrep brepShapes(const detail::LoadedStep& loaded, const std::string& label) {
  StepAsBrep out;
  out.status = loaded.status;
  out.message = loaded.message;
  if (loaded.status != ReadStatus::Ok) return out;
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
    out.message = label + ": writing the shapes as BREP text failed: " + error;
  }
  return out;
}

}  // namespace

StepAsBrep readStepAsBrep(const std::string& path) {
  ReadOptions options;
  options.heal = false;  // the commands' outputs, read as written
  return brepShapes(detail::loadStep(path, options), path);
}

namespace detail {

StepAsBrep documentAsBrep(const DocumentFiller& fill, const std::string& label) {
  Handle(XCAFApp_Application) app;
  Handle(TDocStd_Document) doc;
  std::string error, inputError;
  bool filled = false;
  StepAsBrep out;
  LoadedStep loaded;
  const bool ran = guarded(
      [&] {
        app = XCAFApp_Application::GetApplication();
        app->NewDocument(TCollection_ExtendedString("MDTV-XCAF"), doc);
        filled = fill(XCAFDoc_DocumentTool::ShapeTool(doc->Main()), XCAFDoc_DocumentTool::ColorTool(doc->Main()), inputError);
        if (filled) loaded = collectDocument(doc, label);
      },
      error);
  if (ran && filled) out = brepShapes(loaded, label);
  std::string ignored;
  guarded([&] { if (!app.IsNull() && !doc.IsNull()) app->Close(doc); }, ignored);
  if (!ran) out.message = label + ": building the shapes failed: " + error;
  else if (!filled) out.message = label + ": " + inputError;
  return out;
}

}  // namespace detail

StepAsBrep curvesAsBrep(const std::vector<CurveGroup>& groups) {
  return detail::documentAsBrep(detail::curveGroupsFiller(groups), "curves");
}

StepAsBrep surfacesAsBrep(const std::vector<SurfaceGroup>& groups, const ModelSource* appendModel,
                          const std::string& appendModelName) {
  detail::LoadedStep model;
  if (appendModel != nullptr) {
    model = detail::loadSource(*appendModel, ReadOptions{});
    if (model.status != ReadStatus::Ok) {
      StepAsBrep out;
      out.status = model.status;
      out.message = "cannot add the model: " + model.message;
      return out;
    }
  }
  return detail::documentAsBrep(detail::surfaceGroupsFiller(groups, model, appendModelName), "surfaces");
}

}  // namespace sv::occ
