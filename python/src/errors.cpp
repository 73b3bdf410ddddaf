#include "errors.hpp"

#include <pybind11/eval.h>

#include "app/plan_flags.hpp"
#include "core/error.hpp"
#include "keywords.hpp"
#include "render/render_error.hpp"

namespace sightline::python {
namespace {

// Created once and kept for the interpreter's life (never released: a static py::object would
// be destroyed after the interpreter).
PyObject* parameter_error = nullptr;
PyObject* mesh_error = nullptr;
PyObject* geometry_error = nullptr;

// Raises an instance of `type` built from `message`, with extra attributes.
void set_error(PyObject* type, const std::string& message, const char* attr, py::object value) {
  py::object e = py::reinterpret_borrow<py::object>(type)(message);
  e.attr(attr) = std::move(value);
  PyErr_SetObject(type, e.ptr());
}

}  // namespace

void throw_parameter_error(const std::string& keyword, const std::string& message) {
  set_error(parameter_error, message, "keyword", py::str(keyword));
  throw py::error_already_set();
}

void register_errors(py::module_& m) {
  parameter_error = PyErr_NewExceptionWithDoc(
      "sightline.ParameterError",
      "An argument out of its valid range; .keyword names it (the same checks and text as the "
      "CLI's flags).",
      PyExc_ValueError, nullptr);
  // OSError's own str() with .filename set reads "[Errno None] None: 'file'": ours says why.
  py::dict scope, body;
  scope["__builtins__"] = py::module_::import("builtins");
  py::exec("def __str__(self):\n    return str(self.args[0]) if self.args else ''\n", scope, body);
  mesh_error = PyErr_NewExceptionWithDoc(
      "sightline.MeshError",
      "A file (mesh, camera, config) that cannot be used: missing, unreadable, malformed; "
      ".filename names it.",
      PyExc_OSError, body.ptr());
  geometry_error = PyErr_NewExceptionWithDoc(
      "sightline.GeometryError",
      "Mesh content that cannot be planned on (NaN coordinates, out-of-range indices, no valid "
      "triangle); .triangle is the triangle's index or None.",
      PyExc_ValueError, nullptr);
  // add_object takes its own reference; ours (from PyErr_NewException) stays for the translator.
  m.add_object("ParameterError", py::handle(parameter_error));
  m.add_object("MeshError", py::handle(mesh_error));
  m.add_object("GeometryError", py::handle(geometry_error));

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterError& e) {
      // Core names the setting by its key, which is also the keyword.
      set_error(parameter_error, e.what(), "keyword", py::str(e.key()));
    } catch (const InputError& e) {
      set_error(mesh_error, with_keywords(e.what()), "filename", py::str(e.file()));
    } catch (const GeometryError& e) {
      // Core names settings as {key}; a keyword is the key itself.
      set_error(geometry_error,
                app::spell_plan_settings(e.what(), [](const std::string& key) { return key; }),
                "triangle",
                e.triangle() == GeometryError::npos ? py::object(py::none())
                                                    : py::object(py::int_(e.triangle())));
    } catch (const render::RenderError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const BackendError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

}  // namespace sightline::python
