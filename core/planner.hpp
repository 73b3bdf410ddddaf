#pragma once
// The inspection planner: mesh in, plan out. Builds the ray caster, patches and free space,
// selects guards (randomized loop or greedy set cover) and reports every stage's time.
// Expected outcomes (partial coverage, unreachable surface, limits) are statuses in the plan;
// only invalid parameters throw (ParameterError naming the flag).
#include <optional>
#include <string>

#include "core/greedy_guards.hpp"
#include "core/guard_selection.hpp"
#include "core/mesh.hpp"
#include "core/patches.hpp"
#include "core/sensor.hpp"

namespace sightline {

enum class GuardMethod { Randomized, Greedy };

struct PlanOptions {
  SensorConstraints sensor;
  GuardOptions guards;          // coverage target, k, seed, limits, sampling, pruning
  GuardMethod method = GuardMethod::Randomized;
  std::size_t greedy_pool = 20'000;
  double patch_size = 0.0;      // metres; 0 = default_patch_size()
  std::optional<Aabb> workspace;  // default: the bounding box grown by `margin`
  double margin = -1.0;         // metres; < 0 = default_margin()
  double clearance = 0.0;       // metres kept from every surface by guards (and the path)
  std::size_t threads = 0;      // 0 = all hardware threads

  void validate() const;  // throws ParameterError naming the flag
};

// Default workspace margin: 20% of the bounding-box diagonal, but no more than the sensor
// range (a viewpoint further than the range from every surface sees nothing).
double default_margin(const Mesh& mesh, const SensorConstraints& sensor);

struct PlanTimings {
  double bvh_ms = 0, patches_ms = 0, guards_ms = 0, total_ms = 0;
};

struct Plan {
  PatchSet patches;
  Aabb workspace;
  double margin = 0.0;
  GuardResult guards;
  PlanTimings timings;
};

Plan plan_inspection(const Mesh& mesh, const PlanOptions& options,
                     const GuardProgressCallback& progress = {});

}  // namespace sightline
