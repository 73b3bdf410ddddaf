// The `sightline` Python module: see python/sightline.pyi for the API in one place.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "app/plan_flags.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "keywords.hpp"
#include "mesh.hpp"
#include "sightline_version.hpp"

namespace sightline::python {

const std::string& plan_docstring() {
  static const std::string doc = [] {
    CLI::App app;
    app::PlanFlags f;
    add_plan_flags(app, f);
    std::string d = R"(plan(mesh, *, progress=None, **options) -> Plan | FloorPlan

Plans guards and the inspection path for `mesh` (a Mesh, or a path to load) like
`sightline plan`; a floor plan path (.geojson, .wkt) gives a FloorPlan (the planar planner;
fov=H is its sector, yaw="fixed:DEG" its heading). Every flag of `sightline plan` is a keyword (--max-range -> max_range), with
the same defaults, checks and messages: ParameterError (a ValueError) names the keyword,
MeshError (an OSError) a file that cannot be used. True gives a flag, sequences are
comma-separated values (fov=(84, 62), start=(0, 0, 1), size=(800, 600)).

The GIL is released while planning. progress(p: Progress) is called with the GIL held, at most
four times a second during guard selection; returning False stops the plan (status
"stopped"), an exception it raises is re-raised by plan(). Ctrl-C stops guard selection and
raises KeyboardInterrupt.

Keywords:
)";
    for (const CLI::Option* o : app.get_options()) {
      if (o->get_lnames().empty() || o->get_lnames().front() == "help") continue;
      d += "  " + keyword_of(o->get_lnames().front()) + ": " + with_keywords(o->get_description()) +
           "\n";
    }
    return d;
  }();
  return doc;
}

}  // namespace sightline::python

PYBIND11_MODULE(sightline, m) {
  using namespace sightline::python;
  m.doc() =
      "Sightline: inspection path planning over 3D meshes (guards that see the surface, "
      "joined into a short collision-free path).";
  m.attr("__version__") = SIGHTLINE_VERSION;
  register_errors(m);
  register_mesh(m);
  register_plan(m);
  register_floor_plan(m);
  register_visibility(m);
  register_audit(m);
  register_export(m);
  m.def(
      "plan_keywords",
      [] {
        std::vector<std::string> keys;
        for (const auto& row : sightline::app::PlanFlags::settings()) keys.push_back(row.key);
        return keys;
      },
      "The keywords plan() accepts besides progress: the keys of the plan settings table (the "
      "flags of `sightline plan`).");
}
