#pragma once
/// \file piece_writer.h
/// Writing the pieces of a split part to STEP (issue #16): each piece is a region of one face of
/// the model, defined in that face's own (u, v) domain by loops of 2D B-spline curves (the
/// core's uv arrangement, uv_regions.h), written as a face on the original face's surface.
/// No OpenCASCADE type appears here.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "occ_bridge/brep_exchange.h"
#include "occ_bridge/step_writer.h"
#include "shadowvol/model.h"
#include "shadowvol/uv_regions.h"

namespace sv::occ {

/// One piece of a face.
struct PieceFace {
  int face = -1;                 ///< index into Model::faces
  std::vector<UvLoop> loops;     ///< loops[0] outer; the piece lies to the left in (u, v)
  std::string name;
  std::optional<std::array<double, 3>> color;  ///< RGB in [0, 1]; none = no colour written
};

/// The split part as one top-level shape named partName (each piece a face on the original
/// face's surface bounded by its loops; 3D edge curves built from the pcurves), with XCAF names
/// and colours per piece, followed by the curve groups (e.g. parting lines) as in
/// writeCurvesStep. Temporary file and rename, as the other writers.
///
/// - Each stretch becomes one edge on its `curve` over the curve's whole parameter range (t0,
///   t1 of the stretch are not used); consecutive stretches share a vertex placed between their
///   ends on the surface, with a tolerance covering the gap between them (WriteFailed when the
///   gap exceeds 1e-4 of the model's diagonal: the loop is not closed). A stretch whose points
///   all map onto one 3D point (a collapsed pole side) becomes a degenerate edge; two stretches
///   of a loop running back along the same 3D points elsewhere in (u, v) (the two sides of a
///   periodic face's seam) become one seam edge with two pcurves.
/// - A face that OpenCASCADE's checker rejects is healed with ShapeFix_Face; one that is still
///   invalid is written all the same and named in `warnings` (with the checker's status).
/// - With `sew` (default), the pieces of one solid of the model are sewn (BRepBuilderAPI_Sewing) into a shell, made a
///   solid when it closes, if sewing keeps every piece as one face and leaves a valid shell
///   without free edges; otherwise (e.g. only some faces' pieces given) they are written as loose
///   faces, as are faces outside solids. The top-level shape is a compound of those. Without
///   `sew` every piece is a loose face of that compound (several times faster: sewing checks
///   the shell and the solid again, face by face).
/// - A face with Face::reversed is written REVERSED (outward normal −Su × Sv).
/// InvalidInput for no piece, a face index out of range, a piece without loops, an empty loop,
/// an invalid curve or curve group (the message names the piece, 1-based, and its name).
WriteResult writePiecesStep(const std::string& path, const Model& model, const std::string& partName,
                            const std::vector<PieceFace>& pieces, const std::vector<CurveGroup>& curves = {},
                            bool sew = true, std::vector<std::string>* warnings = nullptr);

/// piecesAsBrep's result: the part as readStepAsBrep would give it back from writePiecesStep's
/// file (one shape; faces named and coloured per piece), and which piece each face is.
struct PiecesAsBrep {
  StepAsBrep shapes;
  std::vector<int> facePieces;        ///< per face of the part, in Shape.Faces order: its index into pieces
  std::vector<std::string> warnings;  ///< writePiecesStep's warnings ("<partName>: ...")
};

/// The part writePiecesStep writes (without curve groups), built in memory: no file; the
/// messages name `partName`. Never throws.
PiecesAsBrep piecesAsBrep(const Model& model, const std::string& partName, const std::vector<PieceFace>& pieces, bool sew = true);

}  // namespace sv::occ
