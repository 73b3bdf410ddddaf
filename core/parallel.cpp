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
// The interface takes void*, but only uses the address as a key.
#define SIGHTLINE_TSAN_RELEASE(addr) \
  __tsan_release(const_cast<void*>(static_cast<const void*>(addr)))
#define SIGHTLINE_TSAN_ACQUIRE(addr) \
  __tsan_acquire(const_cast<void*>(static_cast<const void*>(addr)))
#else
#define SIGHTLINE_TSAN_RELEASE(addr) ((void)(addr))
#define SIGHTLINE_TSAN_ACQUIRE(addr) ((void)(addr))
#endif

namespace sightline {

namespace {

// The functor TBB copies into its tasks. tbb::parallel_for copies it on the caller (into the
// root task) and again on a worker whenever it splits a range; each copy reaches the thread that
// runs it, and its memory is later recycled by TBB's task pool for another task, all inside
// libtbb, which TSan cannot see. So the object's own address is its synchronisation object:
// every access to its members (constructing, copying from, calling) acquires that address first
// and releases it after the last access, as TBB's spawn, steal and pool recycling really order
// them. A lambda cannot do this: it reads its captures before its first statement could name an
// address. The call reads the members into locals and releases before the body runs, so the
// body's own accesses are never published through this address (what earlier items on the same
// thread did is, as the task memory's real recycling orders it). `start` and `done` then order
// the caller's writes before every item and every item's writes before the caller's return;
// items on different threads stay unordered among themselves.
class PublishedTask {
 public:
  using Body = std::function<void(std::size_t, std::size_t)>;
  PublishedTask(const Body* body, const int* start, int* done) {
    SIGHTLINE_TSAN_ACQUIRE(this);
    body_ = body;
    start_ = start;
    done_ = done;
    SIGHTLINE_TSAN_RELEASE(this);
  }
  PublishedTask(const PublishedTask& other) {
    SIGHTLINE_TSAN_ACQUIRE(&other);
    SIGHTLINE_TSAN_ACQUIRE(this);
    body_ = other.body_;
    start_ = other.start_;
    done_ = other.done_;
    SIGHTLINE_TSAN_RELEASE(this);
    SIGHTLINE_TSAN_RELEASE(&other);
  }
  PublishedTask& operator=(const PublishedTask&) = delete;

  void operator()(std::size_t begin, std::size_t end) const {
    SIGHTLINE_TSAN_ACQUIRE(this);
    const Body* const body = body_;
    const int* const start = start_;
    int* const done = done_;
    SIGHTLINE_TSAN_RELEASE(this);
    SIGHTLINE_TSAN_ACQUIRE(start);
    (*body)(begin, end);
    SIGHTLINE_TSAN_RELEASE(done);
  }
  void operator()(const tbb::blocked_range<std::size_t>& r) const { (*this)(r.begin(), r.end()); }

 private:
  const Body* body_;
  const int* start_;
  int* done_;
};

}  // namespace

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
                    PublishedTask(&body, &start, &done));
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
  // Each worker task pulls indices until none is left: the range form of the body ignores its
  // arguments, so the same published functor as parallel_for_ranges carries the hand-off.
  const std::function<void(std::size_t, std::size_t)> pull = [&](std::size_t, std::size_t) {
    for (std::size_t i = next++; i < n; i = next++) body(i);
  };
  int start = 0, done = 0;  // for TSan, as in parallel_for_ranges
  SIGHTLINE_TSAN_RELEASE(&start);
  const PublishedTask task(&pull, &start, &done);
  arena.execute([&] {
    tbb::task_group group;
    for (std::size_t w = 0; w < workers; ++w) {
      group.run([task] { task(0, 0); });
    }
    group.wait();
  });
  SIGHTLINE_TSAN_ACQUIRE(&done);
}

std::size_t hardware_threads() {
  return static_cast<std::size_t>(tbb::info::default_concurrency());
}

}  // namespace sightline
