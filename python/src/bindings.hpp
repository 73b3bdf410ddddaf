#pragma once
// The parts of the `sightline` module, registered by module.cpp.
#include <pybind11/pybind11.h>

#include <string>

namespace sightline::python {

namespace py = pybind11;

void register_plan(py::module_& m);
void register_visibility(py::module_& m);
void register_audit(py::module_& m);
void register_floor_plan(py::module_& m);
void register_export(py::module_& m);

// plan()'s docstring: its keywords with the CLI's help text for each flag.
const std::string& plan_docstring();

}  // namespace sightline::python
