#include "build_checks.h"
#include "sv_samples/sample_shapes.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRep_Tool.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Elips.hxx>
#include <gp_Pnt.hxx>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sv::samples {
namespace {

/// Geometric tolerance when picking edges by the position of their vertices.
constexpr double kPickTolerance = 1e-6;

TopoDS_Shape box(double x0, double y0, double z0, double dx, double dy, double dz) {
  BRepPrimAPI_MakeBox maker(gp_Pnt(x0, y0, z0), dx, dy, dz);
  maker.Build();
  detail::requireDone(maker.IsDone(), "part: BRepPrimAPI_MakeBox");
  return maker.Solid();
}

TopoDS_Shape verticalCylinder(double x, double y, double z0, double radius, double height) {
  BRepPrimAPI_MakeCylinder maker(gp_Ax2(gp_Pnt(x, y, z0), gp::DZ()), radius, height);
  maker.Build();
  detail::requireDone(maker.IsDone(), "part: BRepPrimAPI_MakeCylinder");
  return maker.Solid();
}

/// `object` minus every shape of `tools`, in one Boolean operation.
TopoDS_Shape cut(const TopoDS_Shape& object, std::initializer_list<TopoDS_Shape> tools, const std::string& what) {
  TopTools_ListOfShape arguments;
  arguments.Append(object);
  TopTools_ListOfShape toolList;
  for (const TopoDS_Shape& t : tools) toolList.Append(t);
  BRepAlgoAPI_Cut op;
  op.SetArguments(arguments);
  op.SetTools(toolList);
  op.Build();
  detail::requireDone(op.IsDone() && !op.HasErrors(), what + ": BRepAlgoAPI_Cut");
  return detail::singleSolid(op.Shape(), what);
}

/// Edges of `shape` whose end points (p0, p1) satisfy `pick`.
std::vector<TopoDS_Edge> edgesWhere(const TopoDS_Shape& shape,
                                    const std::function<bool(const gp_Pnt&, const gp_Pnt&)>& pick) {
  std::vector<TopoDS_Edge> edges;
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, TopAbs_EDGE, map);
  for (int i = 1; i <= map.Extent(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(map(i));
    TopoDS_Vertex v0, v1;
    TopExp::Vertices(e, v0, v1);
    if (pick(BRep_Tool::Pnt(v0), BRep_Tool::Pnt(v1))) edges.push_back(e);
  }
  return edges;
}

}  // namespace

TopoDS_Shape makePartUndercut() {
  // Block [-2,2] x [-1.5,1.5] x [0,1.2]
  constexpr double kHalfX = 2.0, kHalfY = 1.5, kHeight = 1.2;
  const TopoDS_Shape block = box(-kHalfX, -kHalfY, 0.0, 2.0 * kHalfX, 2.0 * kHalfY, kHeight);

  // T-slot along y: neck |x| < 0.4 for z in [0.8, 1.2], head |x| < 1 for z in [0.3, 0.8]; the
  // tools overrun the block in y and z so no face of the result is coplanar with a tool face
  // except the slot's own walls. Two vertical through holes at x = +-1.4 beside the slot head.
  const TopoDS_Shape neck = box(-0.4, -kHalfY - 0.5, 0.8, 0.8, 2.0 * kHalfY + 1.0, kHeight);
  const TopoDS_Shape head = box(-1.0, -kHalfY - 0.5, 0.3, 2.0, 2.0 * kHalfY + 1.0, 0.5);
  const TopoDS_Shape hole1 = verticalCylinder(1.4, 0.0, -0.5, 0.2, kHeight + 1.0);
  const TopoDS_Shape hole2 = verticalCylinder(-1.4, 0.0, -0.5, 0.2, kHeight + 1.0);
  const TopoDS_Shape slotted = cut(block, {neck, head, hole1, hole2}, "part_undercut");

  // Variable-radius fillet (0.1 to 0.3) on the top edge at x = +2: a B-spline face
  const std::vector<TopoDS_Edge> edges = edgesWhere(slotted, [&](const gp_Pnt& p0, const gp_Pnt& p1) {
    const auto onTopRight = [&](const gp_Pnt& p) {
      return std::abs(p.X() - kHalfX) < kPickTolerance && std::abs(p.Z() - kHeight) < kPickTolerance;
    };
    return onTopRight(p0) && onTopRight(p1);
  });
  if (edges.size() != 1) throw std::runtime_error("part_undercut: expected one top edge at x = +2");
  BRepFilletAPI_MakeFillet fillet(slotted);
  fillet.Add(0.1, 0.3, edges.front());
  fillet.Build();
  detail::requireDone(fillet.IsDone(), "part_undercut: BRepFilletAPI_MakeFillet");
  const TopoDS_Solid solid = detail::singleSolid(fillet.Shape(), "part_undercut");
  detail::requireValid(solid, "part_undercut");
  return solid;
}

