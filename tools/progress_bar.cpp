#include "tools/progress_bar.hpp"

#include <cstdio>
#include <string>

namespace sightline::cli {

ProgressBar::ProgressBar(std::size_t total, bool enabled)
    : total_(total), enabled_(enabled && total > 0), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(std::size_t done, std::size_t failed) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  constexpr std::size_t kWidth = 30;
  const std::size_t filled = total_ ? kWidth * done / total_ : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '-');
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char eta[32] = "";
  if (done > 0 && done < total_) {
    // Remaining inputs at the average pace so far.
    const auto s = static_cast<long>(elapsed / static_cast<double>(done) *
                                     static_cast<double>(total_ - done));
    std::snprintf(eta, sizeof eta, "  ETA %ldm%02lds", s / 60, s % 60);
  }
  char failures[32] = "";
  if (failed > 0) std::snprintf(failures, sizeof failures, "  %zu failed", failed);
  std::fprintf(stderr, "\r[%s] %zu/%zu%s%s   ", bar.c_str(), done, total_, failures, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  std::lock_guard lock(mutex_);
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace sightline::cli
