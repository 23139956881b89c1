#pragma once
/// \file parallel_rows.h
/// The renderer's per-pixel stages in threads (internal): rows handed out one at a time to
/// `threads` workers (0 = all hardware threads). Each row's pixels depend on nothing another row
/// writes, so the result does not depend on the thread count; per-worker tallies are summed.
#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace sv::render {

/// The number of workers for `threads` (0 = all hardware threads), at most `items`.
inline int workerCount(int threads, size_t items) {
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(threads > 0 ? threads : hw, static_cast<int>(std::max<size_t>(items, 1))));
}

/// row(j, worker) for every row j in [0, rows); returns after every row is done.
template <class F>
void parallelRows(int rows, int threads, F&& row) {
  const int n = workerCount(threads, static_cast<size_t>(rows));
  std::atomic<int> next{0};
  auto work = [&](int worker) {
    for (int j; (j = next.fetch_add(1)) < rows;) row(j, worker);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
}

}  // namespace sv::render
