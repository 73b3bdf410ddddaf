#include "app/sensor_flags.hpp"

namespace sightline::app {

const std::vector<Setting<SensorFlags>>& SensorFlags::settings() {
  using S = SensorFlags;
  static const std::vector<Setting<S>> rows = {
      {.key = "max_range",
       .slot = member(&S::max_range),
       .help = "Sensor range in metres (default: unlimited)",
       .range = between(0.0, SettingRange::kInf, true),
       .mesh = Record::WhenSet,
       .floor = Record::WhenSet},
      {.key = "min_range",
       .slot = member(&S::min_range),
       .help = "Closest distance the sensor can see, metres",
       .range = at_least(0.0),
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "max_incidence",
       .slot = member(&S::max_incidence_deg),
       .help = "Largest angle between line of sight and surface normal, degrees (90 = any)",
       .range = between(0.0, 90.0, true),
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "two_sided",
       .slot = member(&S::two_sided),
       .help = "Surfaces are inspected from both sides",
       .mesh = Record::Always},
      {.key = "patch_size",
       .slot = member(&S::patch_size),
       .help = "Patch size in metres: triangles are bisected while an edge is longer and the "
               "area above its square, small neighbours share one (default: min(range/20, bbox "
               "diagonal/100), grown to fit the patch budget)",
       .range = above(0.0),
       .mesh = Record::WhenSet,
       .floor = Record::WhenSet},
  };
  return rows;
}

SensorConstraints SensorFlags::constraints() const {
  SensorConstraints s;
  s.max_range = max_range ? *max_range : kInf;
  s.min_range = min_range;
  s.max_incidence_deg = max_incidence_deg;
  s.two_sided = two_sided;
  s.validate();
  return s;
}

}  // namespace sightline::app
