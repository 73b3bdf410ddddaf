#pragma once
// The sensor flags shared by `visibility`, `bench` and `plan`.
#include <CLI/CLI.hpp>
#include <optional>

#include "core/geometry/sensor.hpp"

namespace sightline::app {

struct SensorFlags {
  std::optional<double> max_range;
  double min_range = 0.0;
  double max_incidence_deg = 60.0;
  bool two_sided = false;
  std::optional<double> patch_size;

  void add_to(CLI::App& sub) {
    sub.add_option("--max-range", max_range, "Sensor range in metres (default: unlimited)");
    sub.add_option("--min-range", min_range, "Closest distance the sensor can see, metres");
    sub.add_option("--max-incidence", max_incidence_deg,
                   "Largest angle between line of sight and surface normal, degrees (90 = any)");
    sub.add_flag("--two-sided", two_sided, "Surfaces are inspected from both sides");
    sub.add_option("--patch-size", patch_size,
                   "Patch size in metres: triangles are bisected while an edge is longer and the "
                   "area above its square, small neighbours share one (default: min(range/20, bbox "
                   "diagonal/100), grown to fit the patch budget)");
  }
  SensorConstraints constraints() const {
    SensorConstraints s;
    s.max_range = max_range ? *max_range : kInf;
    s.min_range = min_range;
    s.max_incidence_deg = max_incidence_deg;
    s.two_sided = two_sided;
    s.validate();
    return s;
  }
};

}  // namespace sightline::app
