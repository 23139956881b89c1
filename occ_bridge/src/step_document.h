#pragma once
/// \file step_document.h
/// The common part of the bridge's STEP writers (private to the bridge): fill an XCAF document
/// and write it to a temporary file beside the output, renamed onto the output on success.
#include <Standard_Handle.hxx>
#include <TDF_Label.hxx>
#include <TopoDS_Shape.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "occ_bridge/brep_exchange.h"
#include "occ_bridge/step_writer.h"
#include "step_loading.h"

namespace sv::occ::detail {

/// Fills an XCAF document: adds the shapes, names and colours them. Sets `error` (one line)
/// on invalid input and returns false.
using DocumentFiller =
    std::function<bool(const Handle(XCAFDoc_ShapeTool)&, const Handle(XCAFDoc_ColorTool)&, std::string& error)>;

/// Check the output's folder, fill a document, write it (AP214, names and colours) to a
/// temporary file beside `path` and rename it onto `path`: nothing is left behind on failure.
WriteResult writeDocument(const std::string& path, const DocumentFiller& fill);

/// Name a label (UTF-8); nothing for an empty name.
void setName(const TDF_Label& label, const std::string& name);

/// Register `sub` (a face of the shape at `shape`) as a sub-shape, named `name` and with the
/// surface colour `color` (RGB in [0, 1]) when given: how every writer names and colours faces.
/// Does nothing when neither is given or XCAF does not find the sub-shape.
void nameSubShape(const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)& colors,
                  const TDF_Label& shape, const TopoDS_Shape& sub, const std::string& name,
                  const std::optional<std::array<double, 3>>& color);

/// Add the curve groups as writeCurvesStep writes them: one top-level assembly per group named
/// after it, one part (an edge on the B-spline curve) per curve named after the curve. Sets
/// `error` and returns false on an invalid curve. Callers run UpdateAssemblies afterwards.
bool addCurveGroups(const Handle(XCAFDoc_ShapeTool)& shapes, const std::vector<CurveGroup>& groups, std::string& error);

/// What writeCurvesStep puts in its document (the groups must outlive the filler).
DocumentFiller curveGroupsFiller(const std::vector<CurveGroup>& groups);

/// What writeSurfacesStep puts in its document: one compound of faces per group, then the
/// model's shape (when loaded: not null) named `modelName`, its faces keeping their names and
/// colours. The arguments must outlive the filler.
DocumentFiller surfaceGroupsFiller(const std::vector<SurfaceGroup>& groups, const LoadedStep& model, const std::string& modelName);

/// Fill a document in memory and give its top-level shapes as readStepAsBrep gives those of a
/// file, without writing one; `label` names the output in messages.
StepAsBrep documentAsBrep(const DocumentFiller& fill, const std::string& label);

}  // namespace sv::occ::detail
