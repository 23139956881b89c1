#pragma once
/// \file step_loading.h
/// Reading a STEP file into a healed OpenCASCADE shape with the names and colours XCAF found
/// for its faces (private to the bridge; the tests use it as the OpenCASCADE-side oracle).
#include <NCollection_DataMap.hxx>
#include <TopTools_ShapeMapHasher.hxx>
#include <TDocStd_Document.hxx>
#include <TopoDS_Shape.hxx>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"

namespace sv::occ::detail {

/// Name and colour XCAF gives a face (its own, else those of the solid or part around it).
struct FaceAttributes {
  std::string name;
  std::optional<std::array<double, 3>> color;
};

/// Keyed by face (orientation ignored, location kept: TopoDS_Shape::IsSame).
using FaceAttributeMap = NCollection_DataMap<TopoDS_Shape, FaceAttributes, TopTools_ShapeMapHasher>;

struct LoadedStep {
  ReadStatus status = ReadStatus::Failed;
  std::string message;  ///< "<path>: <reason>" unless Ok
  TopoDS_Shape shape;   ///< healed shape (all free shapes of the file in one compound if several)
  FaceAttributeMap attributes;
  /// The file's top-level (free) shapes in its order, as transferred (before healing), and
  /// their XCAF names.
  std::vector<TopoDS_Shape> roots;
  std::vector<std::string> rootNames;
  double readMs = 0;
  double parseMs = 0, transferMs = 0, healMs = 0;  ///< the stages of readMs (ReadResult)
  /// What the heal screen found (heal_screen.h), "" when ShapeFix_Shape's topological fixes
  /// were not needed (and not run) or not screened (HealPass::Full, options.heal false).
  std::string healDefect;
};

/// How much of ShapeFix_Shape loadStep runs when options.heal: Screened (the default) runs its
/// solid, shell, face and wire fixes only when healDefect finds what they would fix, and
/// always the same-parameter and vertex-tolerance passes after them; Full runs all of it on
/// every shape (what the reader did before the screen; the tests compare the two).
enum class HealPass { Screened, Full };

/// Check that path is a readable, complete ISO-10303-21 file (header and trailer) without
/// OpenCASCADE. Returns Ok or the failing status with its message.
std::pair<ReadStatus, std::string> checkStepFile(const std::string& path);

/// checkStepFile, then STEPCAFControl_Reader into an XCAF document, then ShapeFix_Shape when
/// options.heal (as much of it as `pass` says). status is Ok, or the error status (NoShape when
/// the transfer gives nothing; NoFaces is left to the caller).
LoadedStep loadStep(const std::string& path, const ReadOptions& options, HealPass pass = HealPass::Screened);

/// checkStepFile's header and trailer checks on STEP text held in memory, `label` naming it.
std::pair<ReadStatus, std::string> checkStepText(const std::string& text, const std::string& label);

/// loadStep on STEP text held in memory (STEPCAFControl_Reader reading a stream), `label`
/// naming it in messages (in place of a path).
LoadedStep loadStepText(const std::string& text, const std::string& label, const ReadOptions& options,
                        HealPass pass = HealPass::Screened);

/// Parse BREP text (BRepTools::Read) into `shape`: "" when it holds a face or an edge, else the
/// one-line reason "<label>: not BREP text (...)" / "<label>: the BREP shape has no face and no edge".
std::string parseBrepText(const std::string& brep, const std::string& label, TopoDS_Shape& shape);

/// BREP text as loadStep gives a STEP file: one root without a name, no attributes, healed as
/// options.heal says. ReadFailed with parseBrepText's reason for text that is not BREP.
LoadedStep loadBrepText(const std::string& brep, const std::string& label, const ReadOptions& options);

/// loadStep, loadStepText or loadBrepText, as `source` says (a file: no cache).
LoadedStep loadSource(const ModelSource& source, const ReadOptions& options);

/// The free shapes of an XCAF document built in memory, with their names and the attributes
/// of their faces, as loadStep collects them from a file (no healing). Inside or outside guarded().
LoadedStep collectDocument(const Handle(TDocStd_Document)& doc, const std::string& label);

}  // namespace sv::occ::detail
