#include "core/guards/covering_loop.hpp"

#include "core/error.hpp"

namespace sightline {

const char* to_string(CoverageStatus status) {
  switch (status) {
    case CoverageStatus::Complete: return "complete";
    case CoverageStatus::Partial: return "partial";
    case CoverageStatus::TimeLimit: return "time_limit";
    case CoverageStatus::MaxGuards: return "max_guards";
    case CoverageStatus::Stopped: return "stopped";
    case CoverageStatus::NoFreeSpace:
      return "no_free_space";
  }
  return "unknown";
}

void CoveringOptions::validate() const {
  if (!(coverage_target > 0.0) || coverage_target > 1.0) {
    throw ParameterError("coverage", "must be in (0, 1]");
  }
  if (candidates == 0) throw ParameterError("candidates", "must be at least 1");
  if (draws_per_candidate == 0) throw ParameterError("draws_per_candidate", "must be at least 1");
  if (max_guards == 0) throw ParameterError("max_guards", "must be at least 1");
}

}  // namespace sightline
