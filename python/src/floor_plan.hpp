#pragma once
// plan() on a floor plan (GeoJSON, WKT): the CLI's planar job (tools/planar_plan_job.hpp).
#include <string>

#include "bindings.hpp"
#include "tools/plan_flags.hpp"

namespace sightline::python {

// `f` parsed from plan()'s keywords. Returns a sightline.FloorPlan.
py::object plan_floor(const std::string& path, const cli::PlanFlags& f, const py::object& progress);

}  // namespace sightline::python
