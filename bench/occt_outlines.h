#pragma once
/// \file occt_outlines.h
/// OpenCASCADE's own outline algorithms on a whole shape, for a directional light seen as an
/// orthographic view along the light: HLRBRep_Algo (exact HLR on the B-rep) and HLRBRep_PolyAlgo
/// (HLR on a BRepMesh triangulation of a given deflection). Both return 2D drawings in the
/// projector's plane; their outline edges (visible and hidden, OutLineV/HCompound) are sampled
/// into points of that plane, in the basis (XDirection, YDirection) of gp_Ax2(origin, V).
#include <TopoDS_Shape.hxx>
#include <gp_Ax2.hxx>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace svbench {

struct OutlineRun {
  bool ok = false;
  std::string error;
  double ms = 0;      ///< whole run (meshing included for PolyAlgo)
  double meshMs = 0;  ///< PolyAlgo: BRepMesh_IncrementalMesh alone
  int edges = 0;      ///< outline edges (visible + hidden)
  long triangles = 0; ///< PolyAlgo: triangles of the mesh
  std::vector<glm::dvec2> points;  ///< samples of the outline edges in the projector's plane
};

/// The projection frame used for the light travelling along V (unit).
gp_Ax2 projectionFrame(const glm::dvec3& V);

/// HLRBRep_Algo outlines of shape (samplesPerEdge points per output edge).
OutlineRun hlrExactOutlines(const TopoDS_Shape& shape, const glm::dvec3& V, int samplesPerEdge);
/// HLRBRep_PolyAlgo outlines on a fresh BRepMesh_IncrementalMesh of the given linear
/// deflection (model units; angular deflection 0.5 rad, BRepMesh's default). The shape's
/// existing triangulations are removed first (BRepTools::Clean), so each call meshes anew.
OutlineRun hlrPolyOutlines(const TopoDS_Shape& shape, const glm::dvec3& V, double deflection, int samplesPerEdge);

}  // namespace svbench
