#pragma once
/// \file accessibility.h
/// Accessibility regions (the paper's conclusion; section 5's second approach, trimming the
/// model by its shadow volumes): the faces of a part split along the boundaries of what a
/// tool travelling along a direction d can reach, each piece classified and measured.
///
/// Definition. A point p of the part is accessible from d iff n(p)·d < 0 (outward normal) and
/// the ray p − t·d, t > 0, meets the part nowhere else.
///
/// The cut lines on the faces are exactly the boundaries of the shadow volume of the
/// directional light along d where it meets the part:
///  - the interior silhouettes (n·d = 0, from the solver), split their own faces into front
///    and back;
///  - the shadow boundaries: the first point of the part that each ruling C(t) + s·d, s > 0, of
///    a contour's shadow surface meets (beyond its first hit a ruling is already in shadow, so
///    only first hits can bound a lit region). They are traced along the contour's parameter
///    t with OpenCASCADE's ray/face intersector (every point exact on the face), refined where
///    the polyline would stray more than the tolerance, the points where the first hit jumps
///    (to another face, across an edge, or off a silhouette it grazes) located by bisection
///    in t, and fitted by least-squares B-splines (degree 3–8) to 1e-2 of the tolerance.
/// OpenCASCADE's General Fuse (BRepAlgoAPI_Splitter) splits the faces by those curves (edges
/// lying on faces, no surface/surface intersection), and each piece is classified by the
/// definition at interior points (majority of up to kClassifyPoints, the agreement reported).
/// (Splitting by the shadow surfaces themselves, face against ruled face, was tried first: on
/// the pawn it took minutes and gave invalid faces; the rays are robust and fast.)
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "occ_bridge/step_reader.h"
#include "occ_bridge/step_writer.h"
#include "shadowvol/bspline_curve.h"

namespace sv::occ {

/// One contour of a direction's shadow volume.
struct AccessContour {
  Curve3 curve;
  /// Faces (0-based, the model's order) the contour lies on: its rulings' first touches of
  /// these faces at grazing incidence are the contour itself, not a shadow boundary.
  std::vector<int> faces;
  /// An interior silhouette: the curve lies inside face `faces[0]` and is also a cut line.
  bool cutsItsFace = false;
  /// How far the curve may lie off its faces (model units): a shared edge's own tolerance in
  /// the file. A ray leaving the curve can meet an own face's sliver beyond it within about
  /// this over the sine of its angle with the face: that touch is the contour itself.
  double tolerance = 0;
};

struct AccessDirectionInput {
  glm::dvec3 direction{0, 0, -1};  ///< the direction the tool travels (need not be unit)
  std::vector<AccessContour> contours;
};

struct AccessOptions {
  /// Cut lines are traced to this distance, relative to the model's diagonal.
  double tolRel = 1e-6;
  /// Stop early (the result then says so); may be null.
  const std::atomic<bool>* cancel = nullptr;
  /// Called with a short description of the stage (for progress on a terminal); may be empty.
  std::function<void(const std::string&)> progress;
};

/// One face of the split part.
struct AccessPiece {
  int face = -1;                  ///< the original face (0-based, TopExp_Explorer order)
  double area = 0;                ///< by BRepGProp's adaptive Gauss integration
  std::vector<bool> frontFacing;  ///< per direction: n·d < 0 (majority of the sample points)
  std::vector<bool> accessible;   ///< per direction: front-facing and unoccluded (majority)
  std::vector<int> agreeing;      ///< per direction: sample points that voted with `accessible`
  int points = 0;                 ///< interior sample points classified
  glm::dvec3 point{0};            ///< an interior point
};

struct AccessStats {
  int contours = 0;        ///< contours traced (all directions)
  int cutCurves = 0;       ///< cut curves built (traced runs and interior silhouettes)
  long raysTraced = 0;     ///< rays cast along contours
  long raysClassified = 0; ///< rays cast to classify pieces
  int facesSplit = 0;      ///< faces the cut lines split
  int facesWhole = 0;      ///< faces left whole
  int facesNoRay = 0;      ///< faces back-facing or edge-on at every sample point for every
                           ///< direction: classified without casting a ray
  int pieces = 0;
  int facesSplitUnchecked = 0;  ///< faces whose best split still fails the check (reported)
  int splitAttempts = 0;      ///< splitter runs (another fuzzy value when the pieces do not check)
  int piecesHealed = 0;       ///< pieces the shape checker rejected, healed by ShapeFix_Face
  int disagreeingPieces = 0;  ///< pieces whose sample points did not all vote alike
  int cornerRunsDropped = 0;  ///< traced runs lying wholly next to one contour end (noise)
  int runEndsSnapped = 0;     ///< traced runs' ends moved onto a contour end or a silhouette
  double traceMs = 0, splitMs = 0, classifyMs = 0;
};

struct AccessSplitResult {
  bool ok = false;
  std::string message;             ///< "<path>: <reason>" unless ok
  std::vector<double> faceAreas;   ///< per original face
  /// Per original face: how far its area is defined at all, Σ over its edges of
  /// max(tolerance, measured pcurve/3D-curve deviation) × length (model units²). A file's
  /// edges may lie up to their tolerance off the faces' trims, so any piece boundary along them
  /// may move by as much; the pieces must sum to the face's area within this (plus a relative
  /// floor).
  std::vector<double> faceAreaUncertainty;
  std::vector<AccessPiece> pieces; ///< ordered by face, then as the splitter made them
  std::vector<std::string> warnings;
  AccessStats stats;
  double diagonal = 0;
};

/// The split part, kept (with OpenCASCADE inside) until it is written.
class AccessSplit {
 public:
  AccessSplit();
  ~AccessSplit();
  AccessSplit(const AccessSplit&) = delete;
  AccessSplit& operator=(const AccessSplit&) = delete;

  /// Read `path` again (healed as readStep does: the same faces in the same order), trace the
  /// cut lines of every direction, split the faces and classify the pieces.
  AccessSplitResult run(const std::string& path, const std::vector<AccessDirectionInput>& directions,
                        const AccessOptions& options = {});

  /// Write the split part (one shape, solids kept) with each piece named and coloured as given
  /// (one entry per AccessSplitResult::pieces), followed by the curve groups (e.g. parting
  /// lines). Temporary file and rename, as the other writers.
  WriteResult write(const std::string& path, const std::string& partName, const std::vector<std::string>& pieceNames,
                    const std::vector<std::array<double, 3>>& pieceColors, const std::vector<CurveGroup>& curves) const;

  struct Impl;  ///< OpenCASCADE's side (opaque here)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sv::occ
