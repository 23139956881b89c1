#pragma once
/// \file brep_exchange.h
/// Shapes as OpenCASCADE BREP text (the format of BRepTools::Write, FreeCAD's
/// `Part.Shape.exportBrepToString()` / `importBrepFromString()`), for the Python module: a BREP
/// shape in as a STEP file the commands read, and a STEP file the commands wrote out as BREP
/// text per top-level shape, with the names and colours of its faces. No OpenCASCADE type
/// appears here; no OpenCASCADE exception leaves these functions.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"
#include "occ_bridge/step_writer.h"

namespace sv::occ {

/// Write the shape held by `brep` (BREP text) to the STEP file `path` (AP214, through XCAF,
/// temporary file and rename as writeSurfacesStep). InvalidInput when the text is not BREP or
/// holds no face and no edge; `label` names the input in that message ("<label>: not BREP text").
WriteResult writeBrepAsStep(const std::string& brep, const std::string& path, const std::string& label);

/// One top-level shape of a STEP file as BREP text.
struct BrepShape {
  std::string name;  ///< its XCAF name ("" when none)
  std::string brep;  ///< BRepTools::Write text (no triangulation)
  /// Per face, in TopExp::MapShapes(shape, TopAbs_FACE) order — the order of FreeCAD's
  /// Shape.Faces — the face's XCAF name (its own, else its solid's or part's) and colour.
  std::vector<std::string> faceNames;
  std::vector<std::optional<std::array<double, 3>>> faceColors;
  int edgeCount = 0;  ///< TopExp::MapShapes(shape, TopAbs_EDGE) size (Shape.Edges in FreeCAD)
};

/// Result of readStepAsBrep: status and message as readStep's, one entry per top-level shape.
struct StepAsBrep {
  ReadStatus status = ReadStatus::Failed;
  std::string message;  ///< "<path>: <reason>" unless Ok
  std::vector<BrepShape> shapes;
  bool ok() const { return status == ReadStatus::Ok; }
};

/// Read a STEP file through XCAF without healing (the commands' own outputs: as written) and
/// give every top-level shape, in the file's order, as BREP text with its faces' names and
/// colours. Never throws.
StepAsBrep readStepAsBrep(const std::string& path);

/// The shapes writeCurvesStep writes for `groups`, as readStepAsBrep would give them back from
/// the file — one compound of edges per group, named after it — built in memory: no file.
StepAsBrep curvesAsBrep(const std::vector<CurveGroup>& groups);

/// The shapes writeSurfacesStep writes for `groups` (and, when given, the model of `appendModel`
/// after them, named `appendModelName`), as readStepAsBrep would give them back, built in
/// memory: no file. Never throws.
StepAsBrep surfacesAsBrep(const std::vector<SurfaceGroup>& groups, const ModelSource* appendModel = nullptr,
                          const std::string& appendModelName = "model");

}  // namespace sv::occ
