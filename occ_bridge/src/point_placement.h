#pragma once
/// \file point_placement.h
/// Points placed against a shape: inside one of its solids, on its faces, or outside
/// (readStep's ReadOptions::probes, e.g. to refuse a point light inside the model).
#include <TopoDS_Shape.hxx>

#include <glm/vec3.hpp>
#include <vector>

#include "occ_bridge/step_reader.h"

namespace sv::occ::detail {

/// For each point: OnFaces when within `onDistance` (model units) of a face
/// (BRepExtrema_DistShapeShape), else InsideSolid when BRepClass3d_SolidClassifier puts it
/// inside one of the shape's solids, else Outside. A failing OpenCASCADE call gives Outside.
std::vector<Placement> placePoints(const TopoDS_Shape& shape, const std::vector<glm::dvec3>& points, double onDistance);

}  // namespace sv::occ::detail
