#pragma once
// The module's exceptions and the translation of Sightline's C++ errors into them:
//   ParameterError (ValueError) -> sightline.ParameterError, .keyword names the argument
//   InputError (a file)         -> sightline.MeshError (OSError), .filename
//   GeometryError (mesh content) -> sightline.GeometryError (ValueError), .triangle or None
//   BackendError, RenderError   -> RuntimeError
#include <pybind11/pybind11.h>

#include <string>

namespace sightline::python {

namespace py = pybind11;

// Creates the exception classes in `m` and registers the translator.
void register_errors(py::module_& m);

// Raises sightline.ParameterError for `keyword` with `message` (already in keyword terms).
[[noreturn]] void throw_parameter_error(const std::string& keyword, const std::string& message);

}  // namespace sightline::python
