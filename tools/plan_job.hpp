#pragma once
// One planning job: load a mesh, plan, write every output into a folder
// (render/plan_folder.hpp). Shared by `sightline plan` and `sightline batch`.
#include <filesystem>
#include <optional>
#include <string>

#include "core/planar/sector.hpp"
#include "core/planner.hpp"
#include "io/mesh_loader.hpp"
#include "render/plan_views.hpp"

namespace sightline::cli {

struct PlanJob {
  std::string mesh;                 // as the user gave it (recorded in plan.json)
  std::filesystem::path outdir;
  io::LoadOptions load;
  PlanOptions options;
  bool render = true;               // PNG snapshots and report.html (when the renderer exists)
  render::PictureOptions pictures;  // views, size, colouring of the snapshots
  bool show_progress = false;       // progress line on stderr, redrawn in place (a terminal)
  bool progress_lines = false;      // plain progress lines every few seconds (logs, CI)
  bool exterior = false;            // planar files: inspect the shapes from outside
  std::optional<PlanarSector> sector;  // planar files: the guards' sector (nullopt: omni)
};

// What a job produced, for the command's summary and the batch summary row.
struct PlanJobOutcome {
  std::string status;  // plan status: complete, partial, time_limit, max_guards
  std::size_t triangles = 0;
  double surface_area = 0.0;
  double coverage = 0.0;               // fraction of the surface
  double coverage_of_reachable = 0.0;
  std::size_t guards = 0;
  std::size_t unreachable_guards = 0;
  double path_length = 0.0;
  double seconds = 0.0;
  double render_ms = 0.0;  // pictures and report; 0 when not drawn
};

// Throws InputError for bad files, ParameterError for bad options; expected outcomes are in
// the outcome's status.
PlanJobOutcome run_plan_job(const PlanJob& job);

}  // namespace sightline::cli
