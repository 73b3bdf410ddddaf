#pragma once
// A one-line progress bar on stderr ("[#####-----] 12/40  3 failed  ETA 1m20s"), drawn only
// when stderr is a terminal, so logs and pipes stay clean.
#include <chrono>
#include <cstddef>
#include <mutex>

namespace sightline::cli {

class ProgressBar {
 public:
  ProgressBar(std::size_t total, bool enabled);
  // Thread-safe. `failed` counts failed and timed-out inputs among `done`.
  void update(std::size_t done, std::size_t failed);
  // Ends the line (if anything was drawn).
  void finish();

 private:
  std::size_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace sightline::cli
