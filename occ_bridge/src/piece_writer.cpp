/// \file piece_writer.cpp
/// Faces of the pieces built from their uv loops, written as one XCAF shape (piece_writer.h).
#include "occ_bridge/piece_writer.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepCheck.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepCheck_ListOfStatus.hxx>
#include <BRepCheck_Result.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <BRepLib.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Precision.hxx>
#include <ShapeFix_Face.hxx>
#include <ShapeFix_Wire.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "geom_conversion.h"
#include "occt_guard.h"
#include "quiet_messages.h"
#include "step_document.h"

namespace sv::occ {
namespace {

using detail::guarded;

// Tolerances. Lengths "Rel" are relative to the model's bounding-box diagonal; every
// tolerance given to OpenCASCADE is floored by its own confusion distance (1e-7).
/// Consecutive stretches whose ends lie farther apart than this do not form a loop: the input
/// is wrong (the core joins ends within its own tolerance, 1e-7 model units by default).
constexpr double kMaxGapRel = 1e-4;
/// A junction's vertex sits at the mean of the stretch ends it joins; its tolerance is this many
/// times the farthest of them (the checker compares each end with the vertex tolerance in 3D
/// and, through the surface's resolution, in uv: the margin absorbs the resolution's estimate).
constexpr double kVertexTolMargin = 2;
/// A stretch whose 3D points (kDegenerateSamples + 1 of them, evenly in its parameter) all lie
/// within this of its start is a collapsed side (a pole): written as a degenerate edge.
/// Junctions of one loop this close in 3D are one vertex (the corners of a periodic face's
/// domain, where OpenCASCADE wants a closed curve, e.g. a whole circle, to start and end on one
/// vertex).
constexpr double kDegenerateRel = 1e-9;
constexpr int kDegenerateSamples = 16;
/// Two stretches of one loop are the two sides of a seam (one edge used twice, as OpenCASCADE
/// writes a periodic closure) when they run through the same 3D points in opposite directions:
/// compared at kTwinSamples + 1 evenly spaced parameters, within kDegenerateRel, while their
/// (u, v) lie at least kTwinApartUv apart (else it is a slit, not a seam).
constexpr int kTwinSamples = 8;
constexpr double kTwinApartUv = 1e-9;
/// The edges' 3D curves are approximated from their pcurves (BRepLib::BuildCurves3d) to this;
/// the areas and the pcurves written do not depend on it (the faces keep their pcurves).
constexpr double kCurve3dRel = 1e-7;
/// Sewing the pieces of one solid: edges closer than this are one, or than kSewEdgeTolFactor
/// times the largest tolerance of the solid's edges in the file (a file's edges may lie up to
/// their tolerance off the faces), but never more than kSewMaxRel.
constexpr double kSewRel = 1e-6, kSewEdgeTolFactor = 2, kSewMaxRel = 1e-3;
/// Sewing may replace an edge by its neighbour's within the sewing tolerance, which moves the
/// piece's boundary: the sewn shell is kept only when no face's area (BRepGProp, to
/// kSewAreaEps) changes by more than kSewAreaRel of it.
constexpr double kSewAreaRel = 1e-9, kSewAreaEps = 1e-12;

double floorTol(double t) { return std::max(t, Precision::Confusion()); }

std::string pieceLabel(size_t i, const PieceFace& p) {
  return "piece " + std::to_string(i + 1) + (p.name.empty() ? std::string() : " (" + p.name + ")");
}

/// The input's shape checks, before OpenCASCADE: empty when the piece can be built.
std::string checkPiece(const Model& model, size_t i, const PieceFace& p) {
  const std::string label = pieceLabel(i, p);
  if (p.face < 0 || p.face >= static_cast<int>(model.faces.size()))
    return label + ": face " + std::to_string(p.face) + " is not a face of the model";
  if (!model.faces[p.face].surface.isValid()) return label + ": invalid B-spline surface";
  if (p.loops.empty()) return label + ": no loop";
  for (size_t l = 0; l < p.loops.size(); ++l) {
    if (p.loops[l].stretches.empty()) return label + ": loop " + std::to_string(l + 1) + " is empty";
    for (size_t s = 0; s < p.loops[l].stretches.size(); ++s)
      if (!p.loops[l].stretches[s].curve.isValid())
        return label + ": loop " + std::to_string(l + 1) + " stretch " + std::to_string(s + 1) + ": invalid curve";
  }
  return {};
}

/// One stretch on OpenCASCADE's side.
struct Stretch {
  const UvStretch* source = nullptr;
  Handle(Geom2d_BSplineCurve) curve;
  double p0 = 0, p1 = 0;
  gp_Pnt start, end;  ///< S(curve(p0)), S(curve(p1))
  bool degenerate = false;
};

Stretch makeStretch(const UvStretch& s, const Handle(Geom_Surface)& surface, double degenerateTol) {
  Stretch out;
  out.source = &s;
  out.curve = detail::toOcct(s.curve);
  out.p0 = out.curve->FirstParameter();
  out.p1 = out.curve->LastParameter();
  auto at = [&](double t) {
    const gp_Pnt2d uv = out.curve->Value(t);
    return surface->Value(uv.X(), uv.Y());
  };
  out.start = at(out.p0);
  out.end = at(out.p1);
  out.degenerate = true;
  for (int k = 1; k <= kDegenerateSamples && out.degenerate; ++k)
    out.degenerate = at(out.p0 + (out.p1 - out.p0) * k / kDegenerateSamples).Distance(out.start) <= degenerateTol;
  return out;
}

/// The vertex at `mean` with tolerance `tol`: one of the piece's vertices already made (`pool`,
/// e.g. where a hole touches the outer loop) when within sameTol of it, its tolerance widened to
/// cover; else a new one, added to the pool.
TopoDS_Vertex pooledVertex(const gp_Pnt& mean, double tol, double sameTol, std::vector<TopoDS_Vertex>& pool) {
  BRep_Builder builder;
  for (const TopoDS_Vertex& v : pool) {
    const double d = BRep_Tool::Pnt(v).Distance(mean);
    if (d > sameTol) continue;
    if (d + tol > BRep_Tool::Tolerance(v)) builder.UpdateVertex(v, d + tol);
    return v;
  }
  TopoDS_Vertex v;
  builder.MakeVertex(v, mean, tol);
  pool.push_back(v);
  return v;
}

/// The vertices of one loop: junction j joins the end of stretch j and the start of stretch
/// j + 1 (cyclically); the junctions at both ends of a degenerate stretch, and junctions that
/// coincide in 3D (within `sameTol`, also with the piece's other loops through `pool`), are one
/// vertex. Returns per junction its vertex, or an error.
bool loopVertices(const std::vector<Stretch>& st, double maxGap, double sameTol, std::vector<TopoDS_Vertex>& pool,
                  std::vector<TopoDS_Vertex>& vertex, std::string& error) {
  const size_t n = st.size();
  for (size_t j = 0; j < n; ++j) {
    const double gap = st[j].end.Distance(st[(j + 1) % n].start);
    if (gap > maxGap) {
      error = "stretches " + std::to_string(j + 1) + " and " + std::to_string((j + 1) % n + 1) +
              " do not meet (gap " + std::to_string(gap) + ")";
      return false;
    }
  }
  // Group the junctions (union-find).
  std::vector<size_t> group(n);
  std::iota(group.begin(), group.end(), size_t{0});
  auto root = [&](size_t j) {
    while (group[j] != j) j = group[j] = group[group[j]];
    return j;
  };
  for (size_t k = 0; k < n; ++k)
    if (st[k].degenerate) group[root((k + n - 1) % n)] = root(k);
  for (size_t j = 0; j < n; ++j)
    for (size_t k = j + 1; k < n; ++k)
      if (st[j].end.Distance(st[k].end) <= sameTol) group[root(j)] = root(k);
  // Each group's ends, their mean and spread.
  std::map<size_t, std::vector<gp_Pnt>> ends;
  for (size_t j = 0; j < n; ++j) {
    ends[root(j)].push_back(st[j].end);
    ends[root(j)].push_back(st[(j + 1) % n].start);
  }
  std::map<size_t, TopoDS_Vertex> made;
  for (const auto& [g, pts] : ends) {
    gp_XYZ mean(0, 0, 0);
    for (const gp_Pnt& p : pts) mean += p.XYZ();
    mean /= static_cast<double>(pts.size());
    double spread = 0;
    for (const gp_Pnt& p : pts) spread = std::max(spread, p.Distance(gp_Pnt(mean)));
    made[g] = pooledVertex(gp_Pnt(mean), floorTol(kVertexTolMargin * spread), sameTol, pool);
  }
  vertex.resize(n);
  for (size_t j = 0; j < n; ++j) vertex[j] = made[root(j)];
  return true;
}

/// A degenerate edge (a pole): its pcurve only, both ends on one vertex.
TopoDS_Edge degenerateEdge(const Stretch& s, const Handle(Geom_Surface)& surface, const TopoDS_Vertex& v) {
  BRep_Builder builder;
  TopoDS_Edge e;
  builder.MakeEdge(e);
  builder.UpdateEdge(e, s.curve, surface, TopLoc_Location(), BRep_Tool::Tolerance(v));
  builder.Add(e, v.Oriented(TopAbs_FORWARD));
  builder.Add(e, v.Oriented(TopAbs_REVERSED));
  builder.Range(e, s.p0, s.p1);
  builder.Degenerated(e, true);
  return e;
}

/// True when b runs back along a through the same 3D points elsewhere in (u, v) (a seam).
bool seamTwins(const Stretch& a, const Stretch& b, const Handle(Geom_Surface)& surface, double tol) {
  if (a.degenerate || b.degenerate) return false;
  bool apart = false;
  for (int k = 0; k <= kTwinSamples; ++k) {
    const double f = static_cast<double>(k) / kTwinSamples;
    const gp_Pnt2d ua = a.curve->Value(a.p0 + f * (a.p1 - a.p0)), ub = b.curve->Value(b.p1 - f * (b.p1 - b.p0));
    if (surface->Value(ua.X(), ua.Y()).Distance(surface->Value(ub.X(), ub.Y())) > tol) return false;
    apart = apart || ua.Distance(ub) > kTwinApartUv;
  }
  return apart;
}

/// For each stretch, the index of its seam twin later in the loop (−1 when none), pairing only
/// twins whose ends are the same vertices crosswise.
std::vector<int> seamPairs(const std::vector<Stretch>& st, const std::vector<TopoDS_Vertex>& vertex,
                           const Handle(Geom_Surface)& surface, double tol) {
  const size_t n = st.size();
  std::vector<int> twin(n, -1);
  std::vector<bool> used(n, false);
  for (size_t a = 0; a < n; ++a) {
    if (used[a]) continue;
    for (size_t b = a + 1; b < n; ++b) {
      if (used[b] || !vertex[(a + n - 1) % n].IsSame(vertex[b]) || !vertex[a].IsSame(vertex[(b + n - 1) % n])) continue;
      if (!seamTwins(st[a], st[b], surface, tol)) continue;
      twin[a] = static_cast<int>(b);
      used[a] = used[b] = true;
      break;
    }
  }
  return twin;
}

/// A seam edge: built along a's pcurve, with b's (reversed onto a's parameter) as its second
/// pcurve; a uses it FORWARD, b REVERSED.
TopoDS_Edge seamEdge(const TopoDS_Edge& alongA, const Stretch& a, const Stretch& b, const Handle(Geom_Surface)& surface) {
  const Handle(Geom2d_BSplineCurve) back = detail::toOcct(reparameterize(reverseCurve(b.source->curve), a.p0, a.p1));
  BRep_Builder builder;
  builder.UpdateEdge(alongA, a.curve, back, surface, TopLoc_Location(), BRep_Tool::Tolerance(alongA));
  builder.Range(alongA, surface, TopLoc_Location(), a.p0, a.p1);
  return alongA;
}

/// One loop as a closed wire of edges on the surface (pcurves only; 3D curves come later).
bool buildWire(const UvLoop& loop, const Handle(Geom_Surface)& surface, double diagonal,
               std::vector<TopoDS_Vertex>& pool, TopoDS_Wire& wire, std::string& error) {
  const double degenerateTol = floorTol(kDegenerateRel * diagonal);
  std::vector<Stretch> st;
  for (const UvStretch& s : loop.stretches) st.push_back(makeStretch(s, surface, degenerateTol));
  if (std::all_of(st.begin(), st.end(), [](const Stretch& s) { return s.degenerate; })) {
    error = "every stretch collapses to a point";
    return false;
  }
  std::vector<TopoDS_Vertex> vertex;
  if (!loopVertices(st, floorTol(kMaxGapRel * diagonal), degenerateTol, pool, vertex, error)) return false;
  const size_t n = st.size();
  const std::vector<int> twin = seamPairs(st, vertex, surface, degenerateTol);
  std::vector<TopoDS_Edge> edges(n);
  for (size_t k = 0; k < n; ++k) {
    if (!edges[k].IsNull()) continue;  // the second side of a seam
    const TopoDS_Vertex& v0 = vertex[(k + n - 1) % n];
    const TopoDS_Vertex& v1 = vertex[k];
    if (st[k].degenerate) {
      edges[k] = degenerateEdge(st[k], surface, v0);
      continue;
    }
    BRepBuilderAPI_MakeEdge make(st[k].curve, surface, v0, v1, st[k].p0, st[k].p1);
    if (!make.IsDone() && make.Error() == BRepBuilderAPI_DifferentPointsOnClosedCurve) {
      // The stretch closes on the surface (a whole circle): one vertex at both of its ends.
      BRepBuilderAPI_MakeEdge closed(st[k].curve, surface, v0, v0, st[k].p0, st[k].p1);
      if (closed.IsDone()) {
        edges[k] = closed.Edge();
        continue;
      }
    }
    if (!make.IsDone()) {
      error = "stretch " + std::to_string(k + 1) + ": cannot make an edge (BRepBuilderAPI_EdgeError " +
              std::to_string(static_cast<int>(make.Error())) + ")";
      return false;
    }
    edges[k] = make.Edge();
    if (twin[k] >= 0) {
      edges[k] = seamEdge(edges[k], st[k], st[twin[k]], surface);
      edges[twin[k]] = TopoDS::Edge(edges[k].Reversed());
    }
  }
  BRep_Builder builder;
  builder.MakeWire(wire);
  for (const TopoDS_Edge& e : edges) builder.Add(wire, e);
  wire.Closed(true);
  return true;
}

/// Heal a face the checker rejects (ShapeFix_Face, its wires by ShapeFix_Wire); keeps the
/// wires' orientation, which the loops give.
TopoDS_Face healFace(const TopoDS_Face& face, double precision) {
  ShapeFix_Face fix(face);
  fix.SetPrecision(precision);
  fix.SetMaxTolerance(floorTol(precision * 1e3));
  fix.FixOrientationMode() = 0;
  fix.FixMissingSeamMode() = 0;
  fix.FixWireTool()->FixReorderMode() = 0;
  fix.Perform();
  return fix.Face();
}

/// What OpenCASCADE's checker finds wrong with a face or its wires and edges (the first
/// statuses, by their BRepCheck_Status names).
std::string checkStatus(const TopoDS_Face& f) {
  BRepCheck_Analyzer a(f);
  std::string out;
  auto add = [&](const TopoDS_Shape& s, const char* what) {
    const Handle(BRepCheck_Result)& r = a.Result(s);
    if (r.IsNull()) return;
    for (BRepCheck_ListIteratorOfListOfStatus it(r->StatusOnShape(s)); it.More(); it.Next())
      if (it.Value() != BRepCheck_NoError && out.size() < 200) {
        Standard_SStream ss;
        BRepCheck::Print(it.Value(), ss);
        std::string t = ss.str();
        while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
        out += (out.empty() ? "" : ", ") + std::string(what) + " " + t;
      }
  };
  add(f, "face");
  for (TopExp_Explorer x(f, TopAbs_WIRE); x.More(); x.Next()) add(x.Current(), "wire");
  for (TopExp_Explorer x(f, TopAbs_EDGE); x.More(); x.Next()) add(x.Current(), "edge");
  return out.empty() ? "no status" : out;
}

/// The piece as a face: its surface, outer loop and holes, 3D curves built, healed if needed,
/// oriented like the model's face.
bool buildFace(const PieceFace& piece, const Face& face, const Handle(Geom_Surface)& surface, double diagonal,
               TopoDS_Face& out, std::string& error, std::string& defect) {
  std::vector<TopoDS_Wire> wires(piece.loops.size());
  std::vector<TopoDS_Vertex> pool;  // the piece's vertices: loops touching at a point share it
  for (size_t l = 0; l < piece.loops.size(); ++l)
    if (!buildWire(piece.loops[l], surface, diagonal, pool, wires[l], error)) {
      error = "loop " + std::to_string(l + 1) + ": " + error;
      return false;
    }
  // Inside = false: the loops' orientation is the contract (material to the left), not guessed.
  BRepBuilderAPI_MakeFace make(surface, wires[0], /*Inside=*/false);
  for (size_t l = 1; l < wires.size() && make.IsDone(); ++l) make.Add(wires[l]);
  if (!make.IsDone()) {
    error = "cannot make a face (BRepBuilderAPI_FaceError " + std::to_string(static_cast<int>(make.Error())) + ")";
    return false;
  }
  TopoDS_Face f = make.Face();
  const double tol3d = floorTol(kCurve3dRel * diagonal);
  BRepLib::BuildCurves3d(f, tol3d);
  if (!BRepCheck_Analyzer(f).IsValid()) {
    f = healFace(f, tol3d);
    if (!BRepCheck_Analyzer(f).IsValid()) {
      // Written all the same and reported: the piece's geometry is right (its loops are the
      // core's), a part of the file a reader may reject is better than no file at all.
      defect = "the face is not valid (OpenCASCADE's checker: " + checkStatus(f) + "), even after ShapeFix_Face";
    }
  }
  if (face.reversed) f.Reverse();
  out = f;
  return true;
}

double faceArea(const TopoDS_Face& f) {
  GProp_GProps props;
  BRepGProp::SurfaceProperties(f, props, kSewAreaEps);
  return props.Mass();
}

/// A closed shell as a solid oriented outwards (BRepLib::OrientClosedSolid), or the shell as it
/// is when it is open or the solid does not check.
TopoDS_Shape solidOf(const TopoDS_Shell& shell) {
  if (!BRep_Tool::IsClosed(shell)) return shell;
  BRep_Builder builder;
  TopoDS_Solid solid;
  builder.MakeSolid(solid);
  builder.Add(solid, shell);
  if (!BRepLib::OrientClosedSolid(solid) || !BRepCheck_Analyzer(solid).IsValid()) return shell;
  return solid;
}

/// The faces of one solid of the model, sewn (several faces) or put (one face, already closed
/// by its seams) into a shell, made a solid when closed. When sewing drops, merges or breaks any
/// face, leaves free edges or an invalid shell, the faces are kept as they are. `faces` is
/// updated to each face's image in the shapes returned.
std::vector<TopoDS_Shape> shellOf(std::vector<TopoDS_Face>& faces, double sewTol) {
  const std::vector<TopoDS_Shape> asTheyAre(faces.begin(), faces.end());
  BRep_Builder builder;
  if (faces.size() == 1) {
    TopoDS_Shell shell;
    builder.MakeShell(shell);
    builder.Add(shell, faces[0]);
    return BRep_Tool::IsClosed(shell) ? std::vector<TopoDS_Shape>{solidOf(shell)} : asTheyAre;
  }
  BRepBuilderAPI_Sewing sew(sewTol);
  for (const TopoDS_Face& f : faces) sew.Add(f);
  sew.Perform();
  const TopoDS_Shape sewn = sew.SewedShape();
  if (sewn.ShapeType() != TopAbs_SHELL || sew.NbFreeEdges() > 0 || sew.NbMultipleEdges() > 0) return asTheyAre;
  std::vector<TopoDS_Face> images;
  for (const TopoDS_Face& f : faces) {
    const TopoDS_Shape& m = sew.IsModified(f) ? sew.Modified(f) : f;
    if (m.ShapeType() != TopAbs_FACE) return asTheyAre;
    images.push_back(TopoDS::Face(m));
  }
  int count = 0;
  for (TopExp_Explorer ex(sewn, TopAbs_FACE); ex.More(); ex.Next()) ++count;
  if (count != static_cast<int>(faces.size()) || !BRepCheck_Analyzer(sewn).IsValid()) return asTheyAre;
  for (size_t i = 0; i < faces.size(); ++i) {
    const double before = faceArea(faces[i]), after = faceArea(images[i]);
    if (std::abs(after - before) > kSewAreaRel * std::abs(before)) return asTheyAre;
  }
  faces = images;
  return {solidOf(TopoDS::Shell(sewn))};
}

/// The sewing tolerance for the given pieces (kSewRel, kSewEdgeTolFactor, kSewMaxRel).
double sewTolerance(const Model& model, const std::vector<size_t>& members, const std::vector<PieceFace>& pieces) {
  const double diagonal = model.box.diagonal();
  double edgeTol = 0;
  for (size_t i : members)
    for (const Loop& l : model.faces[pieces[i].face].loops)
      for (int c : l.coedges) edgeTol = std::max(edgeTol, model.edges[model.coedges[c].edge].tolerance);
  return floorTol(std::min(std::max(kSewRel * diagonal, kSewEdgeTolFactor * edgeTol), kSewMaxRel * diagonal));
}

/// Every piece as a face (per piece, in order), grouped into the part's top-level compound.
bool buildPart(const Model& model, const std::vector<PieceFace>& pieces, bool sew, TopoDS_Compound& part,
               std::vector<TopoDS_Face>& faces, std::string& error, std::vector<std::string>& warnings) {
  const double diagonal = model.box.diagonal();
  std::map<int, Handle(Geom_Surface)> surfaces;  // one surface per model face, shared by its pieces
  faces.assign(pieces.size(), TopoDS_Face());
  std::map<int, std::vector<size_t>> bySolid;    // solid → its pieces
  for (size_t i = 0; i < pieces.size(); ++i) {
    const PieceFace& p = pieces[i];
    Handle(Geom_Surface)& surface = surfaces[p.face];
    if (surface.IsNull()) surface = detail::toOcct(model.faces[p.face].surface);
    std::string defect;
    const bool built = buildFace(p, model.faces[p.face], surface, diagonal, faces[i], error, defect);
    if (!defect.empty()) warnings.push_back(pieceLabel(i, p) + ": " + defect);
    if (!built) {
      error = pieceLabel(i, p) + ": " + error;
      return false;
    }
    bySolid[model.faces[p.face].solid].push_back(i);
  }
  BRep_Builder builder;
  builder.MakeCompound(part);
  for (const auto& [solid, members] : bySolid) {
    std::vector<TopoDS_Face> group;
    for (size_t i : members) group.push_back(faces[i]);
    const std::vector<TopoDS_Shape> shapes =
        solid >= 0 && sew ? shellOf(group, sewTolerance(model, members, pieces))
                   : std::vector<TopoDS_Shape>(group.begin(), group.end());
    for (size_t k = 0; k < members.size(); ++k) faces[members[k]] = group[k];
    for (const TopoDS_Shape& s : shapes) builder.Add(part, s);
  }
  return true;
}

}  // namespace

namespace {

/// The part of writePiecesStep and piecesAsBrep, built before any document so that a piece that
/// cannot be built is reported as such (WriteFailed naming it) and not as a failure of the writer.
struct BuiltPart {
  WriteResult result{WriteStatus::Ok, {}};
  TopoDS_Compound part;
  std::vector<TopoDS_Face> faces;  ///< per piece, as in the part
  std::vector<std::string> warnings;
};

BuiltPart buildPieces(const std::string& label, const Model& model, const std::vector<PieceFace>& pieces, bool sew) {
  BuiltPart b;
  if (pieces.empty()) {
    b.result = {WriteStatus::InvalidInput, label + ": nothing to write (no piece)"};
    return b;
  }
  for (size_t i = 0; i < pieces.size(); ++i)
    if (const std::string problem = checkPiece(model, i, pieces[i]); !problem.empty()) {
      b.result = {WriteStatus::InvalidInput, label + ": " + problem};
      return b;
    }
  std::string error;
  bool built = false;
  const bool ran = guarded(
      [&] {
        const detail::QuietMessages quiet;
        built = buildPart(model, pieces, sew, b.part, b.faces, error, b.warnings);
      },
      error);
  if (!ran || !built) b.result = {WriteStatus::WriteFailed, label + ": " + (error.empty() ? "OpenCASCADE failed" : error)};
  return b;
}

/// The document of a built part: the part named partName, its pieces named and coloured, then
/// the curve groups. The arguments must outlive the filler.
detail::DocumentFiller partFiller(const BuiltPart& b, const std::string& partName, const std::vector<PieceFace>& pieces,
                                  const std::vector<CurveGroup>& curves) {
  return [&b, &partName, &pieces, &curves](const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)& colors,
                                           std::string& fillError) {
    const TDF_Label label = shapes->AddShape(b.part, /*makeAssembly=*/false);
    detail::setName(label, partName);
    for (size_t i = 0; i < pieces.size(); ++i) detail::nameSubShape(shapes, colors, label, b.faces[i], pieces[i].name, pieces[i].color);
    if (!detail::addCurveGroups(shapes, curves, fillError)) return false;
    shapes->UpdateAssemblies();
    return true;
  };
}

}  // namespace

