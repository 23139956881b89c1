#pragma once
/// \file shadow_volumes.h
/// The shadow volumes of a model for several lights (sections 3 and 4 of the paper): every
/// contour of modelContours, oriented out of the shadow, cast by castContour (or, with a clip
/// box, castContourClipped) into a ruled B-spline surface of degree 1 in its second parameter.
/// Each surface carries what it came from as fields — light, kind, occlusion count, source
/// face and edge — so nothing downstream parses names.
#include <optional>
#include <string>
#include <vector>

#include "shadowvol/box.h"
#include "shadowvol/cancel.h"
#include "shadowvol/casting.h"
#include "shadowvol/contours.h"

namespace sv {

/// One shadow surface.
struct ShadowVolume {
  int light = -1;           ///< index into the lights given (0-based)
  int contour = -1;         ///< index into that light's LightContours::contours (-1: read from a file)
  int part = -1;            ///< clipped casts: the part of the contour (0-based); -1 when cast whole
  ContourKind kind = ContourKind::Silhouette;
  int occlusion = 2;        ///< 2 silhouettes and shared edges, 1 boundaries (Contour::occlusion)
  int sourceFace = -1;      ///< index into Model::faces (the lit face for a shared edge)
  int otherFace = -1;       ///< shared edge: the face turned away from the light
  int sourceEdge = -1;      ///< shared edge, boundary: index into Model::edges
  BSplineSurface surface;   ///< R(t, s): t the contour's parameter, s growing away from the light
};

/// The fields of the shadow surface of contour `c` (index `contour` of light `light`, clip part
/// `part` or -1); the surface is left empty.
ShadowVolume shadowVolumeOf(const Contour& c, int light, int contour, int part);

/// A contour that could not be cast (e.g. a point light on it).
struct CastProblem {
  int light = -1, contour = -1, part = -1;
  std::string message;
};

struct ShadowVolumeOptions {
  /// The contours' options (tolerance, threads, time budget per face). Its cancel token, when
  /// interior.cancel is null, is `cancel` below.
  ContourOptions contours;
  /// Rulings at least this long (model units); 0 = castLength(model's box).
  double length = 0;
  /// Rulings end exactly on this box (which must contain the model), castContourClipped.
  std::optional<Box> clip;
  /// Stops the contours at the next face, and the casting at the next light. May be null.
  const CancelToken* cancel = nullptr;
  /// ("contours light N", faces done, faces) per light, then ("cast", lights done, lights).
  ProgressFn progress;
};

struct ShadowVolumeSet {
  enum class Status { Ok, Partial, Cancelled } status = Status::Ok;
  std::vector<ShadowVolume> surfaces;   ///< light by light, contour by contour, part by part
  std::vector<LightContours> contours;  ///< per light, what the surfaces were cast from (shadowVolumes only)
  std::vector<CastProblem> problems;    ///< contours not cast
  double contoursMs = 0, castMs = 0;
};

/// Cast every contour of every light (*contours[i] computed for lights[i]); `length` 0 means
/// castLength(model.box). Appends to `out.surfaces` and `out.problems`; the order is light,
/// contour, part. Stops before the next light when `cancel` stops (status Cancelled).
void castShadowVolumes(const Model& model, const std::vector<Light>& lights, const std::vector<const LightContours*>& contours,
                       double length, const std::optional<Box>& clip, const CancelToken* cancel, ShadowVolumeSet& out);

/// The shadow volumes of `model` for each light: modelContours per light, then
/// castShadowVolumes. Status Partial when faces were not finished, contours had problems or
/// contours could not be cast; Cancelled when the token stopped (what is finished is kept).
ShadowVolumeSet shadowVolumes(const Model& model, const std::vector<Light>& lights, const ShadowVolumeOptions& opt = {});

}  // namespace sv
