#pragma once
/// \file model_silhouettes.h
/// Interior silhouettes of every face of a model for one light, faces solved in parallel.
/// Output order is the face order whatever the thread count, so results are deterministic.
#include <atomic>

#include "shadowvol/cancel.h"
#include <functional>
#include <vector>

#include "shadowvol/model.h"
#include "shadowvol/silhouette.h"

namespace sv {

struct ModelSilhouetteOptions {
  SilhouetteOptions face;  ///< per-face options; face.diagonal defaults to the model's diagonal
  int threads = 0;         ///< worker threads; 0 = all hardware threads
  /// Called after each finished face with (faces done, faces total), from worker threads
  /// (serialised by a mutex). May be empty.
  std::function<void(int, int)> progress;
  const CancelToken* cancel = nullptr;  ///< stop early (faces not started are skipped)
};

struct ModelSilhouettes {
  std::vector<FaceSilhouettes> faces;  ///< one per Model::faces entry, same order
  SilhouetteStats total;               ///< sums over faces (millis = wall time)
  int edgeOnFaces = 0, unfinishedFaces = 0;
};

/// Silhouettes of all faces for one light.
ModelSilhouettes modelSilhouettes(const Model& model, const Light& light, const ModelSilhouetteOptions& opt = {});

}  // namespace sv
