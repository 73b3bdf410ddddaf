#pragma once
// The one place TBB is used. Work is split into index ranges; callers must make each item's
// result depend only on the item (derive randomness with Rng::for_item), so results are the same
// for any thread count.
#include <cstddef>
#include <functional>
#include <memory>

namespace sightline {

// Calls body(begin, end) on disjoint sub-ranges covering [0, n), possibly concurrently.
// `grain` is the smallest sub-range worth a task.
void parallel_for_ranges(std::size_t n, std::size_t grain,
                         const std::function<void(std::size_t, std::size_t)>& body);

// Calls body(i) for every i in [0, n), possibly concurrently.
template <class Body>
void parallel_for(std::size_t n, Body&& body, std::size_t grain = 1) {
  parallel_for_ranges(n, grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) body(i);
  });
}

// While alive, limits the worker threads of every parallel_for to `threads` (0 = all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(std::size_t threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Calls body(i) for every i in [0, n), in increasing order of start, with up to `concurrency`
// calls running at once, even more than there are cores. For bodies that mostly wait (on child
// processes), where a core-sized pool would leave jobs queued behind idle waits.
void run_concurrently(std::size_t n, std::size_t concurrency,
                      const std::function<void(std::size_t)>& body);

// Number of hardware threads available to this process.
std::size_t hardware_threads();

}  // namespace sightline
