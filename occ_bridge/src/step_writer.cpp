/// \file step_writer.cpp
#include "occ_bridge/step_writer.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Precision.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_StepModelType.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <chrono>
#include <filesystem>
#include <functional>
#include <system_error>

#include "geom_conversion.h"
#include "quiet_messages.h"
#include "step_document.h"
#include "step_loading.h"
#include "occt_guard.h"

namespace sv::occ {
namespace {

namespace fs = std::filesystem;
using detail::guarded;

WriteResult failure(WriteStatus s, const std::string& path, const std::string& reason) {
  return {s, path + ": " + reason};
}

// The common part of both writers: check the folder, fill a document, write it to a temporary
// file beside the output, rename it onto the output.
}  // namespace

namespace detail {

WriteResult writeDocument(const std::string& path, const DocumentFiller& fill) {
  // The output folder must exist.
  const fs::path out(path);
  fs::path folder = out.parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (out.filename().empty()) return failure(WriteStatus::InvalidInput, path, "no file name");
  if (!fs::is_directory(folder, ec))
    return failure(WriteStatus::FolderMissing, path, "output folder " + folder.string() + " does not exist");
  const fs::path temp =
      folder / (out.filename().string() + ".tmp" +
                std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));

  // Build the document and write it to the temporary file.
  Handle(XCAFApp_Application) app;
  Handle(TDocStd_Document) doc;
  std::string error, inputError;
  bool filled = false;
  IFSelect_ReturnStatus status = IFSelect_RetVoid;
  const bool ran = guarded(
      [&] {
        app = XCAFApp_Application::GetApplication();
        app->NewDocument(TCollection_ExtendedString("MDTV-XCAF"), doc);
        filled = fill(XCAFDoc_DocumentTool::ShapeTool(doc->Main()), XCAFDoc_DocumentTool::ColorTool(doc->Main()),
                      inputError);
        if (!filled) return;
        // The writer's constructor registers the XCAF parameters; set them after it.
        const detail::QuietMessages quiet;
        STEPCAFControl_Writer writer;
        Interface_Static::SetIVal("write.stepcaf.subshapes.name", 1);
        writer.SetNameMode(true);
        writer.SetColorMode(true);
        writer.SetLayerMode(false);
        if (!writer.Transfer(doc, STEPControl_AsIs)) {
          error = "the STEP writer could not transfer the shapes";
          return;
        }
        status = writer.Write(temp.string().c_str());
      },
      error);
  std::string ignored;
  guarded([&] { if (!app.IsNull() && !doc.IsNull()) app->Close(doc); }, ignored);
  auto cleanup = [&] { fs::remove(temp, ec); };
  if (ran && !filled) {
    cleanup();
    return failure(WriteStatus::InvalidInput, path, inputError);
  }
  if (!ran || !error.empty()) {
    cleanup();
    return failure(WriteStatus::WriteFailed, path, error.empty() ? "STEP writing failed" : error);
  }
  if (status != IFSelect_RetDone) {
    cleanup();
    return failure(WriteStatus::WriteFailed, path, "the STEP writer failed (status " + std::to_string(status) + ")");
  }

  // Move the complete file into place.
  fs::rename(temp, out, ec);
  if (ec) {
    cleanup();
    return failure(WriteStatus::WriteFailed, path, "cannot rename the temporary file: " + ec.message());
  }
  return {WriteStatus::Ok, {}};
}

void setName(const TDF_Label& label, const std::string& name) {
  if (!name.empty()) TDataStd_Name::Set(label, TCollection_ExtendedString(name.c_str(), /*isMultiByte=*/true));
}

void nameSubShape(const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)& colors,
                  const TDF_Label& shape, const TopoDS_Shape& sub, const std::string& name,
                  const std::optional<std::array<double, 3>>& color) {
  if (name.empty() && !color) return;
  const TDF_Label label = shapes->AddSubShape(shape, sub);
  if (label.IsNull()) return;
  setName(label, name);
  if (color) {
    const auto& c = *color;
    colors->SetColor(label, Quantity_Color(c[0], c[1], c[2], Quantity_TOC_RGB), XCAFDoc_ColorSurf);
  }
}

}  // namespace detail

namespace {

using detail::setName;

std::string itemLabel(size_t group, size_t item, const std::string& name) {
  return "group " + std::to_string(group + 1) + " item " + std::to_string(item + 1) +
         (name.empty() ? std::string() : " (" + name + ")");
}

}  // namespace

