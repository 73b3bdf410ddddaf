#pragma once
// The sensor's visibility constraints (González-Baños & Latombe's model used by the paper).
// A surface point c with normal n is seen from v when the segment c-v is unobstructed,
// min_range <= |v - c| <= max_range and the angle between (v - c) and n is at most
// max_incidence_deg (against either side's normal when two_sided).
#include <cmath>

#include "core/math.hpp"

namespace sightline {

struct SensorConstraints {
  double max_range = kInf;          // metres; kInf = no limit
  double min_range = 0.0;           // metres
  double max_incidence_deg = 60.0;  // (0, 90]; 90 = unconstrained
  bool two_sided = false;           // surfaces are seen from both sides

  // Throws ParameterError naming the setting (max_range, min_range, max_incidence).
  void validate() const;

  // Cosine of the incidence limit; a view direction w (unit) passes when n.w >= this and
  // n.w > 0. At 90 degrees this is 0 (grazing views are never counted).
  double cos_max_incidence() const { return std::cos(deg_to_rad(max_incidence_deg)); }
};

}  // namespace sightline
