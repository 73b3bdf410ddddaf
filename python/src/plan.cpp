// sightline.plan(): the `sightline plan` command as a function. Keywords are the command's
// flags (keywords.hpp); planning runs without the GIL; a progress callable is called with it,
// at most four times a second; Ctrl-C (or the callable returning False) stops guard selection
// through PlanOptions' stop.cancel hook.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <optional>
#include <thread>

#include "app/plan_job.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "core/error.hpp"
#include "errors.hpp"
#include "floor_plan.hpp"
#include "io/plan_json.hpp"
#include "io/planar_file.hpp"
#include "keywords.hpp"
#include "mesh.hpp"
#include "plan_handle.hpp"
#include "plan_run.hpp"
#include "route_properties.hpp"

namespace sightline::python {
namespace {

// One section of the plan's plan.json (docs/plan-schema.md).
py::object plan_json_section(const PlanHandle& h, const char* key) {
  return json_section(io::plan_to_json(*h.mesh.mesh, h.plan, h.options, app::plan_source(h.folder)),
                      key);
}

py::array_t<bool> flags(const std::vector<std::uint8_t>& v) {
  return column<bool>(v.size(), [&](std::size_t i) { return v[i] != 0; });
}

py::object run_plan(const py::object& mesh_or_path, const py::object& progress,
                    const py::kwargs& kwargs) {
  CLI::App app{"plan"};
  app::PlanFlags f;
  add_plan_flags(app, f);
  parse_arguments(app, to_arguments(app, kwargs, "plan"));
  const bool given = py::isinstance<MeshHandle>(mesh_or_path);
  const std::string path =
      given ? std::string()
            : std::string(py::str(py::module_::import("os").attr("fspath")(mesh_or_path)));
  // The same job and checks as `sightline plan` (app/plan_job.hpp), made before any loading.
  app::PlanJob job =
      app::make_plan_job(f, path, given ? io::InputKind::Mesh : io::input_kind(path));
  if (job.kind == io::InputKind::FloorPlan) return plan_floor(std::move(job), progress);

  PlanHandle h;
  h.options = job.options;
  h.folder.render = job.render;
  h.folder.pictures = job.pictures;
  h.folder.settings = job.settings;
  h.mesh = mesh_argument(mesh_or_path, kwargs);
  h.folder.mesh = h.mesh.source;
  h.folder.scale = h.mesh.scale;
  h.folder.scale_source = h.mesh.scale_source;
  h.folder.up = h.mesh.up;
  h.folder.up_source = h.mesh.up_source;
  h.folder.load_ms = h.mesh.load_ms;

  PlanRun run(progress);
  h.options.stop.cancel = [&run] { return run.should_stop(); };
  const GuardProgressCallback on_progress = [&run](const GuardProgress& p) { run.progress(p); };
  {
    py::gil_scoped_release release;
    h.plan = plan_inspection(*h.mesh.mesh, h.options, on_progress);
  }
  h.options.stop.cancel = nullptr;  // `run` ends here
  run.raise_pending();
  // A Ctrl-C during the stages after guard selection (roadmap, tour) is raised now.
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  // Core names settings as {key}; a keyword is the key itself.
  for (auto& w : h.plan.warnings)
    w = app::spell_plan_settings(w, [](const std::string& key) { return key; });
  for (const auto& w : h.plan.warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
  return py::cast(std::move(h));
}

}  // namespace

void register_plan(py::module_& m) {
  py::class_<Progress>(m, "Progress",
                       "Where a running plan stands (the progress callable's argument).")
      .def_readonly("guards", &Progress::guards, "guards chosen so far")
      .def_readonly("covered_area", &Progress::covered_area, "m^2 seen by them")
      .def_readonly("reachable_area", &Progress::reachable_area, "m^2 not given up as unreachable")
      .def_readonly("elapsed_s", &Progress::elapsed_s, "seconds in guard selection")
      .def_property_readonly("coverage", &Progress::coverage, "covered / reachable")
      .def("__repr__", [](const Progress& p) {
        return "<sightline.Progress " + std::to_string(p.guards) + " guards, " +
               std::to_string(100.0 * p.coverage()) + "% of reachable>";
      });

  py::class_<PlanHandle> cls(m, "Plan", "The result of plan(): guards, path, coverage and status.");
  def_route_properties(cls, [](const PlanHandle& h) -> const Plan& { return h.plan; });
  cls.def_property_readonly(
         "yaw",
         [](const PlanHandle& h) -> py::object {
           if (!h.plan.camera) return py::none();
           const auto& g = h.plan.guards.guards;
           return column<double>(g.size(), [&](std::size_t i) { return g[i].view.yaw_deg; });
         },
         "per guard, camera yaw in degrees from +x towards +y; None without a camera")
      .def_property_readonly(
          "pitch",
          [](const PlanHandle& h) -> py::object {
            if (!h.plan.camera) return py::none();
            const auto& g = h.plan.guards.guards;
            return column<double>(g.size(), [&](std::size_t i) { return g[i].view.pitch_deg; });
          },
          "per guard, camera pitch in degrees from the horizontal; None without a camera")
      .def_property_readonly(
          "guard_new_area",
          [](const PlanHandle& h) {
            const auto& g = h.plan.guards.guards;
            return column<double>(g.size(), [&](std::size_t i) { return g[i].new_area; });
          },
          "per guard, m^2 it saw first (in guard order)")
      .def_property_readonly(
          "patch_seen", [](const PlanHandle& h) { return flags(h.plan.guards.covered); },
          "per patch: seen by some guard")
      .def_property_readonly(
          "patch_views",
          [](const PlanHandle& h) {
            std::vector<std::uint32_t> count(h.plan.patches.count(), 0);
            for (const auto& g : h.plan.guards.guards)
              for (auto id : g.seen) ++count[id];
            return column<std::uint32_t>(count.size(), [&](std::size_t i) { return count[i]; });
          },
          "per patch: guards seeing it (views per point)")
      .def_property_readonly(
          "single_view_coverage", [](const PlanHandle& h) { return h.plan.guards.fraction(); },
          "fraction of the surface area seen by at least one guard")
      .def_property_readonly(
          "views_histogram",
          [](const PlanHandle& h) -> py::object {
            const auto& g = h.plan.guards;
            if (!g.views.rule.multiview()) return py::none();
            std::vector<double> out;
            for (double a : g.views.histogram)
              out.push_back(g.total_measure > 0 ? a / g.total_measure : 0);
            return py::cast(out);
          },
          "views_per_point >= 2: area fractions seen by 0, 1, ..., 9, >= 10 guards (plan.json's "
          "coverage.views_histogram); None otherwise")
      .def_property_readonly(
          "patch_unreachable", [](const PlanHandle& h) { return flags(h.plan.guards.unreachable); },
          "per patch: no viewpoint found")
      .def_property_readonly(
          "patch_area",
          [](const PlanHandle& h) {
            const auto& p = h.plan.patches.patches;
            return column<double>(p.size(), [&](std::size_t i) { return p[i].area; });
          },
          "per patch, m^2")
      .def_property_readonly(
          "patch_centre",
          [](const PlanHandle& h) {
            const auto& p = h.plan.patches.patches;
            return points(p.size(), [&](std::size_t i) { return p[i].centre; });
          },
          "per patch, its centroid")
      .def_property_readonly(
          "patch_triangle",
          [](const PlanHandle& h) {
            const auto& p = h.plan.patches.patches;
            return column<std::uint32_t>(p.size(), [&](std::size_t i) { return p[i].triangle; });
          },
          "per patch, the mesh triangle its centre lies on (a shared patch of small neighbouring "
          "triangles covers more: its representative)")
      .def_property_readonly(
          "triangle_patch",
          [](const PlanHandle& h) {
            const auto whole =
                whole_triangle_patches(h.plan.patches, h.mesh.mesh->triangle_count());
            return column<std::int64_t>(whole.size(), [&](std::size_t t) {
              return whole[t] == kSplitTriangle ? std::int64_t{-1} : std::int64_t{whole[t]};
            });
          },
          "per mesh triangle, the patch covering it whole (alone or shared with its small "
          "neighbours), or -1 when it is split into pieces")
      .def_property_readonly("patch_size",
                             [](const PlanHandle& h) { return h.plan.patches.patch_size; })
      .def_property_readonly(
          "workspace",
          [](const PlanHandle& h) {
            return points(
                2, [&](std::size_t i) { return i ? h.plan.workspace.max : h.plan.workspace.min; });
          },
          "2 x 3: the workspace box's min and max corners")
      .def_property_readonly(
          "timings", [](const PlanHandle& h) { return plan_json_section(h, "timings_ms"); },
          "milliseconds per stage: plan.json's timings_ms (load, bvh, patches, free_space, "
          "guards, roadmap, tour, guard_bound, audit, total)")
      .def_property_readonly(
          "free_space", [](const PlanHandle& h) { return plan_json_section(h, "free_space"); },
          "the reachable voxels: plan.json's free_space (voxel_size, reachable_volume, voxels, "
          "dims, reachable_voxels, blocked_voxels, resolution, active_voxels, memory_bytes)")
      .def_property_readonly(
          "guard_bound", [](const PlanHandle& h) { return plan_json_section(h, "guard_bound"); },
          "lower bounds on the guard count: plan.json's guard_bound. lower (the gap's bound, "
          "gap = guards / lower) holds for any viewpoints in the workspace: the larger of "
          "witness and fractional_witness (bound, sum, witnesses, boxes, ms, ...). pool_lp "
          "(bound, value, pool, rays) bounds only covers drawn from the plan's own candidate "
          "pool and is never a gap; lower 0 with no_guard_bound=True")
      .def_property_readonly(
          "audit", [](const PlanHandle& h) { return plan_json_section(h, "audit"); },
          "the plan's coverage on independent samples: plan.json's audit (coverage, "
          "standard_error, samples, rays); None with audit_points=0 or a stopped plan")
      .def_property_readonly(
          "tour_stats", [](const PlanHandle& h) { return plan_json_section(h, "tour_stats"); },
          "plan.json's tour_stats (mst_preorder_length, improved_length, lower_bound)")
      .def_property_readonly(
          "guard_stats", [](const PlanHandle& h) { return plan_json_section(h, "guard_stats"); },
          "plan.json's guard_stats (rounds, candidates_scored, draws, rays, pruned, resolve)")
      .def_property_readonly("warnings", [](const PlanHandle& h) { return h.plan.warnings; })
      .def_property_readonly("mesh", [](const PlanHandle& h) { return h.mesh; })
      .def(
          "to_json",
          [](const PlanHandle& h) {
            return io::json_text(
                io::plan_to_json(*h.mesh.mesh, h.plan, h.options, app::plan_source(h.folder)));
          },
          "plan.json's text (docs/plan-schema.md), without the pictures' timing")
      .def(
          "write",
          [](const PlanHandle& h, const std::filesystem::path& outdir, std::optional<bool> render) {
            app::PlanFolderOptions folder = h.folder;
            if (render) folder.render = *render;
            py::gil_scoped_release release;
            app::write_plan_folder(*h.mesh.mesh, h.plan, h.options, folder, outdir);
          },
          py::arg("outdir"), py::arg("render") = py::none(),
          R"(Writes the CLI's output folder: guards.csv, path.csv, path.ply, path.gltf,
config.toml, view_<name>.png and report.html (render=True; default: unless no_render=True was
given to plan()), plan.json last. The same files `sightline plan MESH -o OUTDIR` writes.)")
      .def("__repr__", [](const PlanHandle& h) {
        return "<sightline.Plan " + std::string(to_string(h.plan.guards.status)) + ", " +
               std::to_string(h.plan.guards.guards.size()) + " guards, coverage " +
               std::string(py::str(py::float_(h.plan.guards.rule_fraction()))) + ", path " +
               std::string(py::str(py::float_(h.plan.path_length))) + " m>";
      });

  m.def("plan", &run_plan, py::arg("mesh"), py::kw_only(), py::arg("progress") = py::none(),
        plan_docstring().c_str());
}

}  // namespace sightline::python
