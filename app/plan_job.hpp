#pragma once
// One planning job: load a mesh or a floor plan, plan, write every output into a folder
// (app/plan_folder.hpp, app/planar_plan_job.hpp). `sightline plan` (and so each input of
// `sightline batch`) and the Python module's plan() build it with make_plan_job.
#include <filesystem>
#include <optional>
#include <string>

#include "app/plan_flags.hpp"
#include "core/planar/sector.hpp"
#include "core/planner.hpp"
#include "io/mesh_loader.hpp"
#include "io/planar_file.hpp"
#include "render/plan_views.hpp"

namespace sightline::app {

struct PlanJob {
  std::string mesh;                 // the input as the user gave it (recorded in plan.json)
  io::InputKind kind = io::InputKind::Mesh;  // decided once, by make_plan_job's caller
  std::filesystem::path outdir;
  io::LoadOptions load;
  PlanOptions options;
  bool render = true;               // PNG snapshots and report.html (when the renderer exists)
  render::PictureOptions pictures;  // views, size, colouring of the snapshots
  bool show_progress = false;       // progress line on stderr, redrawn in place (a terminal)
  bool progress_lines = false;      // plain progress lines every few seconds (logs, CI)
  bool exterior = false;            // planar files: inspect the shapes from outside
  std::optional<PlanarSector> sector;  // planar files: the guards' sector (nullopt: omni)
  PlanFlags settings;                  // as given (config.toml records them)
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
  // The plan's audit on independent surface samples (the views rule's fraction with K >= 2
  // views per point); audit_samples = 0: not audited (floor plans, --audit-points 0).
  std::size_t audit_samples = 0;
  double audit_coverage = 0.0;
  double audit_standard_error = 0.0;
  double seconds = 0.0;
  double render_ms = 0.0;  // pictures and report; 0 when not drawn
};

// The job the plan flags ask for on `input` of `kind` (io::input_kind for a path), with every
// check that can be made before loading and planning, so a typo costs no planning run: the
// planner options (the floor plan's sector for a floor plan), --exterior (floor plans only) and
// the picture flags. Progress goes to stderr unless --quiet. Throws ParameterError naming the
// flag. outdir is left empty.
PlanJob make_plan_job(const PlanFlags& flags, std::string input, io::InputKind kind);

// Runs the job (the mesh or the floor-plan branch, by job.kind) and writes its folder. Throws
// InputError for bad files, ParameterError for bad options; expected outcomes are in the
// outcome's status.
PlanJobOutcome run_plan_job(const PlanJob& job);

}  // namespace sightline::app
