#pragma once
// One plan() call's Python side (3D plans and floor plans): the progress callable, rate-limited
// and called with the GIL, and the stop.cancel hook that sees Ctrl-C and the callable's stop.
#include <pybind11/pybind11.h>

#include <chrono>
#include <optional>
#include <thread>

#include "core/guards/covering_loop.hpp"

namespace sightline::python {

namespace py = pybind11;

using Clock = std::chrono::steady_clock;

struct Progress {
  std::size_t guards;
  double covered_area;
  double reachable_area;
  double elapsed_s;
  double coverage() const { return reachable_area > 0 ? covered_area / reachable_area : 0.0; }
};

// The Python side of one planning run, touched only by the thread that called plan().
class PlanRun {
 public:
  PlanRun(py::object callback)
      : callback_(std::move(callback)), caller_(std::this_thread::get_id()) {}

  // should_stop: Ctrl-C seen (signal handlers run, with the GIL, at most every 50 ms) or the
  // callback asked to stop or raised.
  bool should_stop() {
    if (stop_) return true;
    if (std::this_thread::get_id() != caller_) return false;
    const auto now = Clock::now();
    if (now - last_signal_check_ < std::chrono::milliseconds(50)) return false;
    last_signal_check_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) fail();
    return stop_;
  }

  void progress(const CoverProgress& p) {
    if (stop_ || callback_.is_none() || std::this_thread::get_id() != caller_) return;
    const auto now = Clock::now();
    if (called_ && now - last_call_ < std::chrono::milliseconds(250)) return;
    called_ = true;
    last_call_ = now;
    py::gil_scoped_acquire gil;
    try {
      const py::object r = callback_(Progress{p.guards, p.covered, p.reachable, p.elapsed_s});
      if (!r.is_none() && !r.cast<bool>()) stop_ = true;  // False: stop, status "stopped"
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));  // raised by plan() once the core has returned
      stop_ = true;
    }
  }

  // Re-raises what stopped the run (KeyboardInterrupt, the callback's exception), if anything.
  void raise_pending() {
    if (error_) {
      error_->restore();
      error_.reset();
      throw py::error_already_set();
    }
  }

 private:
  void fail() {
    error_.emplace();  // takes the pending Python error
    stop_ = true;
  }

  py::object callback_;
  std::thread::id caller_;
  Clock::time_point last_call_{}, last_signal_check_{};
  bool called_ = false;
  bool stop_ = false;
  std::optional<py::error_already_set> error_;
};

}  // namespace sightline::python
