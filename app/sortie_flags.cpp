#include "app/sortie_flags.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <regex>

#include "app/cli_util.hpp"
#include "app/locate_mesh.hpp"
#include "app/mission_flags.hpp"
#include "app/plan_folder.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/mesh_loader.hpp"
#include "io/mission_sorties.hpp"
#include "io/staged_folder.hpp"

namespace sightline::app {
namespace {

std::string fixed1(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// The plan's mesh, workspace and clearance as a free space for straight transit legs
// (FreeSpace::segment_free). Without its mesh (a floor plan, a moved or changed file) sorties
// fly along the planned path only; the warning says so.
struct PlanSpace {
  Mesh mesh;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<FreeSpace> space;
};

std::unique_ptr<PlanSpace> plan_space(const io::StoredPlan& plan,
                                      const std::filesystem::path& plan_file) {
  const char* fallback = "; sorties fly along the planned path only (longer transits)";
  if (plan.json.value("planar", false)) return nullptr;
  try {
    const io::LoadOptions load = io::load_options(plan);
    auto ps = std::make_unique<PlanSpace>();
    ps->mesh = io::load_mesh(locate_mesh(plan.mesh, plan_file), load).mesh;
    if (plan.triangles != 0 && ps->mesh.triangle_count() != plan.triangles) {
      std::cerr << "warning: the plan's mesh has " << ps->mesh.triangle_count()
                << " triangles, plan.json says " << plan.triangles << fallback << "\n";
      return nullptr;
    }
    const auto& ws = plan.json.at("workspace");
    Aabb box;
    box.add(Vec3(ws.at("min")[0].get<double>(), ws.at("min")[1].get<double>(),
                 ws.at("min")[2].get<double>()));
    box.add(Vec3(ws.at("max")[0].get<double>(), ws.at("max")[1].get<double>(),
                 ws.at("max")[2].get<double>()));
    const double clearance = plan.json.at("constraints").value("clearance", 0.0);
    ps->caster = std::make_unique<RayCaster>(ps->mesh);
    ps->space = std::make_unique<FreeSpace>(*ps->caster, ps->mesh, box, clearance);
    return ps;
  } catch (const Error& e) {
    std::cerr << "warning: " << e.what() << fallback << "\n";
    return nullptr;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "warning: plan.json workspace or clearance: " << e.what() << fallback << "\n";
    return nullptr;
  }
}

}  // namespace

void SortieFlags::add_to(CLI::App& sub) {
  sub.add_option(
      "--max-flight-time", max_flight_time_min,
      "Battery flight time, minutes: split the tour into sorties from home and back that "
      "each fit it less the reserve (see docs/missions.md)");
  sub.add_option("--reserve", reserve, "Fraction of --max-flight-time kept back (default 0.2)");
  sub.add_option("--max-waypoints", max_waypoints,
                 "At most this many waypoints per sortie (for example 99)");
  sub.add_option("--home", home,
                 "X,Y,Z: home (takeoff and return) in the plan frame, metres (default the origin)");
}

void SortieFlags::apply(io::MissionOptions& o) const {
  if (max_flight_time_min) {
    if (!(*max_flight_time_min > 0.0) || !std::isfinite(*max_flight_time_min)) {
      throw ParameterError("max_flight_time", "must be a positive number of minutes");
    }
    o.limits.max_flight_time_s = *max_flight_time_min * 60.0;
  }
  o.limits.reserve = reserve;
  if (max_waypoints) {
    if (*max_waypoints < 1) throw ParameterError("max_waypoints", "must be at least 1");
    o.limits.max_waypoints = *max_waypoints;
  }
  if (home) o.home_local = parse_vec3(*home, "home");
  o.limits.validate();
}

ExportOutcome export_sorties(const io::StoredPlan& plan, const std::filesystem::path& plan_file,
                             const std::filesystem::path& outdir,
                             const std::vector<io::MissionFormat>& formats,
                             const io::MissionOptions& options,
                             const std::vector<io::GeoPoint>& footprint) {
  // The free space is only needed (and the mesh only loaded) when the tour does not fit whole.
  std::unique_ptr<PlanSpace> ps;
  io::SortieMissions s =
      io::build_sortie_missions(plan, plan_file.string(), options, [&]() -> const FreeSpace* {
        ps = plan_space(plan, plan_file);
        return ps ? ps->space.get() : nullptr;
      });
  for (auto& r : s.sorties) r.mission.footprint = footprint;
  // Every file or none (io/staged_folder.hpp); the other layout's files are removed.
  io::StagedFolder stage(outdir);
  report_removed_staging(stage);
  ExportOutcome out;
  auto write = [&](const std::filesystem::path& file, const std::string& text) {
    io::write_file_atomically(stage.dir() / file.filename(), text);
    out.files.push_back(stage.target() / file.filename());
  };
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    for (const auto f : formats) {
      const std::string name = s.split ? io::sortie_file_name(k, f) : io::mission_file_name(f);
      write(outdir / name, io::mission_text(s.sorties[k].mission, f));
    }
  }
  if (s.split) {
    for (const auto f : formats) {
      if (f == io::MissionFormat::Kml) write(outdir / "mission.kml", io::sorties_to_kml(s));
      if (f == io::MissionFormat::Csv) write(outdir / "mission.csv", io::sorties_to_csv(s));
    }
  }
  write(outdir / "sorties.json", io::sorties_to_json(s));
  write(outdir / "sorties.html", io::sorties_to_html(s));
  report_removed(stage.commit(io::is_mission_file));

  out.split = s.split;
  out.total_s = s.total_s;
  out.longest_s = s.longest_s;
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    const io::SortieMission& r = s.sorties[k];
    out.waypoints += r.mission.waypoints.size();
    for (const auto& w : r.mission.waypoints) {
      out.guards += w.guard >= 0;
      out.below_home += w.rel_alt < 0.0;
    }
    out.guards_without_view += r.mission.guards_without_view;
    out.sortie_lines.push_back("sortie " + std::to_string(k + 1) + ": " +
                               std::to_string(r.guards.size()) + " photos, " +
                               std::to_string(r.waypoints.size()) + " waypoints, " +
                               fixed1(r.length_m) + " m, " + fixed1(r.flight_time_s) + " s");
  }
  std::string limit =
      s.limits.max_flight_time_s > 0.0 ? "budget " + fixed1(s.limits.budget_s()) + " s" : "";
  if (s.limits.max_waypoints > 0)
    limit += (limit.empty() ? "" : ", ") + std::to_string(s.limits.max_waypoints) + " waypoints";
  out.sortie_summary = std::to_string(s.sorties.size()) +
                       (s.split ? " sorties" : " sortie (the tour fits)") + " within " + limit +
                       ": total " + fixed1(s.total_s) + " s, longest " + fixed1(s.longest_s) + " s";
  if (s.split) {
    out.sortie_summary += "; naive cut " + std::to_string(s.naive.sorties.size()) + " sorties, " +
                          fixed1(s.naive.total_s) + " s; reference (tour + " +
                          std::to_string(s.reference.sorties - 1) + " cheapest cuts) " +
                          fixed1(s.reference.lower_s) + " s";
  }
  return out;
}

}  // namespace sightline::app
