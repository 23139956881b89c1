#pragma once
/// \file model.h
/// The project's model (Definition 1 of the paper): trimmed B-spline faces with explicit
/// adjacency through edges. Built by occ_bridge from STEP; everything here is 0-based.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "shadowvol/box.h"
#include "shadowvol/bspline_curve.h"
#include "shadowvol/bspline_surface.h"

namespace sv {

/// The surface type a face had in the file, before conversion to B-spline.
enum class SurfaceType { Plane, Cylinder, Cone, Sphere, Torus, BSpline, Bezier, Revolution, Extrusion, Offset, Other };
const char* toString(SurfaceType t);

/// How an edge sits in the topology.
enum class EdgeKind {
  Shared,      ///< two different faces: e(t) = S1(u(t), v(t)) = S2(r(t), s(t))
  Free,        ///< one face only: an open boundary
  Seam,        ///< the same face on both sides: a periodic closure, not a boundary
  Degenerate,  ///< collapsed to a point (a pole)
  NonManifold  ///< three or more face uses
};
const char* toString(EdgeKind k);

/// One use of an edge by a face: its pcurve in the face's (u, v) domain.
struct CoEdge {
  int edge = -1;          ///< index into Model::edges
  int face = -1;          ///< index into Model::faces
  Curve2 pcurve;          ///< (u(t), v(t)) on the edge's parameter range [t0, t1]
  bool reversed = false;  ///< the loop traverses the edge against t
};

/// A trimming loop: co-edges in traversal order (the face's material lies to the left in uv
/// for an outward-oriented, non-reversed face).
struct Loop {
  std::vector<int> coedges;  ///< indices into Model::coedges
  bool outer = false;
};

struct Face {
  int sourceIndex = -1;       ///< 0-based index in TopExp_Explorer(shape, TopAbs_FACE) order
  BSplineSurface surface;     ///< the face's surface, converted to B-spline
  bool reversed = false;      ///< outward normal is −(Su × Sv) when true
  SurfaceType originalType = SurfaceType::Other;
  std::vector<Loop> loops;    ///< trimming loops
  int solid = -1;             ///< index of the solid or shell it belongs to (-1 if none)
  std::string name;
  std::optional<std::array<double, 3>> color;  ///< RGB in [0, 1] from XCAF, if any
};

struct Edge {
  EdgeKind kind = EdgeKind::Free;
  std::optional<Curve3> curve;  ///< 3D curve (absent for degenerate edges)
  double t0 = 0, t1 = 0;        ///< parameter range shared with the pcurves
  /// How far the 3D curve and the faces' pcurves may stray from each other (model units; the
  /// file's own edge tolerance, OpenCASCADE's BRep_Tool::Tolerance). 0 when exact.
  double tolerance = 0;
  std::vector<int> coedges;     ///< its uses (2 for shared and seam edges)
};

/// A face that could not be turned into a B-spline face, reported instead of dropped.
struct FaceProblem {
  int face = -1;  ///< index in TopExp_Explorer order over the file's shape (0-based)
  std::string reason;
};

struct Model {
  std::string source;  ///< where it was read from
  std::vector<Face> faces;
  std::vector<Edge> edges;
  std::vector<CoEdge> coedges;
  std::vector<FaceProblem> problems;  ///< faces not converted
  Box box;                            ///< bounding box of the model
  int solidCount = 0, shellCount = 0;
};

/// The outward unit normal of face f at (u, v) (Face::reversed applied); zero where
/// Su × Sv vanishes.
glm::dvec3 outwardUnitNormal(const Face& f, double u, double v);

}  // namespace sv
