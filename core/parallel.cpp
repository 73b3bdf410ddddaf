#include "core/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>

// ThreadSanitizer sees only instrumented code, and Debian's libtbb is not: the hand-off of a
// task to a worker and the caller's wait for it happen inside libtbb, so without help TSan
// reports every parallel_for as racing with the code before and after it (docs/hardening.md).
// These annotations state what TBB guarantees, and no more: the caller's writes happen before
// every task starts, every task's writes happen before the call returns. Tasks stay unordered
// among themselves, so a race between two items is still reported.
#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#define SIGHTLINE_TSAN_RELEASE(addr) __tsan_release(addr)
#define SIGHTLINE_TSAN_ACQUIRE(addr) __tsan_acquire(addr)
#else
#define SIGHTLINE_TSAN_RELEASE(addr) ((void)(addr))
#define SIGHTLINE_TSAN_ACQUIRE(addr) ((void)(addr))
#endif

namespace sightline {

void parallel_for_ranges(std::size_t n, std::size_t grain,
                         const std::function<void(std::size_t, std::size_t)>& body) {
  if (n == 0) return;
  if (grain == 0) grain = 1;
  if (n <= grain) {
    body(0, n);
    return;
  }
  int start = 0, done = 0;  // addresses only: the synchronisation objects for TSan
  SIGHTLINE_TSAN_RELEASE(&start);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      SIGHTLINE_TSAN_ACQUIRE(&start);
                      body(r.begin(), r.end());
                      SIGHTLINE_TSAN_RELEASE(&done);
                    });
  SIGHTLINE_TSAN_ACQUIRE(&done);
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
  int start = 0, done = 0;  // for TSan, as in parallel_for_ranges
  SIGHTLINE_TSAN_RELEASE(&start);
  arena.execute([&] {
    tbb::task_group group;
    for (std::size_t w = 0; w < workers; ++w) {
      group.run([&] {
        SIGHTLINE_TSAN_ACQUIRE(&start);
        for (std::size_t i = next++; i < n; i = next++) body(i);
        SIGHTLINE_TSAN_RELEASE(&done);
      });
    }
    group.wait();
  });
  SIGHTLINE_TSAN_ACQUIRE(&done);
}

std::size_t hardware_threads() {
  return static_cast<std::size_t>(tbb::info::default_concurrency());
}

}  // namespace sightline
