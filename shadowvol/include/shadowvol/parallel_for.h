#pragma once
/// \file parallel_for.h
/// A deterministic parallel loop: items taken in index order by a pool of threads, each
/// result written to its own slot by the caller's body, so the output does not depend on the
/// thread count.
#include <algorithm>
#include <atomic>

#include "shadowvol/cancel.h"
#include <thread>
#include <vector>

namespace sv {

/// Worker threads for `requested` (0 = all hardware threads), at most `items`, at least 1.
inline int workerCount(int requested, int items) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(requested > 0 ? requested : hw, std::max(items, 1)));
}

/// body(i) for every i in [0, n) on up to `threads` threads (0 = all hardware threads). body
/// must only write state of item i (or synchronise itself); `cancel` (may be null) stops
/// handing out items.
template <class Body>
void parallelFor(int n, int threads, const Body& body, const CancelToken* cancel = nullptr) {
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (;;) {
      if (stopRequested(cancel)) return;
      const int i = next.fetch_add(1);
      if (i >= n) return;
      body(i);
    }
  };
  const int k = workerCount(threads, n);
  std::vector<std::thread> pool;
  for (int t = 1; t < k; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace sv
