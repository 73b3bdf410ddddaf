#include "mesh.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <limits>

#include "app/cli_util.hpp"
#include "core/error.hpp"
#include "errors.hpp"
#include "io/mesh_loader.hpp"
#include "keywords.hpp"

namespace sightline::python {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are viewed as N x 3 doubles");
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t), "triangles viewed as N x 3");

// A read-only numpy view of `count` rows of `cols` T at `data`, keeping `owner` alive.
template <class T>
py::array view(const T* data, std::size_t count, std::size_t cols, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(cols * sizeof(T))};
  if (cols > 1) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

MeshHandle from_arrays(const py::object& vertices_in, const py::object& triangles_in,
                       std::size_t max_triangles) {
  const auto vertices =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices_in);
  if (!vertices || vertices.ndim() != 2 || vertices.shape(1) != 3) {
    throw py::value_error("vertices: expected an N x 3 array of numbers");
  }
  const py::array tri_any = py::array::ensure(triangles_in);
  if (!tri_any || tri_any.ndim() != 2 || tri_any.shape(1) != 3) {
    throw py::value_error("triangles: expected an M x 3 array of vertex indices");
  }
  if (tri_any.dtype().kind() != 'i' && tri_any.dtype().kind() != 'u') {
    throw py::type_error("triangles: expected integer vertex indices, got dtype " +
                         std::string(py::str(tri_any.dtype())));
  }
  const auto triangles =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(tri_any);
  RawMesh raw;
  const auto v = vertices.unchecked<2>();
  raw.vertices.resize(static_cast<std::size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    raw.vertices[static_cast<std::size_t>(i)] = {v(i, 0), v(i, 1), v(i, 2)};
  const auto t = triangles.unchecked<2>();
  raw.triangles.resize(static_cast<std::size_t>(t.shape(0)));
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t id = t(i, k);
      // Negative or huge indices would wrap in uint32; build_mesh reports the rest by triangle.
      if (id < 0 || id > std::numeric_limits<std::uint32_t>::max()) {
        throw GeometryError("vertex index " + std::to_string(id) + " out of range",
                            static_cast<std::size_t>(i));
      }
      raw.triangles[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] =
          static_cast<std::uint32_t>(id);
    }
  }
  MeshBuildOptions o;
  o.max_triangles = max_triangles;
  MeshHandle h;
  {
    py::gil_scoped_release release;
    h.mesh = std::make_shared<const Mesh>(build_mesh(std::move(raw), o));
  }
  return h;
}

}  // namespace

MeshHandle load_mesh_file(const std::filesystem::path& path, const py::dict& kwargs) {
  CLI::App app;
  app::MeshFlags flags;
  flags.add_to(app);
  parse_arguments(app, to_arguments(app, kwargs, "load_mesh"));
  const io::LoadOptions options = flags.load_options();
  MeshHandle h;
  h.source = path.string();
  h.scale = options.scale;
  {
    py::gil_scoped_release release;
    io::LoadedMesh loaded = io::load_mesh(path, options);
    h.load_ms = loaded.load_ms;
    h.warnings = std::move(loaded.warnings);
    h.mesh = std::make_shared<const Mesh>(std::move(loaded.mesh));
  }
  for (const auto& w : h.warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, (h.source + ": " + w).c_str(), 1) != 0) {
      throw py::error_already_set();
    }
  }
  return h;
}

MeshHandle mesh_argument(const py::object& mesh_or_path, const py::kwargs& kwargs) {
  const bool given = py::isinstance<MeshHandle>(mesh_or_path);
  py::dict load;
  for (const char* k : {"scale", "units", "max_triangles"}) {
    if (!kwargs.contains(k) || kwargs[k].is_none()) continue;
    if (given) {
      throw_parameter_error(k, std::string("invalid ") + k +
                                   ": applies to a path; pass it to load_mesh() for a Mesh");
    }
    load[k] = kwargs[k];
  }
  if (given) return mesh_or_path.cast<MeshHandle>();
  return load_mesh_file(mesh_or_path.cast<std::filesystem::path>(), load);
}

