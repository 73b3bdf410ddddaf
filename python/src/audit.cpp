// sightline.audit(): coverage measured independently of the planner (core/audit/), for a Plan
// or any viewpoints over a mesh, like `sightline audit`.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "app/audit_query.hpp"
#include "app/cli_util.hpp"
#include "app/sensor_flags.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "core/audit/coverage_audit.hpp"
#include "errors.hpp"
#include "io/viewpoints_file.hpp"
#include "keywords.hpp"
#include "mesh.hpp"
#include "plan_handle.hpp"

namespace sightline::python {
namespace {

struct AuditRun {
  AuditResult result;
  double surface_area = 0.0;
};

// N x 3 positions, or N x 5 with yaw and pitch (degrees): oriented viewpoints.
std::vector<AuditViewpoint> viewpoints_of(const py::handle& obj) {
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    return io::read_viewpoints(obj.cast<std::filesystem::path>());
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 5)) {
    throw py::value_error(
        "viewpoints: expected an N x 3 (x, y, z) or N x 5 (x, y, z, yaw, "
        "pitch) array, or a CSV / plan.json path");
  }
  const auto v = a.unchecked<2>();
  std::vector<AuditViewpoint> out(static_cast<std::size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    auto& p = out[static_cast<std::size_t>(i)];
    p.position = {v(i, 0), v(i, 1), v(i, 2)};
    if (v.shape(1) == 5) p.oriented = true, p.yaw_deg = v(i, 3), p.pitch_deg = v(i, 4);
  }
  return out;
}

AuditRun run_audit(const py::object& target, const py::object& viewpoints,
                   const py::kwargs& kwargs) {
  // The flags of `sightline audit` (tools/cmd_audit.cpp) that apply to a call.
  CLI::App app{"audit"};
  AuditOptions options;
  std::string fov;
  std::optional<double> clearance;
  app::SensorFlags sensor;
  app::MeshFlags mesh_flags;
  app.add_option("--points", options.samples, "Surface samples (default 100000)");
  app.add_option("--seed", options.seed, "Sampling seed");
  app.add_option("--fov", fov,
                 "Camera frustum H,V for oriented viewpoints (default 84,62, or the plan's)");
  app.add_option("--clearance", clearance,
                 "Distance viewpoints keep from surfaces, for coverability");
  std::optional<std::size_t> views_per_point;
  std::optional<std::string> triangulation_angle;
  app.add_option("--views-per-point", views_per_point,
                 "K >= 2: the area seen by K viewpoints with a pair within the angles");
  app.add_option("--triangulation-angle", triangulation_angle, "LO,HI degrees");
  sensor.add_to(app);
  mesh_flags.add_to(app);
  parse_arguments(app, to_arguments(app, kwargs, "audit"));

  MeshHandle mesh;
  std::vector<AuditViewpoint> views;
  double keep_clearance = clearance.value_or(0.0);
  if (py::isinstance<PlanHandle>(target)) {
    // Mesh, sensor, clearance and guards from the plan; only the sampling keywords apply.
    for (const auto& [key, value] : kwargs) {
      const std::string k = py::str(key);
      if (!value.is_none() && k != "points" && k != "seed" && k != "views_per_point" &&
          k != "triangulation_angle") {
        throw_parameter_error(k, "invalid " + k + ": comes from the plan when auditing a Plan");
      }
    }
    if (!viewpoints.is_none())
      throw py::type_error("audit(plan): the viewpoints are the plan's guards");
    const PlanHandle& plan = target.cast<const PlanHandle&>();
    mesh = plan.mesh;
    options.sensor = plan.plan.sensor;
    keep_clearance = plan.plan.clearance;  // the one used (options may say "default")
    options.views = plan.plan.guards.views.rule;  // the plan's rule unless given
    if (plan.plan.camera) {
      options.fov_h_deg = plan.plan.camera->fov_h_deg;
      options.fov_v_deg = plan.plan.camera->fov_v_deg;
    }
    for (const Guard& g : plan.plan.guards.guards) {
      AuditViewpoint v;
      v.position = g.position;
      if (plan.plan.camera)
        v.oriented = true, v.yaw_deg = g.view.yaw_deg, v.pitch_deg = g.view.pitch_deg;
      views.push_back(v);
    }
  } else {
    if (viewpoints.is_none())
      throw py::type_error("audit(mesh, viewpoints): viewpoints are needed");
    options.sensor = sensor.constraints();
    mesh = mesh_argument(target, kwargs);
    views = viewpoints_of(viewpoints);
    if (!fov.empty()) {
      const auto v = app::parse_numbers(fov, 2, "fov");
      options.fov_h_deg = v[0], options.fov_v_deg = v[1];
    }
  }
  if (views_per_point) options.views.views = *views_per_point;
  if (triangulation_angle) {
    const auto a = app::parse_numbers(*triangulation_angle, 2, "triangulation_angle");
    options.views.angle_lo_deg = a[0], options.views.angle_hi_deg = a[1];
  }
  options.validate();
  AuditRun run;
  run.surface_area = mesh.mesh->surface_area;
  std::string warning;
  {
    py::gil_scoped_release release;
    run.result = app::audit_viewpoints(*mesh.mesh, views, options, keep_clearance, warning);
  }
  if (!warning.empty() && PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0)
    throw py::error_already_set();
  return run;
}

}  // namespace

