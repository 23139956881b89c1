#pragma once
/// \file test_support.h
/// Shapes built with OpenCASCADE, temporary STEP files, and the checks every read model gets:
/// surface evaluation against Geom_BSplineSurface::D2 of the same converted face, and
/// agreement of the pcurves and 3D curves of every edge.
#include <TopoDS_Shape.hxx>

#include <cstdint>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"

namespace sv::test {

/// Relative agreement expected between the project's evaluation and Geom_BSplineSurface::D2
/// (positions and derivatives; relative to the largest magnitude of the quantity on the face,
/// floored by diag / (Lu^a Lv^b) for a derivative of order (a, b) on a domain Lu × Lv).
inline constexpr double kEvalRelative = 1e-12;

/// The same for first and second derivatives. OpenCASCADE evaluates derivatives through local
/// power-basis forms (BSplCLib::Bohm), which lose digits for high degrees (up to 6×10 here) at
/// parameter values far from 0 (u ≈ 250 on spans of a few units): observed up to 5e-12 (first)
/// and 1.8e-10 (second) on the real parts, never on the shapes built in the tests.
inline constexpr double kEvalRelativeFirst = 1e-11;
inline constexpr double kEvalRelativeSecond = 1e-9;

/// Agreement expected between the 3D points of the pcurves of one edge (and its 3D curve),
/// relative to the bounding-box diagonal, for shapes built in the tests (exact geometry).
inline constexpr double kEdgeAgreement = 1e-7;

/// A fresh folder under the system temp folder, unique to this test process.
std::string tempFolder();

/// Write shape to <tempFolder>/<name> with STEPControl_Writer; returns the path.
std::string writeStepFile(const TopoDS_Shape& shape, const std::string& name);

/// The shape's faces converted by the bridge's own per-face conversion, compared one by one
/// with the model: for `samples` seeded random (u, v) per face, derivs(u, v) vs D2.
/// `loaded` is the OCCT shape readStep converted (same face order).
void expectSurfacesMatchOcct(const TopoDS_Shape& shape, const Model& model, int samples, std::uint32_t seed);

/// Largest distance, relative to the box diagonal, between S1(pcurve1(t)) and S2(pcurve2(t))
/// over every edge with two or more uses, and between every edge's 3D curve C(t) and S(pcurve(t)).
struct EdgeAgreement {
  double pcurves = 0;  ///< worst pcurve-vs-pcurve distance / diagonal
  double curve3 = 0;   ///< worst 3D-curve-vs-pcurve distance / diagonal
  int worstEdge = -1;
};
EdgeAgreement measureEdgeAgreement(const Model& model, int samplesPerEdge);

/// The file's own gaps, measured by OpenCASCADE on its converted faces: for each edge (indexed
/// like Model::edges, i.e. TopExp::MapShapesAndAncestors(shape, EDGE, FACE) order), the worst
/// same-parameter distance |C(t) − S(pcurve(t))| over the edge's uses at samplesPerEdge + 1
/// evenly spaced t, with (u, v) clamped to the surface's domain as the project evaluates
/// (OCCT itself extrapolates pcurves that overrun the domain). The bridge must not add to these beyond kEdgeAgreement · diagonal.
std::vector<double> occtEdgeGaps(const TopoDS_Shape& shape, int samplesPerEdge);

/// Count edges of one kind.
int countEdges(const Model& model, EdgeKind kind);

}  // namespace sv::test
