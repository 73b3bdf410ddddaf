// sightline.plan() on a floor plan: the planar job of `sightline plan FILE.geojson` (the same
// checks, plan and folder), with the GIL released and the 3D plan's progress and stop rules.
#include "floor_plan.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <utility>

#include "app/planar_plan_job.hpp"
#include "arrays.hpp"
#include "io/plan_json.hpp"
#include "plan_handle.hpp"
#include "plan_run.hpp"
#include "route_properties.hpp"

namespace sightline::python {
namespace {

// sightline.FloorPlan's C++ side. Shared: the scene is not copyable.
struct FloorPlanHandle {
  app::PlanJob job;
  std::shared_ptr<const app::PlanarJobResult> result;
  const PlanarPlan& plan() const { return result->plan; }
  const Plan& lifted() const { return result->lifted; }
};

}  // namespace

py::object plan_floor(app::PlanJob job, const py::object& progress) {
  FloorPlanHandle h;
  h.job = std::move(job);
  PlanRun run(progress);
  h.job.options.stop.cancel = [&run] { return run.should_stop(); };
  const PlanarGuardProgressCallback on_progress = [&run](const CoverProgress& p) {
    run.progress(p);
  };
  {
    py::gil_scoped_release release;
    h.result =
        std::make_shared<const app::PlanarJobResult>(app::plan_planar_job(h.job, on_progress));
  }
  h.job.options.stop.cancel = nullptr;  // `run` ends here
  run.raise_pending();
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C after the guards
  return py::cast(std::move(h));
}

void register_floor_plan(py::module_& m) {
  py::class_<FloorPlanHandle> cls(
      m, "FloorPlan",
      "plan() of a floor plan (GeoJSON, WKT): guards and path at z = 0, lengths of wall where "
      "a Plan has areas (docs/plan-schema.md, planar plans).");
  def_route_properties(cls, [](const FloorPlanHandle& h) -> const Plan& { return h.lifted(); });
  cls.def_property_readonly(
         "mode", [](const FloorPlanHandle& h) { return h.job.exterior ? "exterior" : "interior"; },
         "interior (inside the rooms) or exterior (around the shapes)")
      .def_property_readonly(
          "heading",
          [](const FloorPlanHandle& h) -> py::object {
            if (!h.plan().sector) return py::none();
            const auto& g = h.plan().guards.guards;
            return column<double>(g.size(), [&](std::size_t i) { return g[i].heading_deg; });
          },
          "per guard, the sector's heading in degrees from +x towards +y; None without fov")
      .def_property_readonly(
          "timings",
          [](const FloorPlanHandle& h) { return json_section(h.result->json, "timings_ms"); },
          "milliseconds per stage: plan.json's timings_ms")
      .def(
          "to_json", [](const FloorPlanHandle& h) { return io::json_text(h.result->json); },
          "plan.json's text (docs/plan-schema.md, read in 2D)")
      .def(
          "write",
          [](const FloorPlanHandle& h, const std::filesystem::path& outdir,
             std::optional<bool> render) {
            const bool draw = render.value_or(h.job.render);
            py::gil_scoped_release release;
            app::write_planar_folder(h.job, *h.result, outdir, draw);
          },
          py::arg("outdir"), py::arg("render") = py::none(),
          R"(Writes the CLI's output folder: guards.csv, path.csv, path.ply, path.gltf,
config.toml, view_top.png and view_iso.png (render=True; default: unless no_render=True was
given to plan()), plan.json last. The same files `sightline plan FILE -o OUTDIR` writes.)")
      .def("__repr__", [](const FloorPlanHandle& h) {
        return "<sightline.FloorPlan " + std::string(to_string(h.plan().guards.status)) + ", " +
               std::to_string(h.plan().guards.guards.size()) + " guards, coverage " +
               std::string(py::str(py::float_(h.plan().guards.fraction()))) + ", path " +
               std::string(py::str(py::float_(h.plan().path_length))) + " m>";
      });
}

}  // namespace sightline::python