TopoDS_Shape makePartDraft() {
  // Plate [-2.5,2.5] x [-2,2] x [0,0.5] with its four vertical edges rounded (cylinders)
  constexpr double kHalfX = 2.5, kHalfY = 2.0, kThickness = 0.5;
  const TopoDS_Shape plate = box(-kHalfX, -kHalfY, 0.0, 2.0 * kHalfX, 2.0 * kHalfY, kThickness);
  const std::vector<TopoDS_Edge> vertical = edgesWhere(plate, [&](const gp_Pnt& p0, const gp_Pnt& p1) {
    return p0.Distance(gp_Pnt(p1.X(), p1.Y(), p0.Z())) < kPickTolerance && std::abs(p0.Z() - p1.Z()) > kPickTolerance;
  });
  if (vertical.size() != 4) throw std::runtime_error("part_draft: expected four vertical plate edges");
  BRepFilletAPI_MakeFillet rounding(plate);
  for (const TopoDS_Edge& e : vertical) rounding.Add(0.5, e);
  rounding.Build();
  detail::requireDone(rounding.IsDone(), "part_draft: BRepFilletAPI_MakeFillet");
  const TopoDS_Shape roundedPlate = detail::singleSolid(rounding.Shape(), "part_draft plate");

  // Boss: loft from an ellipse (semi-axes 1.4, 1.0) at z = 0.25, inside the plate, to a circle
  // of radius 0.7 at z = 1.7. Both semi-axes shrink linearly with height, so every horizontal
  // section lies inside the one below: the side leans inwards, a positive draft all round.
  constexpr double kBossBottomZ = 0.25, kBossTopZ = 1.7;
  const gp_Elips ellipse(gp_Ax2(gp_Pnt(0.0, 0.0, kBossBottomZ), gp::DZ(), gp::DX()), 1.4, 1.0);
  const gp_Circ circle(gp_Ax2(gp_Pnt(0.0, 0.0, kBossTopZ), gp::DZ(), gp::DX()), 0.7);
  BRepOffsetAPI_ThruSections loft(Standard_True, Standard_False);
  loft.AddWire(BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(ellipse).Edge()).Wire());
  loft.AddWire(BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(circle).Edge()).Wire());
  loft.Build();
  detail::requireDone(loft.IsDone(), "part_draft: BRepOffsetAPI_ThruSections");
  const TopoDS_Shape boss = detail::singleSolid(loft.Shape(), "part_draft boss");

  BRepAlgoAPI_Fuse fuse(roundedPlate, boss);
  detail::requireDone(fuse.IsDone() && !fuse.HasErrors(), "part_draft: BRepAlgoAPI_Fuse");
  const TopoDS_Shape body = detail::singleSolid(fuse.Shape(), "part_draft");

  // Blind hole of radius 0.3 and depth 0.6 in the top of the boss
  const TopoDS_Shape hole = verticalCylinder(0.0, 0.0, kBossTopZ - 0.6, 0.3, 1.0);
  const TopoDS_Solid solid = detail::singleSolid(cut(body, {hole}, "part_draft"), "part_draft");
  detail::requireValid(solid, "part_draft");
  return solid;
}

}  // namespace sv::samples
