#pragma once
// A point in (steady-clock) time by which a long stage must end, checked cooperatively between
// chunks of its work. Stages that run out report it as a status (e.g. the plan's time_limit),
// never by throwing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

namespace sightline {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  Deadline() = default;  // never expires
  explicit Deadline(Clock::time_point at) : at_(at) {}
  // `seconds` from now; infinite (or NaN) = never. Values below a clock tick give a deadline
  // that has already passed.
  static Deadline in(double seconds) { return after(Clock::now(), seconds); }
  // `seconds` after `start` (e.g. when a run began).
  static Deadline after(Clock::time_point start, double seconds) {
    if (!(seconds < 1e9)) return {};
    return Deadline(start + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(std::max(seconds, 0.0))));
  }
  // Already passed: the stage stops at its first check (for tests and for "no time left").
  static Deadline passed() { return Deadline(Clock::time_point::min()); }

  bool never() const { return at_ == Clock::time_point::max(); }
  bool expired() const { return !never() && Clock::now() >= at_; }

 private:
  Clock::time_point at_ = Clock::time_point::max();
};

// One deadline checked by many workers of a parallel loop: once any of them sees it expired,
// every later check is true without reading the clock, so the workers drop the remaining items.
class DeadlineLatch {
 public:
  explicit DeadlineLatch(const Deadline& deadline) : deadline_(deadline) {}
  DeadlineLatch(const DeadlineLatch&) = delete;
  DeadlineLatch& operator=(const DeadlineLatch&) = delete;

  bool expired() {
    if (hit_.load(std::memory_order_relaxed)) return true;
    if (!deadline_.expired()) return false;
    hit_.store(true, std::memory_order_relaxed);
    return true;
  }
  // Some check saw the deadline pass (the work was cut short).
  bool hit() const { return hit_.load(std::memory_order_relaxed); }

 private:
  Deadline deadline_;
  std::atomic<bool> hit_{false};
};

}  // namespace sightline
