#pragma once
// plan() on a floor plan (GeoJSON, WKT): the CLI's planar job (app/planar_plan_job.hpp).
#include "app/plan_job.hpp"
#include "bindings.hpp"

namespace sightline::python {

// `job` made from plan()'s keywords (app::make_plan_job). Returns a sightline.FloorPlan.
py::object plan_floor(app::PlanJob job, const py::object& progress);

}  // namespace sightline::python