void register_mesh(py::module_& m) {
  py::class_<MeshHandle>(m, "Mesh", R"(A validated triangle mesh in metres.

Built by load_mesh() or Mesh.from_arrays(). Validation welds duplicate vertex positions, drops
degenerate triangles and turns closed meshes facing inwards outwards, so `vertices` and
`triangles` are the arrays after that (equal to the input for a clean mesh). The arrays are
read-only views into the mesh, not copies.)")
      .def_static("from_arrays", &from_arrays, py::arg("vertices"), py::arg("triangles"),
                  py::arg("max_triangles") = MeshBuildOptions{}.max_triangles,
                  R"(Mesh from an N x 3 array of vertex positions (metres) and an M x 3 array of
vertex indices, e.g. trimesh's mesh.vertices / mesh.faces or Open3D's np.asarray(mesh.vertices)
/ np.asarray(mesh.triangles). Raises GeometryError naming the triangle for NaN coordinates or
out-of-range indices, and when no valid triangle is left.)")
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            const Mesh& mesh = *self.cast<const MeshHandle&>().mesh;
            return view(mesh.vertices.data()->data(), mesh.vertices.size(), 3, self);
          },
          "N x 3 float64 vertex positions, metres (read-only view)")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const Mesh& mesh = *self.cast<const MeshHandle&>().mesh;
            return view(mesh.triangles.data()->data(), mesh.triangles.size(), 3, self);
          },
          "M x 3 uint32 vertex indices, counter-clockwise seen from outside (read-only view)")
      .def_property_readonly(
          "normals",
          [](py::object self) {
            const Mesh& mesh = *self.cast<const MeshHandle&>().mesh;
            return view(mesh.normals.data()->data(), mesh.normals.size(), 3, self);
          },
          "M x 3 unit normal per triangle (read-only view)")
      .def_property_readonly(
          "areas",
          [](py::object self) {
            const Mesh& mesh = *self.cast<const MeshHandle&>().mesh;
            return view(mesh.areas.data(), mesh.areas.size(), 1, self);
          },
          "area per triangle, m^2 (read-only view)")
      .def_property_readonly(
          "object_ids",
          [](py::object self) {
            const Mesh& mesh = *self.cast<const MeshHandle&>().mesh;
            return view(mesh.object_ids.data(), mesh.object_ids.size(), 1, self);
          },
          "source object (node instance) of each triangle (read-only view)")
      .def_property_readonly("object_names",
                             [](const MeshHandle& h) { return h.mesh->object_names; })
      .def_property_readonly(
          "area", [](const MeshHandle& h) { return h.mesh->surface_area; }, "surface area, m^2")
      .def_property_readonly(
          "bbox",
          [](const MeshHandle& h) {
            py::array_t<double> box({2, 3});
            auto b = box.mutable_unchecked<2>();
            for (int k = 0; k < 3; ++k) {
              b(0, k) = h.mesh->bbox.min[k];
              b(1, k) = h.mesh->bbox.max[k];
            }
            return box;
          },
          "2 x 3 array: the bounding box's min and max corners, metres")
      .def_property_readonly(
          "closed", [](const MeshHandle& h) { return h.mesh->closed; },
          "every edge shared by exactly two oppositely oriented triangles")
      .def_property_readonly(
          "source",
          [](const MeshHandle& h) -> py::object {
            return h.source.empty() ? py::object(py::none()) : py::object(py::str(h.source));
          },
          "the file it was loaded from, or None")
      .def_property_readonly(
          "scale", [](const MeshHandle& h) { return h.scale; },
          "metres per file unit applied at load")
      .def_property_readonly("warnings", [](const MeshHandle& h) { return h.warnings; })
      .def_property_readonly("degenerate_dropped",
                             [](const MeshHandle& h) { return h.mesh->degenerate_dropped; })
      .def_property_readonly("vertices_welded",
                             [](const MeshHandle& h) { return h.mesh->vertices_welded; })
      .def(
          "__len__", [](const MeshHandle& h) { return h.mesh->triangle_count(); },
          "the number of triangles")
      .def("__repr__", [](const MeshHandle& h) {
        return "<sightline.Mesh " + std::to_string(h.mesh->vertices.size()) + " vertices, " +
               std::to_string(h.mesh->triangle_count()) + " triangles, area " +
               std::string(py::str(py::float_(h.mesh->surface_area))) + " m^2" +
               (h.mesh->closed ? ", closed" : "") + (h.source.empty() ? "" : ", from " + h.source) +
               ">";
      });

  m.def(
      "load_mesh",
      [](const std::filesystem::path& path, const py::kwargs& kwargs) {
        return load_mesh_file(path, kwargs);
      },
      py::arg("path"),
      R"(load_mesh(path, *, scale=None, units=None, max_triangles=None) -> Mesh

Loads any format assimp reads (OBJ, STL, PLY, glTF, FBX, ...). scale multiplies coordinates
(file units to metres); units is one of mm, cm, m, in, ft (not with scale). Raises MeshError
(an OSError) for a file that is missing or cannot be read, ParameterError for bad keywords.
Loader warnings are issued as UserWarning and kept in Mesh.warnings.)");
}

}  // namespace sightline::python
