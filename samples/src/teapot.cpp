#include "build_checks.h"
#include "sv_samples/sample_shapes.h"
#include "sv_samples/sample_tolerances.h"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <Geom_BezierSurface.hxx>
#include <Precision.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gp_Pnt.hxx>

#include <stdexcept>

namespace sv::samples {
namespace {

/// One bicubic Bezier patch: 16 control points, row-major (point k = row k / 4, column k % 4).
struct TeapotPatch {
  double point[16][3];
};

// Newell's teapot, 32 patches (public domain; origin and order in the file's header).
const TeapotPatch kTeapotPatches[] = {
#include "teapot_patches.inc"
};
static_assert(sizeof(kTeapotPatches) / sizeof(kTeapotPatches[0]) == 32, "Newell's teapot has 32 patches");

/// Where the teapot stands: Newell's frame shifted along x (spout towards +x, handle towards -x);
/// its bottom (z = 0) rests on the slab.
constexpr double kTeapotShiftX = -2.0;

}  // namespace

TopoDS_Shape makeTeapot() {
  // One face per patch: a bicubic Bezier surface over its natural bounds [0,1]^2
  // (rows run along u, columns along v; collapsed rows at the lid knob and the bottom centre
  // become degenerated edges)
  BRepBuilderAPI_Sewing sewing(kTeapotSewingTolerance);
  for (const TeapotPatch& patch : kTeapotPatches) {
    TColgp_Array2OfPnt poles(1, 4, 1, 4);
    for (int k = 0; k < 16; ++k) {
      const double* p = patch.point[k];
      poles.SetValue(k / 4 + 1, k % 4 + 1, gp_Pnt(p[0] + kTeapotShiftX, p[1], p[2]));
    }
    Handle(Geom_BezierSurface) surface = new Geom_BezierSurface(poles);
    BRepBuilderAPI_MakeFace face(surface, Precision::Confusion());
    detail::requireDone(face.IsDone(), "teapot: BRepBuilderAPI_MakeFace");
    sewing.Add(face.Face());
  }

  // Sew neighbouring patches; lid, spout and handle stay apart from the body (free edges)
  sewing.Perform();
  const TopoDS_Shape sewn = sewing.SewedShape();
  if (sewn.IsNull()) throw std::runtime_error("teapot: BRepBuilderAPI_Sewing returned nothing");
  if (sewing.NbFreeEdges() == 0) throw std::runtime_error("teapot: sewing left no free edge (expected an open surface)");
  detail::requireValid(sewn, "teapot");
  return sewn;
}

}  // namespace sv::samples
