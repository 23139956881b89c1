#pragma once
/// \file step_reader.h
/// Reading a STEP file (AP203/AP214/AP242) into the project's model. No OpenCASCADE type
/// appears here; every OpenCASCADE exception is turned into a status at this boundary.
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "shadowvol/model.h"

namespace sv::occ {

/// Outcome of readStep. Everything except Ok and Partial leaves the model empty.
enum class ReadStatus {
  Ok,              ///< every face converted
  Partial,         ///< the model is usable but some faces are listed in Model::problems
  FileMissing,     ///< the path does not exist or is not a regular file
  FileUnreadable,  ///< the file exists but cannot be opened or read
  NotStep,         ///< the file does not start with the ISO-10303-21 header
  Truncated,       ///< the file has no END-ISO-10303-21 trailer
  ReadFailed,      ///< OpenCASCADE could not parse the file
  NoShape,         ///< the transfer produced no shape
  NoFaces,         ///< the shape has no face, or none of its faces could be converted
  Failed           ///< any other failure (an OpenCASCADE exception outside a face)
};
const char* toString(ReadStatus s);

/// True for the statuses that come with a usable model (Ok, Partial).
inline bool hasModel(ReadStatus s) { return s == ReadStatus::Ok || s == ReadStatus::Partial; }

/// Options of readStep.
struct ReadOptions {
  /// Heal the transferred shape with ShapeFix_Shape before conversion (default true). Its
  /// solid, shell, face and wire fixes run only when a screen of the shape finds what they
  /// would fix (OpenCASCADE's transfer has run them once already); its same-parameter and
  /// vertex-tolerance passes always run.
  bool heal = true;
  /// Bounding box from BRepBndLib::AddOptimal (tight, exact on the geometry; default true).
  /// When false, or when AddOptimal fails, BRepBndLib::Add (may be loose for B-splines).
  bool optimalBox = true;
  /// Points to place against the shape (e.g. point lights): each is reported in
  /// ReadResult::probes as inside a solid, on the shape's faces, or outside.
  std::vector<glm::dvec3> probes;
  /// "On the faces" means within this fraction of the bounding-box diagonal (default 1e-7).
  double probeOnRel = 1e-7;
  /// Threads converting the faces (0 = all hardware threads); the model is the same for any.
  int threads = 0;
  /// The model cache's directory (created when missing; empty = no cache): a result with a
  /// model is stored there, keyed by the file's content (FNV-1a of its bytes), the conversion's
  /// version and `heal` and `optimalBox`, and a later read of the same content skips STEP. An
  /// entry that fails its checks (checksum, version, key, model) is rebuilt, never trusted.
  /// Reads with probes bypass it (placing points needs OpenCASCADE's shape).
  std::string cacheDir;
};

/// What readStep did with the model cache.
enum class CacheUse {
  Off,      ///< no cache directory, or probes given
  Hit,      ///< the model came from the cache
  Stored,   ///< read from STEP and stored (no entry before)
  Rebuilt,  ///< the entry was stale or corrupt: read from STEP and stored again
  Failed    ///< read from STEP; the entry could not be written (ReadResult::cacheNote says why)
};
/// "off", "hit", "stored", "rebuilt", "not written".
const char* toString(CacheUse c);

/// Where a probe point lies with respect to the shape read.
enum class Placement { Outside, OnFaces, InsideSolid };

/// Result of readStep: a status, a one-line message and the model.
struct ReadResult {
  ReadStatus status = ReadStatus::Failed;
  /// One line "<path>: <reason>" for every status but Ok; on Ok a short summary "<path>: N faces".
  std::string message;
  Model model;
  double readMs = 0;     ///< parsing, transfer and healing (or reading the cache entry), in milliseconds
  double convertMs = 0;  ///< conversion to the project's model, in milliseconds
  /// The stages of readMs: the file's text checked and parsed (STEPCAFControl_Reader::ReadFile),
  /// transferred to shapes with their names and colours, healed (ShapeFix_Shape); milliseconds.
  double parseMs = 0, transferMs = 0, healMs = 0;
  std::vector<Placement> probes;  ///< one per ReadOptions::probes (with a model only)
  CacheUse cache = CacheUse::Off;  ///< what the model cache did (ReadOptions::cacheDir)
  std::string cacheNote;          ///< why an entry was rebuilt or not written; else empty

  bool ok() const { return status == ReadStatus::Ok; }
};

/// Read a STEP file through XCAF (names and colours kept), heal it, and convert every face in
/// TopExp_Explorer(shape, TopAbs_FACE) order to a trimmed B-spline face with explicit edges.
///
/// - Face::surface holds homogeneous poles in the (u, v) parameterisation of the converted
///   surface; every pcurve of the face is in that same (u, v) and is parameterised like the
///   edge's 3D curve (same parameter) on [Edge::t0, Edge::t1].
/// - Face::reversed is true when the face is REVERSED in the shape: its outward normal is
///   −(Su × Sv). Loops are taken from the FORWARD face, so material lies to the left in uv
///   with respect to Su × Sv.
/// - Face::name is the face's own name in the file, else the name of the part or solid it
///   belongs to; Face::color likewise (face colour, else the solid's, else the part's).
///   Names and colours of instances placed by an assembly are looked up on the part only.
/// - Face::solid is the index of its solid (0..solidCount−1); faces in a shell outside any
///   solid get solidCount + the index of that shell among such shells; −1 otherwise.
/// - Faces that cannot be converted are listed in Model::problems (0-based) and the status
///   is Partial; the message names the first of them with its 1-based index.
/// Never throws for bad input.
ReadResult readStep(const std::string& path, const ReadOptions& options = {});

/// Where a model comes from: a STEP file, or STEP or BREP text held in memory (the Python
/// module's inputs: text it was given, FreeCAD's `Part.Shape.exportBrepToString()`).
struct ModelSource {
  enum class Kind { StepFile, StepText, BrepText };
  Kind kind = Kind::StepFile;
  std::string data;   ///< the path (StepFile) or the text
  std::string label;  ///< names a text in messages and in Model::source (a file: its path)
  /// The name messages give the model: the path of a file, the label of a text.
  const std::string& name() const { return kind == Kind::StepFile ? data : label; }
};

/// readStep for a file (the cache included); for text, the same checks, transfer, healing and
/// conversion without any file (BREP text: one unnamed shape, no colours, a ReadFailed
/// "<label>: not BREP text (...)" when it is not BREP). Never throws for bad input.
ReadResult readModel(const ModelSource& source, const ReadOptions& options = {});

}  // namespace sv::occ
