#include "build_checks.h"
#include "sv_samples/sample_shapes.h"

#include <BRepPrimAPI_MakeBox.hxx>
#include <gp_Pnt.hxx>

namespace sv::samples {

TopoDS_Shape makeGroundSlab() {
  BRepPrimAPI_MakeBox box(gp_Pnt(-kSlabHalfSize, -kSlabHalfSize, -kSlabThickness), 2.0 * kSlabHalfSize,
                          2.0 * kSlabHalfSize, kSlabThickness);
  box.Build();
  detail::requireDone(box.IsDone(), "ground slab: BRepPrimAPI_MakeBox");
  return box.Solid();
}

}  // namespace sv::samples
