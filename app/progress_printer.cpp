#include "app/progress_printer.hpp"

#include <cstdio>

#include "app/cli_util.hpp"

namespace sightline::app {
namespace {

// Plain lines for logs: at most one per this many seconds, so short runs print none.
constexpr double kLinePeriod = 5.0;

}  // namespace

ProgressPrinter::Mode ProgressPrinter::mode_for(bool quiet) {
  if (quiet) return Mode::Off;
  return stderr_is_terminal() ? Mode::Terminal : Mode::Lines;
}

ProgressPrinter::ProgressPrinter(Mode mode)
    : mode_(mode), start_(std::chrono::steady_clock::now()) {}

double ProgressPrinter::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressPrinter::stage(const std::string& name) {
  stage_ = name;
  if (mode_ == Mode::Lines) update(last_);
}

void ProgressPrinter::update(const std::string& what) {
  last_ = what;
  const double now = elapsed();
  if (mode_ == Mode::Terminal) {
    std::fprintf(stderr, "\r%s  %.2f s   ", what.c_str(), now);
    drawn_ = true;
  } else if (mode_ == Mode::Lines) {
    if (now - printed_ < kLinePeriod) return;
    printed_ = now;
    std::fprintf(stderr, "progress: %s%s%s, %.1f s\n", stage_.c_str(), what.empty() ? "" : ", ",
                 what.c_str(), now);
  } else {
    return;
  }
  std::fflush(stderr);
}

void ProgressPrinter::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace sightline::app
