#pragma once
// sightline.Mesh: a validated mesh (core/geometry/mesh.hpp) shared by the Python objects that
// use it, with numpy views of its arrays.
#include <pybind11/pybind11.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/geometry/up_axis.hpp"

namespace sightline::python {

namespace py = pybind11;

struct MeshHandle {
  std::shared_ptr<const Mesh> mesh;
  std::string source;  // the path as given ("" for arrays): plan.json's input.mesh
  double scale = 1.0;  // metres per file unit applied at load
  std::string scale_source = "default";  // io::LoadedMesh::scale_source
  UpAxis up;                             // the file's up axis (arrays: +z, taken as given)
  std::string up_source = "default";     // io::LoadedMesh::up_source
  double load_ms = 0.0;
  std::vector<std::string> warnings;
};

// Loads a file with load_mesh()'s keywords (scale, units, up, max_triangles: the CLI's flags).
MeshHandle load_mesh_file(const std::filesystem::path& path, const py::dict& kwargs);

// A function's mesh argument: a Mesh as it is, or a path (str / os.PathLike) loaded with the
// call's load keywords (scale, units, up, max_triangles; ParameterError when given with a Mesh).
MeshHandle mesh_argument(const py::object& mesh_or_path, const py::kwargs& kwargs);

void register_mesh(py::module_& m);

}  // namespace sightline::python
