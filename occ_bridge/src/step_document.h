#pragma once
/// \file step_document.h
/// The common part of the bridge's STEP writers (private to the bridge): fill an XCAF document
/// and write it to a temporary file beside the output, renamed onto the output on success.
#include <Standard_Handle.hxx>
#include <TDF_Label.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <functional>
#include <string>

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

}  // namespace sv::occ::detail
