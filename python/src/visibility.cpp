// sightline.visibility(): the `sightline visibility` command as a function
// (app/visibility_query.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "app/visibility_query.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "keywords.hpp"
#include "mesh.hpp"

namespace sightline::python {
namespace {

struct VisibilityResult {
  app::VisibilityRequest request;
  app::VisibilityReport report;
};

VisibilityResult run_visibility(const py::object& mesh_or_path, const py::object& point,
                                const py::kwargs& kwargs) {
  CLI::App app{"visibility"};
  app::VisibilityFlags f;
  f.add_to(app);
  py::dict all(kwargs);
  if (all.contains("from_")) throw py::type_error("visibility(): pass the viewpoint as `point`");
  all["from"] = point;
  parse_arguments(app, to_arguments(app, all, "visibility"));
  VisibilityResult out;
  out.request = app::visibility_request(f);
  const MeshHandle mesh = mesh_argument(mesh_or_path, kwargs);
  {
    py::gil_scoped_release release;
    out.report = app::visibility_of(*mesh.mesh, out.request);
  }
  for (const auto& w : out.report.warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
  return out;
}

}  // namespace

void register_visibility(py::module_& m) {
  py::class_<VisibilityResult>(m, "Visibility", "What one viewpoint sees (visibility()).")
      .def_property_readonly(
          "seen_area", [](const VisibilityResult& v) { return v.report.seen_area; }, "m^2")
      .def_property_readonly(
          "total_area", [](const VisibilityResult& v) { return v.report.patches.total_area; },
          "m^2")
      .def_property_readonly(
          "fraction", [](const VisibilityResult& v) { return v.report.fraction; },
          "of the surface area")
      .def_property_readonly("rays", [](const VisibilityResult& v) { return v.report.rays; })
      .def_property_readonly("patch_size",
                             [](const VisibilityResult& v) { return v.report.patches.patch_size; })
      .def_property_readonly(
          "patch_seen",
          [](const VisibilityResult& v) {
            py::array_t<bool> a =
                column<bool>(v.report.patches.count(), [](std::size_t) { return false; });
            auto w = a.mutable_unchecked<1>();
            for (auto id : v.report.seen) w(static_cast<py::ssize_t>(id)) = true;
            return a;
          },
          "per patch: seen from the viewpoint")
      .def_property_readonly(
          "patch_area",
          [](const VisibilityResult& v) {
            const auto& p = v.report.patches.patches;
            return column<double>(p.size(), [&](std::size_t i) { return p[i].area; });
          },
          "per patch, m^2")
      .def_property_readonly(
          "patch_triangle",
          [](const VisibilityResult& v) {
            const auto& p = v.report.patches.patches;
            return column<std::uint32_t>(p.size(), [&](std::size_t i) { return p[i].triangle; });
          },
          "per patch, the mesh triangle its centre lies on (a shared patch of small neighbouring "
          "triangles covers more: its representative)")
      .def_property_readonly(
          "yaw",
          [](const VisibilityResult& v) -> py::object {
            if (!v.request.pose) return py::none();
            return py::float_(v.request.pose->view.yaw_deg);
          },
          "the camera's yaw in degrees, None without a camera")
      .def_property_readonly(
          "pitch",
          [](const VisibilityResult& v) -> py::object {
            if (!v.request.pose) return py::none();
            return py::float_(v.request.pose->view.pitch_deg);
          },
          "the camera's pitch in degrees, None without a camera")
      .def("__repr__", [](const VisibilityResult& v) {
        return "<sightline.Visibility " + std::to_string(v.report.seen.size()) + " of " +
               std::to_string(v.report.patches.count()) + " patches, fraction " +
               std::string(py::str(py::float_(v.report.fraction))) + ">";
      });

  m.def("visibility", &run_visibility, py::arg("mesh"), py::arg("point"),
        R"(visibility(mesh, point, **options) -> Visibility

What a viewpoint at `point` (x, y, z) sees of `mesh` (a Mesh or a path), like
`sightline visibility MESH --from X,Y,Z`. The keywords are that command's flags: max_range,
min_range, max_incidence, two_sided, patch_size, fov or camera (with gsd), look_at or yaw and
pitch (with a camera), scale, units, max_triangles; the same checks and messages as plan().
The GIL is released while rays are cast.)");
}

}  // namespace sightline::python
