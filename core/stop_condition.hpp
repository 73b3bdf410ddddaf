#pragma once
// When a run and each of its stages must stop (as OMPL passes one PlannerTerminationCondition
// down its planners): a point in steady-clock time and, optionally, a cancel request (Ctrl-C,
// a GUI's cancel button). The run makes one from its settings (StopOptions::start); each stage
// passes it on or takes a share of what is left (share, at_least, at_most), keeping the cancel.
//
// Stages check it cooperatively between chunks of work and report what stopped them as a
// status (time_limit for expired(), stopped for cancelled()), never by throwing. cancelled()
// runs the caller's hook, so it is asked only on the calling thread and only where a stage can
// end with status stopped (the guard rounds); parallel workers check expired() through a
// StopLatch.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

namespace sightline {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  StopCondition() = default;  // never stops
  explicit StopCondition(Clock::time_point at) : at_(at) {}
  // `seconds` from now; infinite (or NaN) = no deadline. Values below a clock tick give a
  // deadline that has already passed.
  static StopCondition within(double seconds) { return after(Clock::now(), seconds); }
  // `seconds` after `start` (e.g. when a run began).
  static StopCondition after(Clock::time_point start, double seconds) {
    if (!(seconds < 1e9)) return {};
    return StopCondition(start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(std::max(seconds, 0.0))));
  }
  // Already passed: a stage stops at its first check (for tests and for "no time left").
  static StopCondition passed() { return StopCondition(Clock::time_point::min()); }

  // The same deadline; `cancel` (may be empty) is what cancelled() asks.
  StopCondition with_cancel(std::function<bool()> cancel) const {
    StopCondition s = *this;
    s.cancel_ = std::move(cancel);
    return s;
  }
  // The same deadline without the cancel request (for stages that only watch the clock).
  StopCondition deadline_only() const { return StopCondition(at_); }

  bool never() const { return at_ == Clock::time_point::max(); }  // no deadline
  bool expired() const { return !never() && Clock::now() >= at_; }
  bool cancelled() const { return cancel_ && cancel_(); }
  bool should_stop() const { return expired() || cancelled(); }
  // Seconds to the deadline (negative once past); +inf without one.
  double remaining_s() const {
    if (never()) return std::numeric_limits<double>::infinity();
    if (at_ == Clock::time_point::min()) return -std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(at_ - Clock::now()).count();
  }

  // A stage's share: `fraction` of what is left from now, but at least `floor_s` seconds (so a
  // stage that must run one round still does). No deadline stays no deadline.
  StopCondition share(double fraction, double floor_s = 0.0) const {
    if (never()) return *this;
    return with_deadline(Clock::now(), std::max(floor_s, fraction * remaining_s()));
  }
  // The deadline moved to at least `seconds` from now.
  StopCondition at_least(double seconds) const {
    if (never()) return *this;
    return with_deadline(Clock::now(), std::max(seconds, remaining_s()));
  }
  // The deadline moved to at most `seconds` from now (a stage's own cap).
  StopCondition at_most(double seconds) const {
    return with_deadline(Clock::now(), std::min(seconds, remaining_s()));
  }

 private:
  StopCondition with_deadline(Clock::time_point now, double seconds) const {
    StopCondition s = after(now, seconds);
    s.cancel_ = cancel_;
    return s;
  }

  Clock::time_point at_ = Clock::time_point::max();
  std::function<bool()> cancel_;
};

// A run's stop as settings: its time limit and the caller's cancel hook. start() turns them
// into the run's StopCondition when the run begins.
struct StopOptions {
  // Seconds for the whole run (every stage); +inf = none. Must be > 0.
  double time_limit_s = std::numeric_limits<double>::infinity();
  // Asked between guard rounds on the calling thread: true ends the run with status stopped
  // and the guards chosen so far. Empty: never.
  std::function<bool()> cancel;

  StopCondition start(StopCondition::Clock::time_point t0) const {
    return StopCondition::after(t0, time_limit_s).with_cancel(cancel);
  }
  void validate() const;  // throws ParameterError("time_limit", ...)
};

// One stop condition's deadline checked by many workers of a parallel loop: once any of them
// sees it expired, every later check is true without reading the clock, so the workers drop
// the remaining items. The cancel request is not asked here (workers are not the calling
// thread).
class StopLatch {
 public:
  explicit StopLatch(const StopCondition& stop) : stop_(stop.deadline_only()) {}
  StopLatch(const StopLatch&) = delete;
  StopLatch& operator=(const StopLatch&) = delete;

  bool expired() {
    if (hit_.load(std::memory_order_relaxed)) return true;
    if (!stop_.expired()) return false;
    hit_.store(true, std::memory_order_relaxed);
    return true;
  }
  // Some check saw the deadline pass (the work was cut short).
  bool hit() const { return hit_.load(std::memory_order_relaxed); }

 private:
  StopCondition stop_;
  std::atomic<bool> hit_{false};
};

}  // namespace sightline