WriteResult writePiecesStep(const std::string& path, const Model& model, const std::string& partName,
                            const std::vector<PieceFace>& pieces, const std::vector<CurveGroup>& curves, bool sew,
                            std::vector<std::string>* warningsOut) {
  const BuiltPart b = buildPieces(path, model, pieces, sew);
  if (!b.result.ok()) return b.result;
  WriteResult result = detail::writeDocument(path, partFiller(b, partName, pieces, curves));
  if (warningsOut && result.ok())
    for (const std::string& w : b.warnings) warningsOut->push_back(path + ": " + w);
  return result;
}

PiecesAsBrep piecesAsBrep(const Model& model, const std::string& partName, const std::vector<PieceFace>& pieces, bool sew) {
  PiecesAsBrep out;
  const BuiltPart b = buildPieces(partName, model, pieces, sew);
  if (!b.result.ok()) {
    out.shapes.message = b.result.message;
    return out;
  }
  out.shapes = detail::documentAsBrep(partFiller(b, partName, pieces, {}), partName);
  if (!out.shapes.ok()) return out;
  for (const std::string& w : b.warnings) out.warnings.push_back(partName + ": " + w);
  // Which piece each face of the part is, in Shape.Faces order (TopExp::MapShapes).
  std::string error;
  const bool mapped = guarded(
      [&] {
        TopTools_IndexedMapOfShape faces;
        TopExp::MapShapes(b.part, TopAbs_FACE, faces);
        out.facePieces.assign(static_cast<size_t>(faces.Extent()), -1);
        for (size_t i = 0; i < b.faces.size(); ++i)
          if (const int k = faces.FindIndex(b.faces[i]); k > 0) out.facePieces[static_cast<size_t>(k - 1)] = static_cast<int>(i);
      },
      error);
  if (!mapped) {
    out.shapes.status = ReadStatus::Failed;
    out.shapes.message = partName + ": mapping the pieces to the faces failed: " + error;
  }
  return out;
}

}  // namespace sv::occ
