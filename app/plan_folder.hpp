#pragma once
// A plan's output folder, the same from every front end (`sightline plan`, `sightline batch`,
// the Python module's Plan.write): guards.csv, path.csv, path.ply, path.gltf, config.toml, the
// view_<name>.png pictures and report.html, then plan.json last, so its presence means the folder
// is complete. Each file is written atomically.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/plan_flags.hpp"
#include "core/geometry/mesh.hpp"
#include "core/geometry/up_axis.hpp"
#include "core/planner.hpp"
#include "io/plan_json.hpp"
#include "io/staged_folder.hpp"
#include "render/plan_views.hpp"

namespace sightline::app {

// What a folder records besides the plan: where the mesh came from and how pictures are drawn.
struct PlanFolderOptions {
  std::string mesh;    // the mesh as the user gave it (plan.json input.mesh)
  double scale = 1.0;  // metres per model unit applied at load
  double load_ms = 0.0;
  bool render = true;  // the pictures and report.html
  render::PictureOptions pictures;
  UpAxis up;                             // the file's up axis (plan.json input.up)
  std::string up_source = "default";     // io::LoadedMesh::up_source
  std::string scale_source = "default";  // io::LoadedMesh::scale_source
  PlanFlags settings;  // as given: config.toml records them with what the plan resolved
};

// plan.json's record of where the mesh came from (its input section).
io::PlanSource plan_source(const PlanFolderOptions& folder);

// The configuration actually used, as TOML that `sightline plan --config` reads back: the rows
// of the settings table (app/plan_flags.hpp) the mesh plan records, the settings as given with
// what the plan resolved (range, patch size, workspace, clearance, start, scale, up, camera).
std::string effective_config(const PlanOptions& options, const Plan& plan,
                             const PlanFolderOptions& folder);

// Writes every file above into a staging folder beside `outdir`, then moves them in
// (io/staged_folder.hpp): a failure leaves `outdir` as it was; files of an earlier plan that
// this one did not write are removed ("removed stale: FILE" on stderr). A missing OpenGL driver is
// a warning on stderr (no pictures, the report still written). Returns the pictures' time in ms,
// nullopt when none were drawn. Throws InputError when the folder or a file cannot be written.
std::optional<double> write_plan_folder(const Mesh& mesh, const Plan& plan,
                                        const PlanOptions& options, const PlanFolderOptions& folder,
                                        const std::filesystem::path& outdir);

// "removed stale: FILE" on stderr for each file a commit removed.
void report_removed(const std::vector<std::filesystem::path>& removed);
// "removed stale: DIR (the staging folder of a run that ended before finishing)" on stderr, for
// each staging folder of a killed run that `stage` removed when it was made.
void report_removed_staging(const io::StagedFolder& stage);

}  // namespace sightline::app
