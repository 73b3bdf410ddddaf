// sightline.export(): a plan as mission files, like `sightline export` (docs/missions.md), with
// the same flags as keywords (origin=(lat, lon, alt), max_flight_time=3, ...).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "io/atomic_file.hpp"
#include "io/plan_json.hpp"
#include "keywords.hpp"
#include "plan_handle.hpp"
#include "app/mission_flags.hpp"

namespace sightline::python {
namespace {

py::dict run_export(const py::object& plan, const std::filesystem::path& outdir,
                    const py::kwargs& kwargs) {
  CLI::App app{"export"};
  app::MissionFlags flags;
  std::string formats = "qgc,wpl,kml,csv";
  app.add_option("--format", formats, "Comma-separated: qgc, wpl, kml, csv (default all)");
  flags.add_to(app);
  parse_arguments(app, to_arguments(app, kwargs, "export"));
  const auto fmt = io::parse_mission_formats(formats, "format");
  const io::MissionOptions options = flags.options();
  std::filesystem::path plan_file;
  if (py::isinstance<PlanHandle>(plan)) {
    // A Plan is exported from its plan.json, written into outdir first (Plan.to_json's text).
    const PlanHandle& h = plan.cast<const PlanHandle&>();
    std::filesystem::create_directories(outdir);
    plan_file = outdir / "plan.json";
    io::write_file_atomically(plan_file,
                              io::json_text(io::plan_to_json(*h.mesh.mesh, h.plan, h.options,
                                                             app::plan_source(h.folder))));
  } else {
    plan_file = plan.cast<std::filesystem::path>();
  }
  app::ExportOutcome r;
  {
    py::gil_scoped_release release;
    r = app::export_mission(plan_file, outdir, fmt, options, flags.footprint,
                            flags.allow_below_origin);
  }
  py::dict d;
  std::vector<std::string> files;
  for (const auto& f : r.files) files.push_back(f.string());
  d["files"] = files;
  d["waypoints"] = r.waypoints;
  d["photos"] = r.guards;
  d["split"] = r.split;
  d["sorties"] = r.sortie_lines.empty() ? std::size_t{1} : r.sortie_lines.size();
  d["total_flight_time_s"] = r.total_s;
  d["longest_flight_time_s"] = r.longest_s;
  return d;
}

}  // namespace

void register_export(py::module_& m) {
  m.def("export", &run_export, py::arg("plan"), py::arg("outdir"),
        R"(export(plan, outdir, *, origin, **options) -> dict

Writes `plan` (a Plan, or the path of a plan.json) as mission files into `outdir`, like
`sightline export PLAN -o OUTDIR`: every flag is a keyword (origin=(lat, lon, alt),
format="qgc,kml", speed=3, hold=2, max_flight_time=3, reserve=0.2, max_waypoints=99,
home=(x, y, z), ...), with the CLI's checks and messages. A Plan is written to
outdir/plan.json first. With max_flight_time or max_waypoints a tour that does not fit is split
into sorties (mission_01.*, ..., sorties.json; docs/missions.md, "Sorties"). Returns files,
waypoints, photos, split, sorties, total_flight_time_s and longest_flight_time_s.)");
}

}  // namespace sightline::python
