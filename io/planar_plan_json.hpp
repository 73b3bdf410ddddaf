#pragma once
// plan.json for planar (floor-plan) jobs: the 3D schema "sightline.plan/1" (io/plan_json.hpp)
// with the same keys and meanings, read in 2D:
//   - every point is [x, y, 0]; the workspace's z range is [0, 0];
//   - "input": "triangles" is 0, "edges" is the workspace's wall count (the enclosing
//     rectangle's 4 included in exterior mode), "surface_area" is the length of the walls that
//     need inspection, metres; "closed" is true (rings are closed);
//   - "patches" are the boundary pieces: count and the piece-length bound;
//   - areas are lengths: guards' new_area / seen_area and coverage's covered_area, total_area
//     and unreachable_area are metres of wall; "unreachable_patches" counts pieces;
//   - "guard_stats.rays" counts sight lines walked; "timings_ms.bvh" is the occlusion grid;
//   - two extra keys after "version": "planar": true and "mode": "interior" | "exterior";
//   - with a sector (--fov H): "constraints" gets "fov_h_deg" and "heading" ("free" or the
//     fixed heading), and every guard and unreachable guard "heading_deg".
// The lifted Plan also feeds the unchanged guards.csv / path.csv / path.ply / path.gltf writers;
// with a sector the CSV files gain a heading_deg column (planar_guards_csv, planar_path_csv).
#include <nlohmann/json.hpp>
#include <string>

#include "core/planar/planner.hpp"
#include "core/planner.hpp"

namespace sightline::io {

struct PlanarPlanSource {
  std::string path;        // as the user gave it
  double scale = 1.0;      // metres per file unit applied at load
  bool exterior = false;
  double margin = 0.0;     // exterior mode: the enclosing rectangle's margin, metres
  double load_ms = 0.0;    // parse + validation
  double grid_ms = 0.0;    // occlusion grid build
};

// The plan at z = 0 in the 3D planner's structure (guards' lengths in the area fields).
// `patches` is left empty apart from its size bound; use the planar plan's pieces instead.
Plan lift_planar_plan(const PlanarWorkspace& ws, const PlanarPlan& plan,
                      const PlanarPlanSource& source);

// guards.csv and path.csv of the lifted plan, plus a last column heading_deg with a sector
// (empty on path rows that are not guards).
std::string planar_guards_csv(const PlanarPlan& plan, const Plan& lifted);
std::string planar_path_csv(const PlanarPlan& plan, const Plan& lifted);

nlohmann::ordered_json planar_plan_to_json(const PlanarWorkspace& ws, const PlanarPlan& plan,
                                           const Plan& lifted, const PlanOptions& options,
                                           const PlanarPlanSource& source);

}  // namespace sightline::io
