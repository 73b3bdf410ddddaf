#pragma once
// The planar branch of a plan job: a GeoJSON or WKT floor plan instead of a mesh. Same options
// (PlanJob), same output folder layout and the same plan.json schema as the 3D job (read in 2D,
// see io/planar_plan_json.hpp), plus a top-down picture of the coverage, the guards and the path.
//
// Files: guards.csv, path.csv, path.ply, path.gltf (z = 0), config.toml, view_top.png and
// view_iso.png (the same top view: a floor plan has no better oblique picture, and batch
// reports link view_iso.png as the thumbnail), plan.json last. Pictures are skipped with
// PlanJob::render = false, and with a warning when no OpenGL context can be had.
//
// 3D-only options are refused with a ParameterError naming the setting: --guards greedy,
// --sampling rejection, --workspace, and the rectangular camera's --camera, --gsd and
// --pitch-range (PlanJob::sector carries the floor plan's --fov H and --yaw). --two-sided is
// ignored (a wall has one free side), --patch-size is the piece length, --margin sizes the exterior
// rectangle (ignored in interior mode), --scale / --units scale the coordinates, and --start's z is
// ignored.
#include <filesystem>
#include <memory>
#include <string>

#include "app/plan_job.hpp"
#include "core/planar/planner.hpp"
#include "io/planar_file.hpp"
#include "io/planar_plan_json.hpp"

namespace sightline::app {

PlanJobOutcome run_planar_plan_job(const PlanJob& job);

// A planned floor plan and what its folder is written from.
struct PlanarJobResult {
  std::unique_ptr<const PlanarScene> scene;  // on the heap: its grid refers to its workspace
  PlanarPlanOptions options;
  PlanarPlan plan;
  io::PlanarPlanSource source;
  Plan lifted;                  // the plan at z = 0 (io::lift_planar_plan)
  nlohmann::ordered_json json;  // plan.json
};

// The two halves of run_planar_plan_job (the Python module calls them apart): loading and
// planning (job.outdir and job.render unused; job.options.stop is passed on),
// then writing the folder into `outdir` (pictures when `render`).
PlanarJobResult plan_planar_job(const PlanJob& job, const PlanarGuardProgressCallback& progress);
void write_planar_folder(const PlanJob& job, const PlanarJobResult& r,
                         const std::filesystem::path& outdir, bool render);

// The planner options a job asks for. Throws ParameterError for the 3D-only options above.
PlanarPlanOptions planar_plan_options(const PlanJob& job);

// The configuration actually used, as TOML that `--config` reads back.
std::string planar_effective_config(const PlanJob& job, const PlanarPlan& plan,
                                    const io::PlanarPlanSource& source);

}  // namespace sightline::app
