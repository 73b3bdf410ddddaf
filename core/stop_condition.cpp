#include "core/stop_condition.hpp"

#include "core/error.hpp"

namespace sightline {

void StopOptions::validate() const {
  if (std::isnan(time_limit_s) || !(time_limit_s > 0.0)) {
    throw ParameterError("time_limit", "must be a positive number of seconds");
  }
}

}  // namespace sightline
