#pragma once
/// \file step_writer.h
/// Writing curves and surfaces of the project to STEP (AP214, through XCAF so that names and
/// colours survive). No OpenCASCADE type appears here.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "shadowvol/bspline_curve.h"
#include "shadowvol/bspline_surface.h"

namespace sv::occ {

/// One named 3D curve, written as an edge on a B-spline curve.
struct CurveItem {
  std::string name;
  Curve3 curve;
};

/// A named group of curves, written as one top-level assembly named after the group with one
/// part (product) per curve named after the curve; read back as a shape it is one compound of
/// edges. (OCCT 7.6 does not write the names of edges inside a compound, hence the parts.)
struct CurveGroup {
  std::string name;
  std::vector<CurveItem> items;
};

/// One named surface, written as a face on a B-spline surface bounded by its natural domain.
struct SurfaceItem {
  std::string name;
  BSplineSurface surface;
  std::optional<std::array<double, 3>> color;  ///< RGB in [0, 1]; none = no colour written
  bool reversed = false;                       ///< write the face REVERSED (normal −Su × Sv)
};

/// A named group of surfaces, written as one compound of faces (one top-level shape).
struct SurfaceGroup {
  std::string name;
  std::vector<SurfaceItem> items;
};

enum class WriteStatus {
  Ok,
  InvalidInput,   ///< no group, or an invalid curve or surface (named in the message)
  FolderMissing,  ///< the output's folder does not exist
  WriteFailed     ///< OpenCASCADE failed, or the file could not be written or renamed
};
const char* toString(WriteStatus s);

struct WriteResult {
  WriteStatus status = WriteStatus::WriteFailed;
  std::string message;  ///< one line "<path>: <reason>" unless Ok
  bool ok() const { return status == WriteStatus::Ok; }
};

/// Write every group as an assembly of edges, one named part per curve. The file is written to a temporary file in the
/// same folder and renamed onto path, so a failure leaves no partial output (an existing file
/// at path is replaced only on success). Empty groups are written as empty compounds.
WriteResult writeCurvesStep(const std::string& path, const std::vector<CurveGroup>& groups);

/// Write every group as a compound of faces, each with its name, optional colour and
/// orientation. Same temporary-file-and-rename behaviour as writeCurvesStep.
/// When `appendModelFrom` names a STEP file, its (healed) shape is written after the groups as
/// one more top-level shape named `appendModelName`, faces keeping their XCAF names and colours.
WriteResult writeSurfacesStep(const std::string& path, const std::vector<SurfaceGroup>& groups,
                              const std::string& appendModelFrom = {}, const std::string& appendModelName = "model");

}  // namespace sv::occ
