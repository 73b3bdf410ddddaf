#pragma once
// plan.json (schema "sightline.plan/1", documented in docs/plan-schema.md) and guards.csv.
// Field names and meanings are stable; new fields may be added.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/geometry/up_axis.hpp"
#include "core/planner.hpp"

namespace sightline::io {

struct PlanSource {
  // The frame's fields default to a file taken as it is (+z up, no stated unit).
  PlanSource(std::string mesh_path_, double scale_, double load_ms_, UpAxis up_ = {},
             std::string up_source_ = "default", std::string scale_source_ = "default")
      : mesh_path(std::move(mesh_path_)),
        scale(scale_),
        load_ms(load_ms_),
        up(up_),
        up_source(std::move(up_source_)),
        scale_source(std::move(scale_source_)) {}
  std::string mesh_path;  // as the user gave it
  double scale = 1.0;     // metres per model unit applied at load
  double load_ms = 0.0;
  UpAxis up;                 // the file's up axis, detected or given (io::LoadedMesh::up)
  std::string up_source;     // io::LoadedMesh::up_source
  std::string scale_source;  // io::LoadedMesh::scale_source
};

nlohmann::ordered_json plan_to_json(const Mesh& mesh, const Plan& plan, const PlanOptions& options,
                            const PlanSource& source);

// Per guard (in guard order), the measure-weighted centroid of the elements (patches, wall
// pieces) it saw first, i.e. those its new_area counts; null when it added none. Ids in `seen`
// index `centres` and `measures`. Missions aim omnidirectional guards there.
std::vector<nlohmann::ordered_json> first_covered_centroids(const std::vector<Guard>& guards,
                                                            const std::vector<Vec3>& centres,
                                                            const std::vector<double>& measures);

// id,x,y,z,new_area,seen_area: one row per guard, in guard order; with a camera also
// yaw_deg,pitch_deg.
std::string guards_to_csv(const Plan& plan);

// The JSON as written to disk: 2-space indented, keys in schema order, trailing newline.
std::string json_text(const nlohmann::ordered_json& j);

}  // namespace sightline::io
