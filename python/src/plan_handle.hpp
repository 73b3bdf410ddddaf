#pragma once
// sightline.Plan's C++ side: a plan with the mesh and options it was made with, and how its
// folder is written.
#include "core/planner.hpp"
#include "mesh.hpp"
#include "render/plan_folder.hpp"

namespace sightline::python {

struct PlanHandle {
  MeshHandle mesh;
  Plan plan;
  PlanOptions options;
  render::PlanFolderOptions folder;
};

}  // namespace sightline::python
