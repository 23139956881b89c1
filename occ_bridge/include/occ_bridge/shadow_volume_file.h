#pragma once
/// \file shadow_volume_file.h
/// Shadow volumes (sv::ShadowVolume) to and from STEP: one compound per light named
/// "light N SPEC", each face named "light N KIND count C face F[ edge E][ part P]" (1-based,
/// F and E in the model file's own numbering). The name is composed here and parsed here,
/// once: what crosses this API are the typed fields.
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"
#include "occ_bridge/step_writer.h"
#include "shadowvol/shadow_volumes.h"

namespace sv::occ {

/// "light 1 silhouette count 2 face 3 edge 7 part 2" for v of `model` (light, part 1-based;
/// face and edge as in the model's file: Face::sourceIndex + 1, edge + 1).
std::string shadowVolumeName(const ShadowVolume& v, const Model& model);

/// The compounds of writeSurfacesStep for `set`: group i named "light i+1 " + lightNames[i],
/// its faces set.surfaces of light i in order, named by shadowVolumeName, oriented as cast.
std::vector<SurfaceGroup> shadowVolumeGroups(const ShadowVolumeSet& set, const Model& model,
                                             const std::vector<std::string>& lightNames);

/// A shadow-volume file read back.
struct ShadowVolumeRead {
  ReadResult read;                    ///< the file as a model (its faces: the shadow surfaces)
  /// One per face of read.model whose name is a shadow surface's, in face order: light (0-based),
  /// kind, occlusion, part (0-based or -1) parsed from the name; sourceFace and sourceEdge are
  /// the 0-based numbers in the *original* model's file (-1 when absent); contour is -1.
  std::vector<ShadowVolume> surfaces;
  /// The first face whose name is not a shadow surface's ("" when every face is one).
  std::string notShadowSurface;
  bool ok() const { return hasModel(read.status) && notShadowSurface.empty(); }
};

/// Read a file written by shadowVolumeGroups + writeSurfacesStep (or `shadowvol volume`).
ShadowVolumeRead readShadowVolumesStep(const std::string& path, const ReadOptions& options = {});

}  // namespace sv::occ
