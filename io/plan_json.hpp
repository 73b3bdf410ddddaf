#pragma once
// plan.json (schema "sightline.plan/1", documented in docs/plan-schema.md) and guards.csv.
// Field names and meanings are stable; new fields may be added.
#include <nlohmann/json.hpp>
#include <string>

#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"

namespace sightline::io {

struct PlanSource {
  std::string mesh_path;  // as the user gave it
  double scale = 1.0;     // metres per model unit applied at load
  double load_ms = 0.0;
};

nlohmann::ordered_json plan_to_json(const Mesh& mesh, const Plan& plan, const PlanOptions& options,
                            const PlanSource& source);

// id,x,y,z,new_area,seen_area: one row per guard, in guard order.
std::string guards_to_csv(const Plan& plan);

// The JSON as written to disk: 2-space indented, keys in schema order, trailing newline.
std::string json_text(const nlohmann::ordered_json& j);

}  // namespace sightline::io
