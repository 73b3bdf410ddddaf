#pragma once
// sightline.Plan's C++ side: a plan with the mesh and options it was made with, and how its
// folder is written.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include "app/plan_folder.hpp"
#include "core/planner.hpp"
#include "mesh.hpp"

namespace sightline::python {

struct PlanHandle {
  MeshHandle mesh;
  Plan plan;
  PlanOptions options;
  app::PlanFolderOptions folder;
};

// One section of a plan.json (docs/plan-schema.md) as Python values (via the json module), so
// the fields and their names have one source; None when there is no such section.
inline pybind11::object json_section(const nlohmann::ordered_json& j, const char* key) {
  if (!j.contains(key)) return pybind11::none();
  return pybind11::module_::import("json").attr("loads")(j[key].dump());
}

}  // namespace sightline::python
