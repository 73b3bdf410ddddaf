#include "core/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>

namespace sightline {

void parallel_for_ranges(std::size_t n, std::size_t grain,
                         const std::function<void(std::size_t, std::size_t)>& body) {
  if (n == 0) return;
  if (grain == 0) grain = 1;
  if (n <= grain) {
    body(0, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(std::size_t threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0) {
    impl_->control = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, threads);
  }
}

ThreadLimit::~ThreadLimit() = default;

void run_concurrently(std::size_t n, std::size_t concurrency,
                      const std::function<void(std::size_t)>& body) {
  if (n == 0) return;
  const std::size_t workers = std::clamp<std::size_t>(concurrency, 1, n);
  // The global control lifts TBB's worker cap (the core count) for a wider arena; each of the
  // `workers` tasks pulls the next index, so items start in order whatever the scheduling.
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism,
                            std::max(workers, hardware_threads()));
  tbb::task_arena arena(static_cast<int>(workers));
  std::atomic<std::size_t> next{0};
  arena.execute([&] {
    tbb::task_group group;
    for (std::size_t w = 0; w < workers; ++w) {
      group.run([&] {
        for (std::size_t i = next++; i < n; i = next++) body(i);
      });
    }
    group.wait();
  });
}

std::size_t hardware_threads() {
  return static_cast<std::size_t>(tbb::info::default_concurrency());
}

}  // namespace sightline
