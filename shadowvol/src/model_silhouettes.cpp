#include "shadowvol/model_silhouettes.h"

#include <chrono>
#include <mutex>
#include <thread>

namespace sv {

ModelSilhouettes modelSilhouettes(const Model& model, const Light& light, const ModelSilhouetteOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelSilhouettes out;
  const int n = static_cast<int>(model.faces.size());
  out.faces.resize(n);
  SilhouetteOptions fo = opt.face;
  if (!fo.cancel) fo.cancel = opt.cancel;
  if (fo.diagonal <= 0) fo.diagonal = model.box.diagonal();
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, n));
  // Work queue: faces taken in index order; each result lands in its own slot.
  std::atomic<int> next{0};
  std::mutex progressMutex;
  int done = 0;
  auto worker = [&]() {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      if (stopRequested(opt.cancel)) {
        out.faces[i].finished = false;
        out.faces[i].message = "cancelled";
        out.faces[i].cancelled = true;
      } else {
        out.faces[i] = faceSilhouettes(model.faces[i], &model, light, fo);
      }
      if (opt.progress) {
        std::lock_guard<std::mutex> lock(progressMutex);
        opt.progress(++done, n);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& f : out.faces) {
    out.total.patchesVisited += f.stats.patchesVisited;
    out.total.patchesPruned += f.stats.patchesPruned;
    out.total.leaves += f.stats.leaves;
    out.total.singularBoxes += f.stats.singularBoxes;
    out.total.patchesOutsideTrim += f.stats.patchesOutsideTrim;
    out.total.newtonSteps += f.stats.newtonSteps;
    out.edgeOnFaces += f.edgeOn ? 1 : 0;
    out.unfinishedFaces += f.finished ? 0 : 1;
  }
  out.total.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sv