void register_audit(py::module_& m) {
  py::class_<AuditRun>(m, "Audit",
                       "Coverage measured on stratified surface samples with plain rays (audit()).")
      .def_property_readonly(
          "coverage", [](const AuditRun& a) { return a.result.coverage; },
          "fraction of the surface area seen by some viewpoint")
      .def_property_readonly(
          "standard_error", [](const AuditRun& a) { return a.result.standard_error; },
          "binomial standard error of coverage")
      .def_property_readonly(
          "coverable", [](const AuditRun& a) { return a.result.coverable; },
          "fraction seen, or seeable from some free viewpoint found")
      .def_property_readonly("coverable_standard_error",
                             [](const AuditRun& a) { return a.result.coverable_standard_error; })
      .def_property_readonly("coverable_estimated",
                             [](const AuditRun& a) { return a.result.coverable_estimated; })
      .def_property_readonly("samples", [](const AuditRun& a) { return a.result.samples; })
      .def_property_readonly("viewpoints", [](const AuditRun& a) { return a.result.viewpoints; })
      .def_property_readonly("viewpoints_inside_solid",
                             [](const AuditRun& a) { return a.result.viewpoints_inside_solid; })
      .def_property_readonly("rays", [](const AuditRun& a) { return a.result.rays; })
      .def_property_readonly(
          "covered_area", [](const AuditRun& a) { return a.result.coverage * a.surface_area; },
          "m^2")
      .def_property_readonly(
          "sample_points",
          [](const AuditRun& a) {
            const auto& p = a.result.points;
            return points(p.size(), [&](std::size_t i) { return p[i].position; });
          },
          "S x 3 surface sample positions")
      .def_property_readonly(
          "sample_state",
          [](const AuditRun& a) {
            const auto& s = a.result.state;
            return column<std::uint8_t>(
                s.size(), [&](std::size_t i) { return static_cast<std::uint8_t>(s[i]); });
          },
          "per sample: 0 covered, 1 uncovered, 2 not coverable")
      .def_property_readonly(
          "objects",
          [](const AuditRun& a) {
            py::list out;
            for (const auto& o : a.result.objects) {
              py::dict d;
              d["name"] = o.name, d["area"] = o.area, d["samples"] = o.samples;
              d["coverage"] = o.coverage, d["coverable"] = o.coverable;
              out.append(d);
            }
            return out;
          },
          "per object: name, area, samples, coverage, coverable")
      .def_property_readonly(
          "gaps",
          [](const AuditRun& a) {
            py::list out;
            for (const auto& g : a.result.gaps) {
              py::dict d;
              d["centroid"] = std::vector<double>{g.centroid.x(), g.centroid.y(), g.centroid.z()};
              d["area"] = g.area, d["samples"] = g.samples, d["not_coverable"] = g.not_coverable;
              d["nearest_viewpoint"] = g.nearest_viewpoint == SIZE_MAX
                                           ? py::object(py::none())
                                           : py::object(py::int_(g.nearest_viewpoint));
              d["nearest_distance"] = std::isfinite(g.nearest_distance)
                                          ? py::object(py::float_(g.nearest_distance))
                                          : py::object(py::none());
              out.append(d);
            }
            return out;
          },
          "uncovered clusters, largest first")
      .def_property_readonly(
          "views_coverage",
          [](const AuditRun& a) {
            return a.result.views_counted ? py::object(py::float_(a.result.views_coverage))
                                          : py::object(py::none());
          },
          "views_per_point >= 2: fraction of the area seen by K viewpoints with a pair within "
          "triangulation_angle (None otherwise)")
      .def_property_readonly("views_standard_error",
                             [](const AuditRun& a) {
                               return a.result.views_counted
                                          ? py::object(py::float_(a.result.views_standard_error))
                                          : py::object(py::none());
                             })
      .def_property_readonly(
          "views_histogram",
          [](const AuditRun& a) {
            return a.result.views_counted
                       ? py::object(py::cast(std::vector<double>(a.result.views_histogram.begin(),
                                                                 a.result.views_histogram.end())))
                       : py::object(py::none());
          },
          "area fractions seen by 0, 1, ..., 9, >= 10 viewpoints (views_per_point >= 2)")
      .def("__repr__", [](const AuditRun& a) {
        return "<sightline.Audit coverage " + std::string(py::str(py::float_(a.result.coverage))) +
               " +- " + std::string(py::str(py::float_(a.result.standard_error))) + ", " +
               std::to_string(a.result.samples) + " samples>";
      });

  m.def("audit", &run_audit, py::arg("target"), py::arg("viewpoints") = py::none(),
        R"(audit(target, viewpoints=None, *, points=100000, seed=1, **options) -> Audit

Coverage measured independently of the planner, like `sightline audit`: stratified surface
samples tested against the viewpoints with plain rays (range, incidence, frustum, occlusion).
`target` is a Plan (its mesh, sensor, camera FOV, clearance and guards), or a Mesh / path with
`viewpoints`: an N x 3 array, N x 5 with yaw and pitch (oriented, seeing inside fov), or a CSV /
plan.json path. With a mesh the keywords are `sightline audit`'s: points, seed, fov,
clearance, max_range, min_range, max_incidence, two_sided, scale, units, max_triangles.
views_per_point=K (default: the plan's, else 1) and triangulation_angle=(LO, HI) count every
viewpoint seeing a sample: views_coverage is the area seen K times with a pair within the
angles, views_histogram the area by view count.)");
}

}  // namespace sightline::python
