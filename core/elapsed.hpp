#pragma once
// Stage timings: the milliseconds of the steady clock since a start point.
#include <chrono>

namespace sightline {

inline double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace sightline
