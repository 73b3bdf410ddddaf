#pragma once
// The fuzzer's tiny plan, shared with the crasher regression test so a crasher is replayed
// exactly as it was found: coarse patches, few guards, short limits, one thread.
#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"

namespace sightline::fuzz {

inline PlanOptions tiny_plan_options(const Mesh& mesh) {
  PlanOptions o;
  o.sensor.max_incidence_deg = 75.0;
  o.patches.patch_size = mesh.bbox.diagonal() / 4.0;
  o.guards.candidates = 4;
  o.guards.max_guards = 4;
  o.stop.time_limit_s = 0.05;
  o.route.tour_time_limit_s = 0.05;
  o.threads = 1;
  return o;
}

}  // namespace sightline::fuzz
