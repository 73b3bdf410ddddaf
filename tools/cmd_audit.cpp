// `sightline audit MESH --viewpoints FILE` and `sightline audit PLAN.json`: coverage measured
// independently of the planner (core/audit/coverage_audit.hpp), for any set of viewpoints.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "app/audit_query.hpp"
#include "app/cli_util.hpp"
#include "app/locate_mesh.hpp"
#include "app/progress_printer.hpp"
#include "app/sensor_flags.hpp"
#include "app/setting.hpp"
#include "core/audit/coverage_audit.hpp"
#include "core/error.hpp"
#include "io/plan_reader.hpp"
#include "io/viewpoints_file.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/plan_views.hpp"
#include "render/png_writer.hpp"
#include "render/render_scene.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct AuditFlags {
  std::string input;  // mesh, or plan.json
  std::string viewpoints;
  std::size_t points = 100'000;
  std::uint64_t seed = 1;
  std::string fov;  // "H,V" degrees, for oriented viewpoints
  double clearance = 0.0;
  bool json_out = false;
  std::string outdir;
  MeshFlags mesh_flags;
  SensorFlags sensor;
  std::optional<std::size_t> views_per_point;  // default: the plan's, else 1
  std::optional<std::string> triangulation_angle;
  bool quiet = false;
};

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// Per triangle, the state most of its samples have (a triangle without samples is drawn as
// covered: nothing says otherwise).
std::vector<render::Rgb> audit_colours(const Mesh& mesh, const AuditResult& r) {
  std::vector<std::array<std::uint32_t, 3>> count(mesh.triangle_count(), {0, 0, 0});
  for (std::size_t i = 0; i < r.samples; ++i) ++count[r.points[i].triangle][static_cast<int>(r.state[i])];
  std::vector<render::CoverageState> states(mesh.triangle_count(), render::CoverageState::Seen);
  for (std::size_t t = 0; t < states.size(); ++t) {
    const auto& c = count[t];
    if (c[1] > c[0] && c[1] >= c[2]) states[t] = render::CoverageState::NotSeen;
    else if (c[2] > c[0] && c[2] > c[1]) states[t] = render::CoverageState::Unreachable;
  }
  return render::colours_for_coverage(states);
}

void write_audit_pictures(const Mesh& mesh, const AuditResult& r,
                          std::span<const AuditViewpoint> views, const std::string& title,
                          const fs::path& outdir) {
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "cannot create the output folder: " + ec.message());
  render::RenderScene scene;
  scene.mesh = &mesh;
  scene.triangle_colours = audit_colours(mesh, r);
  for (const auto& v : views) scene.guards.push_back(v.position);
  char line[160];
  std::snprintf(line, sizeof line, "audited coverage %.2f%% +- %.2f%%, %zu viewpoints, %zu samples",
                100 * r.coverage, 100 * r.standard_error, r.viewpoints, r.samples);
  scene.caption = {title, line};
  scene.legend = {{render::coverage_colour(render::CoverageState::Seen), "covered"},
                  {render::coverage_colour(render::CoverageState::NotSeen), "uncovered"},
                  {render::coverage_colour(render::CoverageState::Unreachable), "not coverable"}};
  render::OffscreenRenderer renderer;
  render::RenderOptions ro;
  for (const render::View v : render::PictureOptions{}.views) {
    ro.view = v;
    const render::RenderResult out = renderer.render(scene, ro);
    render::write_png(outdir / ("audit_" + render::view_file_name(v).substr(5)), out.image);
  }
}

