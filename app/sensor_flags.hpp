#pragma once
// The sensor settings shared by `visibility`, `bench`, `audit` and `plan` (rows in
// app/sensor_flags.cpp).
#include <CLI/CLI.hpp>
#include <optional>
#include <vector>

#include "app/setting.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline::app {

struct SensorFlags {
  std::optional<double> max_range;
  double min_range = 0.0;
  double max_incidence_deg = 60.0;
  bool two_sided = false;
  std::optional<double> patch_size;

  // max_range, min_range, max_incidence, two_sided, patch_size.
  static const std::vector<Setting<SensorFlags>>& settings();
  void add_to(CLI::App& sub) { add_settings(sub, settings(), *this); }
  // Validated constraints; throws ParameterError naming the setting.
  SensorConstraints constraints() const;
};

}  // namespace sightline::app
