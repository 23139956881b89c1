#include "build_checks.h"
#include "sv_samples/sample_shapes.h"
#include "sv_samples/sample_tolerances.h"

#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepOffsetAPI_MakePipe.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <gp.hxx>
#include <gp_Ax1.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <iterator>

namespace sv::samples {
namespace {

// Cup (revolved about the vertical axis through kMugCentre)
const gp_Pnt kMugCentre(3.5, 1.0, 0.0);  // on the slab, right of the teapot's spout
constexpr double kCupOuterRadius = 1.0;
constexpr double kCupInnerRadius = 0.88;  // wall 0.12
constexpr double kCupBottom = 0.15;       // thickness of the floor
constexpr double kCupHeight = 2.0;

// Handle: a tube of radius kHandleRadius along a spine in the plane x = kMugCentre.X(), on the
// +y side. The spine starts and ends 0.06 inside the wall (at distance 0.94 from the axis) with a
// tangent normal to the wall, so the end caps lie inside the wall and the tube cuts the outer
// cylinder in two closed curves. Smallest radius of curvature of the spine is about 0.37 > 0.12.
constexpr double kHandleRadius = 0.12;
struct SpinePoint {
  double s;  // distance from the cup axis along +y
  double z;
};
const SpinePoint kHandleSpine[] = {
    {0.94, 1.60}, {1.25, 1.62}, {1.55, 1.45}, {1.68, 1.10}, {1.58, 0.72}, {1.30, 0.52}, {0.94, 0.50},
};

gp_Pnt cupPoint(double radius, double z) { return gp_Pnt(kMugCentre.X() + radius, kMugCentre.Y(), z); }

/// Cup: revolve the closed half section (floor, outer wall, rim, inner wall, inner floor, axis).
/// The section lies in the half plane towards +x, so the seams of the revolved faces are there,
/// away from the handle.
TopoDS_Shape makeCup() {
  BRepBuilderAPI_MakePolygon section;
  section.Add(cupPoint(0.0, 0.0));
  section.Add(cupPoint(kCupOuterRadius, 0.0));
  section.Add(cupPoint(kCupOuterRadius, kCupHeight));
  section.Add(cupPoint(kCupInnerRadius, kCupHeight));
  section.Add(cupPoint(kCupInnerRadius, kCupBottom));
  section.Add(cupPoint(0.0, kCupBottom));
  section.Close();
  detail::requireDone(section.IsDone(), "mug: cup section polygon");
  BRepBuilderAPI_MakeFace face(section.Wire(), Standard_True);
  detail::requireDone(face.IsDone(), "mug: cup section face");
  BRepPrimAPI_MakeRevol revol(face.Face(), gp_Ax1(kMugCentre, gp::DZ()));
  revol.Build();
  detail::requireDone(revol.IsDone(), "mug: cup BRepPrimAPI_MakeRevol");
  return detail::singleSolid(revol.Shape(), "mug cup");
}

/// Handle: sweep a circle along an interpolating B-spline spine.
TopoDS_Shape makeHandle() {
  // Spine through the points, leaving and entering the wall along the normal (+y, then -y);
  // unit end tangents, not rescaled (see the pawn)
  const int n = static_cast<int>(std::size(kHandleSpine));
  Handle(TColgp_HArray1OfPnt) points = new TColgp_HArray1OfPnt(1, n);
  for (int i = 0; i < n; ++i) {
    points->SetValue(i + 1, gp_Pnt(kMugCentre.X(), kMugCentre.Y() + kHandleSpine[i].s, kHandleSpine[i].z));
  }
  GeomAPI_Interpolate interpolate(points, Standard_False, kInterpolationTolerance);
  interpolate.Load(gp_Vec(0.0, 1.0, 0.0), gp_Vec(0.0, -1.0, 0.0), Standard_False);
  interpolate.Perform();
  detail::requireDone(interpolate.IsDone(), "mug: handle spine GeomAPI_Interpolate");
  detail::requireCloseToPolyline(interpolate.Curve(), points, "mug handle spine");
  BRepBuilderAPI_MakeEdge spineEdge(interpolate.Curve());
  detail::requireDone(spineEdge.IsDone(), "mug: handle spine edge");
  BRepBuilderAPI_MakeWire spine(spineEdge.Edge());
  detail::requireDone(spine.IsDone(), "mug: handle spine wire");

  // Circular profile in the plane normal to the spine at its start
  const gp_Circ circle(gp_Ax2(points->Value(1), gp::DY()), kHandleRadius);
  BRepBuilderAPI_MakeEdge circleEdge(circle);
  BRepBuilderAPI_MakeWire circleWire(circleEdge.Edge());
  BRepBuilderAPI_MakeFace disc(circleWire.Wire(), Standard_True);
  detail::requireDone(disc.IsDone(), "mug: handle profile disc");

  BRepOffsetAPI_MakePipe pipe(spine.Wire(), disc.Face());
  pipe.Build();
  detail::requireDone(pipe.IsDone(), "mug: handle BRepOffsetAPI_MakePipe");
  return detail::singleSolid(pipe.Shape(), "mug handle");
}

}  // namespace

Mug makeMug() {
  const TopoDS_Shape cup = makeCup();
  const TopoDS_Shape handle = makeHandle();
  detail::requireValid(cup, "mug cup");
  detail::requireValid(handle, "mug handle");

  // Fuse: the caps of the tube vanish inside the wall, the tube and the outer cylinder meet
  // along shared intersection edges
  BRepAlgoAPI_Fuse fuse(cup, handle);
  detail::requireDone(fuse.IsDone() && !fuse.HasErrors(), "mug: BRepAlgoAPI_Fuse");
  Mug mug;
  mug.solid = detail::singleSolid(fuse.Shape(), "mug");
  detail::requireValid(mug.solid, "mug");

  // Faces of the result that descend from the handle (history of the fuse)
  TopTools_IndexedMapOfShape handleImages;
  for (TopExp_Explorer it(handle, TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Shape& f = it.Current();
    if (fuse.IsDeleted(f)) continue;
    const TopTools_ListOfShape& images = fuse.Modified(f);
    if (images.IsEmpty()) handleImages.Add(f);
    for (TopTools_ListOfShape::Iterator image(images); image.More(); image.Next()) handleImages.Add(image.Value());
  }
  for (TopExp_Explorer it(mug.solid, TopAbs_FACE); it.More(); it.Next()) {
    if (handleImages.Contains(it.Current())) mug.handleFaces.push_back(TopoDS::Face(it.Current()));
  }
  return mug;
}

}  // namespace sv::samples