int run_audit(const AuditFlags& f) {
  AuditOptions options;
  options.samples = f.points;
  options.seed = f.seed;
  Mesh mesh;
  std::vector<AuditViewpoint> views;
  double clearance = f.clearance;
  std::string title;
  if (f.viewpoints.empty()) {  // a plan: mesh, sensor and guards from it
    const fs::path plan_file(f.input);
    const io::StoredPlan stored = io::read_plan(plan_file);
    const io::LoadOptions load = io::load_options(stored);
    io::LoadedMesh loaded = io::load_mesh(locate_mesh(stored.mesh, plan_file), load);
    if (loaded.mesh.triangle_count() != stored.triangles)
      throw InputError(plan_file.string(), "mesh " + stored.mesh + " has " +
                                               std::to_string(loaded.mesh.triangle_count()) +
                                               " triangles, the plan says " +
                                               std::to_string(stored.triangles));
    mesh = std::move(loaded.mesh);
    options.sensor = stored.sensor;
    const json& c = stored.json.at("constraints");
    if (stored.clearance) clearance = *stored.clearance;
    if (c.contains("fov_h_deg") && c["fov_h_deg"].is_number()) options.fov_h_deg = c["fov_h_deg"].get<double>();
    if (c.contains("fov_v_deg") && c["fov_v_deg"].is_number()) options.fov_v_deg = c["fov_v_deg"].get<double>();
    views = io::plan_viewpoints(stored);
    title = stored.mesh;
    if (stored.views_per_point) {
      options.views.views = *stored.views_per_point;
      options.views.angle_lo_deg = stored.triangulation_angle_deg.first;
      options.views.angle_hi_deg = stored.triangulation_angle_deg.second;
    }
  } else {
    const io::LoadedMesh loaded = io::load_mesh(f.input, f.mesh_flags.load_options());
    for (const auto& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
    mesh = loaded.mesh;
    options.sensor = f.sensor.constraints();
    views = io::read_viewpoints(f.viewpoints);
    title = f.input;
  }
  // A viewpoint listed twice sees nothing more the second time: audited once.
  {
    std::set<std::array<double, 6>> seen;
    std::vector<AuditViewpoint> unique;
    for (const auto& v : views) {
      if (!seen.insert({v.position.x(), v.position.y(), v.position.z(), v.oriented ? 1.0 : 0.0,
                        v.oriented ? v.yaw_deg : 0.0, v.oriented ? v.pitch_deg : 0.0})
               .second)
        continue;
      unique.push_back(v);
    }
    if (unique.size() < views.size()) {
      std::cerr << "warning: " << views.size() - unique.size()
                << " duplicate viewpoints (same position and view) audited once\n";
      views = std::move(unique);
    }
  }
  if (!f.fov.empty()) {
    const auto v = parse_numbers(f.fov, 2, "fov");
    options.fov_h_deg = v[0], options.fov_v_deg = v[1];
  }
  if (f.views_per_point) options.views.views = *f.views_per_point;
  if (f.triangulation_angle) {
    const auto a = parse_numbers(*f.triangulation_angle, 2, "triangulation_angle");
    options.views.angle_lo_deg = a[0], options.views.angle_hi_deg = a[1];
  }
  options.validate();
  std::string warning;
  // Minutes for large viewpoint sets: how many samples each stage has tested so far.
  ProgressPrinter printer(ProgressPrinter::mode_for(f.quiet));
  AuditProgressCallback progress;
  if (printer.mode() != ProgressPrinter::Mode::Off) {
    const std::size_t count = views.size();
    progress = [&printer, count, stage = std::string()](const AuditProgress& p) mutable {
      if (p.stage != stage) printer.stage(stage = p.stage);
      char what[128];
      std::snprintf(what, sizeof what, "%s: %zu of %zu samples (%zu viewpoints)", p.stage, p.done,
                    p.total, count);
      printer.update(what);
    };
  }
  const AuditResult r = audit_viewpoints(mesh, views, options, clearance, warning, progress);
  printer.finish();
  if (!warning.empty()) std::cerr << "warning: " << warning << "\n";

  if (f.json_out) {
    json j;
    j["coverage"] = r.coverage;
    j["coverable"] = r.coverable;
    j["standard_error"] = r.standard_error;
    j["coverable_standard_error"] = r.coverable_standard_error;
    j["coverable_estimated"] = r.coverable_estimated;
    j["samples"] = r.samples;
    j["viewpoints"] = r.viewpoints;
    j["viewpoints_inside_solid"] = r.viewpoints_inside_solid;
    j["surface_area"] = mesh.surface_area;
    j["covered_area"] = r.coverage * mesh.surface_area;
    j["rays"] = r.rays;
    j["seed"] = options.seed;
    json objects = json::array();
    for (const auto& o : r.objects)
      objects.push_back({{"name", o.name}, {"area", o.area}, {"samples", o.samples},
                         {"coverage", o.coverage}, {"coverable", o.coverable}});
    j["objects"] = std::move(objects);
    json gaps = json::array();
    for (const auto& g : r.gaps) {
      gaps.push_back({{"centroid", vec(g.centroid)}, {"area", g.area}, {"samples", g.samples},
                      {"not_coverable", g.not_coverable},
                      {"nearest_viewpoint", g.nearest_viewpoint == SIZE_MAX ? json(nullptr) : json(g.nearest_viewpoint)},
                      {"nearest_distance", std::isfinite(g.nearest_distance) ? json(g.nearest_distance) : json(nullptr)}});
    }
    j["gaps"] = std::move(gaps);
    if (r.views_counted) {
      j["views_per_point"] = options.views.views;
      j["triangulation_angle_deg"] =
          json::array({options.views.angle_lo_deg, options.views.angle_hi_deg});
      j["views_coverage"] = r.views_coverage;
      j["views_standard_error"] = r.views_standard_error;
      j["views_histogram"] = r.views_histogram;
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("coverage:   %.4f +- %.4f (binomial standard error, %zu samples)\n", r.coverage,
                r.standard_error, r.samples);
    std::printf("coverable:  %.4f +- %.4f%s\n", r.coverable, r.coverable_standard_error,
                r.coverable_estimated ? "" : " (not estimated)");
    std::printf("viewpoints: %zu (%zu inside a solid, seeing nothing)\n", r.viewpoints,
                r.viewpoints_inside_solid);
    if (r.views_counted) {
      std::printf("%zu views, pair %g-%g deg: %.4f +- %.4f\n", options.views.views,
                  options.views.angle_lo_deg, options.views.angle_hi_deg, r.views_coverage,
                  r.views_standard_error);
      std::printf("views per point (area fraction):");
      for (std::size_t b = 0; b < r.views_histogram.size(); ++b)
        std::printf(" %s%zu: %.4f", b + 1 == r.views_histogram.size() ? ">=" : "", b,
                    r.views_histogram[b]);
      std::printf("\n");
    }
    std::printf("\n%-32s %12s %9s %9s\n", "object", "area m^2", "covered", "coverable");
    for (const auto& o : r.objects)
      std::printf("%-32.32s %12.4g %8.2f%% %8.2f%%\n", o.name.c_str(), o.area, 100 * o.coverage,
                  100 * o.coverable);
    if (!r.gaps.empty()) {
      std::printf("\n%-4s %-36s %12s %8s %s\n", "gap", "centroid", "area m^2", "not cov.",
                  "nearest viewpoint");
      for (std::size_t i = 0; i < r.gaps.size(); ++i) {
        const auto& g = r.gaps[i];
        char c[64];
        std::snprintf(c, sizeof c, "%.3f,%.3f,%.3f", g.centroid.x(), g.centroid.y(), g.centroid.z());
        std::printf("%-4zu %-36s %12.4g %7.0f%% ", i + 1, c, g.area, 100 * g.not_coverable);
        if (g.nearest_viewpoint == SIZE_MAX) std::printf("-\n");
        else std::printf("#%zu at %.3f m\n", g.nearest_viewpoint, g.nearest_distance);
      }
    }
  }
  if (!f.outdir.empty()) write_audit_pictures(mesh, r, views, title, f.outdir);
  return kExitOk;
}

}  // namespace

void register_audit(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<AuditFlags>();
  CLI::App* sub = app.add_subcommand(
      "audit", "Measure coverage of any viewpoints independently of the planner");
  sub->add_option("input", f->input, "Mesh file (with --viewpoints), or a plan.json")->required();
  sub->add_option("--viewpoints", f->viewpoints,
                  "CSV x,y,z[,yaw_deg,pitch_deg] (header allowed) or a plan.json");
  check_option(sub->add_option("--points", f->points, "Surface samples (default 100000)"), "points",
               true, between(1, 1e8));
  check_option(sub->add_option("--seed", f->seed, "Sampling seed"), "seed", true, at_least(0));
  sub->add_option("--fov", f->fov, "Camera frustum H,V full angles in degrees for viewpoints "
                                   "with yaw/pitch (default 84,62, or the plan's)");
  check_option(sub->add_option("--clearance", f->clearance,
                               "Distance viewpoints keep from surfaces, for coverability (metres)"),
               "clearance", false, at_least(0.0));
  check_option(sub->add_option("--views-per-point", f->views_per_point,
                               "Count the viewpoints seeing each sample: K >= 2 reports the area "
                               "seen by K with a pair within --triangulation-angle (default: the "
                               "plan's, else 1)"),
               "views_per_point", true, between(1, 1e6));
  sub->add_option("--triangulation-angle", f->triangulation_angle,
                  "LO,HI degrees of the pair's angle at the point (default: the plan's, else "
                  "10,45)");
  sub->add_flag("--json", f->json_out, "Print JSON");
  sub->add_flag("--quiet", f->quiet, "No progress lines on stderr");
  sub->add_option("-o,--output", f->outdir, "Write audit_<view>.png pictures into this folder");
  f->sensor.add_to(*sub);
  f->mesh_flags.add_to(*sub);
  sub->callback([&runner, f] { runner = [f] { return run_audit(*f); }; });
}

}  // namespace sightline::cli
