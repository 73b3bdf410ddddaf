#include "core/plan_options.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace sightline {

void PatchOptions::validate() const {
  if (std::isnan(patch_size) || patch_size < 0.0 || !std::isfinite(patch_size)) {
    throw ParameterError("patch_size", "must be a positive number of metres");
  }
}

void FreeSpaceOptions::validate() const {
  if (std::isnan(margin) || !std::isfinite(margin)) {
    throw ParameterError("margin", "must be a finite number of metres");
  }
  if (!std::isfinite(clearance)) throw ParameterError("clearance", "must be a finite number >= 0");
  if (!std::isfinite(voxel_size) || voxel_size < 0.0) {
    throw ParameterError("voxel_size", "must be a finite number of metres >= 0 (0 = automatic)");
  }
  if (memory_budget < 1) throw ParameterError("free_space_memory", "must be at least 1 MB");
  if (workspace) {
    if (!workspace->min.allFinite() || !workspace->max.allFinite() || workspace->empty() ||
        !(workspace->extent().minCoeff() > 0.0)) {
      throw ParameterError("workspace", "needs xmin < xmax, ymin < ymax, zmin < zmax, finite");
    }
  }
  if (min_altitude && !std::isfinite(*min_altitude)) {
    throw ParameterError("min_altitude", "must be a finite number of metres");
  }
}

void SelectorOptions::validate(const GuardOptions& guards) const {
  if (method == GuardMethod::Greedy && guards.views.multiview()) {
    throw ParameterError("views_per_point",
                         "greedy selection covers each point once; use randomized");
  }
  if (method == GuardMethod::Greedy && guards.camera) {
    throw ParameterError("guards", "greedy selection has no camera orientation; use randomized");
  }
  if (greedy_pool == 0) throw ParameterError("pool", "must be at least 1");
}

void ReportOptions::validate() const {
  if (std::isnan(guard_bound_time_s) || std::isinf(guard_bound_time_s)) {
    throw ParameterError("guard_bound_time", "must be a finite number of seconds >= 0");
  }
}

void PlanOptions::validate() const {
  sensor.validate();
  guards.validate();
  improve.validate();
  stop.validate();
  patches.validate();
  free_space.validate();
  if (guards.camera) guards.camera->validate();
  guards.views.validate();
  selector.validate(guards);
  route.validate();
  report.validate();
  const std::optional<double>& floor = free_space.min_altitude;
  if (floor && route.start && route.start->z() < *floor) {
    throw ParameterError(
        "start", "is below {min_altitude} (z = " + std::to_string(route.start->z()) + " < " +
                     std::to_string(*floor) + ")");
  }
}

}  // namespace sightline
