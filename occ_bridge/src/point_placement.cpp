/// \file point_placement.cpp
#include "point_placement.h"

#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Vertex.hxx>

#include <string>

#include "glm_occt.h"
#include "occt_guard.h"

namespace sv::occ::detail {

std::vector<Placement> placePoints(const TopoDS_Shape& shape, const std::vector<glm::dvec3>& points, double onDistance) {
  std::vector<Placement> out(points.size(), Placement::Outside);
  for (size_t i = 0; i < points.size(); ++i) {
    std::string error;
    guarded(
        [&] {
          const gp_Pnt p = toPnt(points[i]);
          // On the faces: the distance to the shape.
          BRepExtrema_DistShapeShape dist(BRepBuilderAPI_MakeVertex(p).Vertex(), shape);
          if (dist.IsDone() && dist.Value() <= onDistance) {
            out[i] = Placement::OnFaces;
            return;
          }
          // Inside a solid.
          for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
            BRepClass3d_SolidClassifier classifier(ex.Current(), p, onDistance);
            if (classifier.State() == TopAbs_IN) {
              out[i] = Placement::InsideSolid;
              return;
            }
          }
        },
        error);
  }
  return out;
}

}  // namespace sv::occ::detail