namespace detail {

bool addCurveGroups(const Handle(XCAFDoc_ShapeTool)& shapes, const std::vector<CurveGroup>& groups, std::string& error) {
  for (size_t g = 0; g < groups.size(); ++g) {
    // One assembly per group (read back as one compound of edges); one part per curve, since
    // OCCT 7.6 writes the names of products but not of edges inside a curve set.
    const TDF_Label group = shapes->NewShape();
    setName(group, groups[g].name);
    for (size_t i = 0; i < groups[g].items.size(); ++i) {
      const CurveItem& item = groups[g].items[i];
      if (!item.curve.isValid()) {
        error = itemLabel(g, i, item.name) + ": invalid B-spline curve";
        return false;
      }
      BRepBuilderAPI_MakeEdge make(toOcct(item.curve));
      if (!make.IsDone()) {
        error = itemLabel(g, i, item.name) + ": cannot make an edge of the curve";
        return false;
      }
      const TDF_Label part = shapes->AddShape(make.Edge(), /*makeAssembly=*/false);
      setName(part, item.name);
      const TDF_Label component = shapes->AddComponent(group, part, TopLoc_Location());
      setName(component, item.name);
    }
  }
  return true;
}

}  // namespace detail

const char* toString(WriteStatus s) {
  switch (s) {
    case WriteStatus::Ok: return "ok";
    case WriteStatus::InvalidInput: return "invalid input";
    case WriteStatus::FolderMissing: return "folder missing";
    case WriteStatus::WriteFailed: return "write failed";
  }
  return "?";
}

namespace detail {

DocumentFiller curveGroupsFiller(const std::vector<CurveGroup>& groups) {
  return [&groups](const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)&, std::string& error) {
    if (!addCurveGroups(shapes, groups, error)) return false;
    shapes->UpdateAssemblies();
    return true;
  };
}

DocumentFiller surfaceGroupsFiller(const std::vector<SurfaceGroup>& groups, const LoadedStep& model, const std::string& modelName) {
  return [&groups, &model, &modelName](const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)& colors,
                                       std::string& error) {
    for (size_t g = 0; g < groups.size(); ++g) {
      // One compound of faces per group, each face on the natural domain of its surface.
      BRep_Builder builder;
      TopoDS_Compound compound;
      builder.MakeCompound(compound);
      std::vector<TopoDS_Face> faces;
      for (size_t i = 0; i < groups[g].items.size(); ++i) {
        const SurfaceItem& item = groups[g].items[i];
        if (!item.surface.isValid()) {
          error = itemLabel(g, i, item.name) + ": invalid B-spline surface";
          return false;
        }
        BRepBuilderAPI_MakeFace make(toOcct(item.surface), Precision::Confusion());
        if (!make.IsDone()) {
          error = itemLabel(g, i, item.name) + ": cannot make a face of the surface";
          return false;
        }
        TopoDS_Face face = make.Face();
        if (item.reversed) face.Reverse();
        faces.push_back(face);
        builder.Add(compound, face);
      }
      const TDF_Label label = shapes->AddShape(compound, /*makeAssembly=*/false);
      setName(label, groups[g].name);
      for (size_t i = 0; i < faces.size(); ++i)
        nameSubShape(shapes, colors, label, faces[i], groups[g].items[i].name, groups[g].items[i].color);
    }
    if (!model.shape.IsNull()) {
      const TDF_Label label = shapes->AddShape(model.shape, /*makeAssembly=*/false);
      setName(label, modelName);
      for (TopExp_Explorer ex(model.shape, TopAbs_FACE); ex.More(); ex.Next()) {
        const FaceAttributes* a = model.attributes.Seek(ex.Current());
        if (a) nameSubShape(shapes, colors, label, ex.Current(), a->name, a->color);
      }
    }
    return true;
  };
}

}  // namespace detail

WriteResult writeCurvesStep(const std::string& path, const std::vector<CurveGroup>& groups) {
  if (groups.empty()) return failure(WriteStatus::InvalidInput, path, "nothing to write (no group)");
  return detail::writeDocument(path, detail::curveGroupsFiller(groups));
}

WriteResult writeSurfacesStep(const std::string& path, const std::vector<SurfaceGroup>& groups,
                              const std::string& appendModelFrom, const std::string& appendModelName) {
  if (groups.empty()) return failure(WriteStatus::InvalidInput, path, "nothing to write (no group)");
  detail::LoadedStep model;
  if (!appendModelFrom.empty()) {
    model = detail::loadStep(appendModelFrom, ReadOptions{});
    if (model.status != ReadStatus::Ok && model.status != ReadStatus::Partial)
      return failure(WriteStatus::InvalidInput, path, "cannot add the model: " + model.message);
  }
  return detail::writeDocument(path, detail::surfaceGroupsFiller(groups, model, appendModelName));
}

}  // namespace sv::occ
