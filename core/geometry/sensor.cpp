#include "core/geometry/sensor.hpp"

#include <string>

#include "core/error.hpp"

namespace sightline {

void SensorConstraints::validate() const {
  if (std::isnan(max_range) || !(max_range > 0.0)) {
    throw ParameterError(
        "max_range", "must be a positive number of metres (got " + std::to_string(max_range) + ")");
  }
  if (!std::isfinite(min_range) || min_range < 0.0) {
    throw ParameterError("min_range",
                         "must be a finite number >= 0 (got " + std::to_string(min_range) + ")");
  }
  if (min_range >= max_range) {
    throw ParameterError("min_range", "must be smaller than {max_range}");
  }
  if (!std::isfinite(max_incidence_deg) || !(max_incidence_deg > 0.0) ||
      max_incidence_deg > 90.0) {
    throw ParameterError("max_incidence", "must be in (0, 90] degrees (got " +
                                              std::to_string(max_incidence_deg) + ")");
  }
}

}  // namespace sightline
