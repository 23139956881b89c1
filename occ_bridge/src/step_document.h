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

#include "occ_bridge/step_writer.h"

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

}  // namespace sv::occ::detail
