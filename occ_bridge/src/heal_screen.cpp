/// \file heal_screen.cpp
#include "heal_screen.h"

#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <NCollection_DataMap.hxx>
#include <TopAbs_Orientation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ShapeMapHasher.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Iterator.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>

namespace sv::occ::detail {
namespace {

/// Signed counts per shape (orientation ignored, location kept: TopoDS_Shape::IsSame).
using Counts = NCollection_DataMap<TopoDS_Shape, int, TopTools_ShapeMapHasher>;

void add(Counts& counts, const TopoDS_Shape& s, int d) {
  if (int* c = counts.ChangeSeek(s))
    *c += d;
  else
    counts.Bind(s, d);
}

/// The defect of one edge of `face`, or "".
std::string edgeDefect(const TopoDS_Edge& e, const TopoDS_Face& face) {
  if (e.Orientation() == TopAbs_INTERNAL || e.Orientation() == TopAbs_EXTERNAL) return "an internal or external edge";
  double f = 0, l = 0;
  if (!BRep_Tool::Degenerated(e) && BRep_Tool::Curve(e, f, l).IsNull()) return "an edge has no 3D curve";
  if (!BRep_Tool::SameParameter(e) || !BRep_Tool::SameRange(e)) return "an edge is not flagged same-parameter";
  if (BRep_Tool::CurveOnSurface(e, face, f, l).IsNull()) return "an edge has no pcurve on the face";
  return {};
}

/// The defect of one wire of `face` (its edges and whether they close), or "".
std::string wireDefect(const TopoDS_Wire& wire, const TopoDS_Face& face, bool& seam) {
  Counts ends;  // +1 where an edge starts, −1 where one ends (in the wire's direction)
  int edges = 0;
  for (TopoDS_Iterator it(wire); it.More(); it.Next()) {
    if (it.Value().ShapeType() != TopAbs_EDGE) return "a wire has a child that is not an edge";
    const TopoDS_Edge& e = TopoDS::Edge(it.Value());
    if (std::string d = edgeDefect(e, face); !d.empty()) return d;
    seam = seam || BRep_Tool::IsClosed(e, face);
    TopoDS_Vertex v0, v1;
    TopExp::Vertices(e, v0, v1, true);
    if (v0.IsNull() || v1.IsNull()) return "an edge has no vertices";
    add(ends, v0, 1);
    add(ends, v1, -1);
    ++edges;
  }
  if (edges == 0) return "an empty wire";
  for (Counts::Iterator it(ends); it.More(); it.Next())
    if (it.Value() != 0) return "a wire does not close";
  return {};
}

/// The defect of one face, or "".
std::string faceDefect(const TopoDS_Face& face) {
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face);
  if (s.IsNull()) return "no surface";
  int wires = 0;
  bool seam = false;
  for (TopoDS_Iterator it(face); it.More(); it.Next()) {
    if (it.Value().ShapeType() != TopAbs_WIRE) return "a child that is not a wire";
    if (std::string d = wireDefect(TopoDS::Wire(it.Value()), face, seam); !d.empty()) return d;
    ++wires;
  }
  if (wires == 0) return "no wire";
  if (wires > 1 && !seam && (s->IsUClosed() || s->IsVClosed())) return "several wires on a closed surface without a seam";
  return {};
}

/// The defect of one shell (faces oriented consistently, manifold edges), or "".
std::string shellDefect(const TopoDS_Shape& shell) {
  Counts uses, direction;  // faces' uses of each edge; +1 forward, −1 reversed
  for (TopExp_Explorer fx(shell, TopAbs_FACE); fx.More(); fx.Next())
    for (TopExp_Explorer ex(fx.Current(), TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
      if (BRep_Tool::Degenerated(e)) continue;
      add(uses, e, 1);
      add(direction, e, e.Orientation() == TopAbs_FORWARD ? 1 : -1);
    }
  for (Counts::Iterator it(uses); it.More(); it.Next()) {
    if (it.Value() > 2) return "an edge used by more than two faces";
    if (it.Value() == 2 && direction.Find(it.Key()) != 0) return "two faces use an edge in the same direction";
  }
  return {};
}

}  // namespace

std::string healDefect(const TopoDS_Shape& shape) {
  // Free faces and wires: ShapeFix_Shape fixes them with other settings than the transfer.
  if (TopExp_Explorer(shape, TopAbs_FACE, TopAbs_SHELL).More()) return "a face outside any shell";
  if (TopExp_Explorer(shape, TopAbs_WIRE, TopAbs_FACE).More()) return "a wire outside any face";
  // Faces: surface, wires, edges.
  int index = 0;
  for (TopExp_Explorer fx(shape, TopAbs_FACE); fx.More(); fx.Next(), ++index)
    if (std::string d = faceDefect(TopoDS::Face(fx.Current())); !d.empty())
      return "face " + std::to_string(index + 1) + ": " + d;
  // Shells: orientation and manifold edges.
  for (TopExp_Explorer sx(shape, TopAbs_SHELL); sx.More(); sx.Next())
    if (std::string d = shellDefect(sx.Current()); !d.empty()) return "a shell: " + d;
  return {};
}

}  // namespace sv::occ::detail
