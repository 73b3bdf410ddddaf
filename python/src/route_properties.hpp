#pragma once
// The properties sightline.Plan and sightline.FloorPlan share, read from a core Plan (a floor
// plan's is lifted to z = 0, lengths in the area fields): status, guards, path, tour, coverage.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>

#include "arrays.hpp"
#include "core/planner.hpp"

namespace sightline::python {

// `plan_of(handle)` returns the handle's `const Plan&`.
template <class Handle, class PlanOf>
void def_route_properties(py::class_<Handle>& c, PlanOf plan_of) {
  c.def_property_readonly(
       "status",
       [plan_of](const Handle& h) { return std::string(to_string(plan_of(h).guards.status)); },
       "complete, partial, time_limit, max_guards or stopped (progress returned False, or "
       "Ctrl-C)")
      .def_property_readonly(
          "guards",
          [plan_of](const Handle& h) {
            const auto& g = plan_of(h).guards.guards;
            return points(g.size(), [&](std::size_t i) { return g[i].position; });
          },
          "N x 3 guard positions, metres, in guard order")
      .def_property_readonly(
          "unreachable_guards",
          [plan_of](const Handle& h) {
            const auto& g = plan_of(h).unreachable_guards;
            return points(g.size(), [&](std::size_t i) { return g[i].position; });
          },
          "K x 3 guards no collision-free path reaches (dropped from guards)")
      .def_property_readonly(
          "tour",
          [plan_of](const Handle& h) {
            const auto& t = plan_of(h).tour;
            return column<std::int64_t>(
                t.size(), [&](std::size_t i) { return static_cast<std::int64_t>(t[i]); });
          },
          "guard indices in visiting order")
      .def_property_readonly(
          "path",
          [plan_of](const Handle& h) {
            const auto& p = plan_of(h).path;
            return points(p.size(), [&](std::size_t i) { return p[i]; });
          },
          "M x 3 polyline from the start through every guard, metres")
      .def_property_readonly(
          "path_guard",
          [plan_of](const Handle& h) {
            const auto& p = plan_of(h).path_guard;
            return column<std::int64_t>(p.size(), [&](std::size_t i) { return p[i]; });
          },
          "per path point, the guard index there or -1")
      .def_property_readonly("path_length",
                             [plan_of](const Handle& h) { return plan_of(h).path_length; })
      .def_property_readonly("closed", [plan_of](const Handle& h) { return plan_of(h).closed; })
      .def_property_readonly(
          "coverage",
          [plan_of](const Handle& h) {
            const auto& g = plan_of(h).guards;
            if constexpr (requires { g.rule_fraction(); })
              return g.rule_fraction();
            else
              return g.fraction();
          },
          "fraction of the surface area (floor plans: wall length) seen; with "
          "views_per_point >= 2 the area meeting the rule (plan.json's coverage.fraction)")
      .def_property_readonly("coverage_of_reachable", [plan_of](const Handle& h) {
        const auto& g = plan_of(h).guards;
        if constexpr (requires { g.rule_fraction_of_reachable(); })
          return g.rule_fraction_of_reachable();
        else
          return g.fraction_of_reachable();
      });
}

}  // namespace sightline::python
