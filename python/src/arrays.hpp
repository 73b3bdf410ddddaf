#pragma once
// New numpy arrays filled from C++ containers (copies: the values are computed or scattered
// across structs). Mesh arrays are views instead (mesh.cpp).
#include <pybind11/numpy.h>

#include <cstddef>

#include "core/math.hpp"

namespace sightline::python {

namespace py = pybind11;

// A length-n array of T with value(i) at i.
template <class T>
py::array_t<T> column(std::size_t n, auto&& value) {
  py::array_t<T> a(static_cast<py::ssize_t>(n));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < n; ++i) m(static_cast<py::ssize_t>(i)) = value(i);
  return a;
}

// An n x 3 array with point(i) (a Vec3) in row i.
inline py::array_t<double> points(std::size_t n, auto&& point) {
  py::array_t<double> a({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = point(i);
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = p[k];
  }
  return a;
}

}  // namespace sightline::python
