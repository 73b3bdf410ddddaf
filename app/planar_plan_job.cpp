#include "app/planar_plan_job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/plan_folder.hpp"
#include "app/planar_views.hpp"
#include "core/elapsed.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/path_export.hpp"
#include "io/plan_json.hpp"
#include "io/planar_file.hpp"
#include "io/staged_folder.hpp"
#include "render/render_error.hpp"

namespace sightline::app {
namespace {

// Polygons in metres: the file's coordinates times --scale / --units.
std::vector<PlanarPolygon> load_polygons(const PlanJob& job) {
  std::vector<PlanarPolygon> polys = io::load_planar_polygons(job.mesh);
  const double s = job.load.scale.value_or(1.0);
  if (s != 1.0) {
    for (auto& p : polys) {
      for (auto& v : p.outer) v *= s;
      for (auto& h : p.holes)
        for (auto& v : h) v *= s;
    }
  }
  return polys;
}

}  // namespace

PlanarPlanOptions planar_plan_options(const PlanJob& job) {
  const PlanOptions& o = job.options;
  if (o.selector.method == GuardMethod::Greedy) {
    throw ParameterError("guards", "planar files use the randomized method only");
  }
  if (o.guards.sampling == CandidateSampling::Rejection) {
    throw ParameterError("sampling", "planar files draw candidates by ray shooting only");
  }
  if (o.free_space.workspace) {
    throw ParameterError("workspace",
                         "not used for planar files (the floor plan bounds the "
                         "free region; see {exterior} and {margin})");
  }
  PlanarPlanOptions p;
  p.sensor = o.sensor;
  p.guards.coverage_target = o.guards.coverage_target;
  p.guards.candidates = o.guards.candidates;
  p.guards.draws_per_candidate = o.guards.draws_per_candidate;
  p.guards.max_guards = o.guards.max_guards;
  p.improve.prune = o.improve.prune;
  p.seed = o.seed;
  p.stop = o.stop;
  p.guards.clearance = std::max(0.0, o.free_space.clearance);  // < 0 (automatic) is 0 in 2D
  p.guards.sector = job.sector;
  p.pieces.piece_length = o.patches.patch_size;
  if (o.route.start) p.route.start = Vec2(o.route.start->x(), o.route.start->y());
  p.route.closed = o.route.closed;
  p.route.connect = o.route.connect;
  p.route.tour_time_limit_s = o.route.tour_time_limit_s;
  p.threads = o.threads;
  p.validate();
  return p;
}

std::string planar_effective_config(const PlanJob& job, const PlanarPlan& plan,
                                    const io::PlanarPlanSource& source) {
  // The settings as given, with what the plan resolved (as the mesh job's config.toml).
  const PlanOptions& o = job.options;
  PlanFlags used = job.settings;
  used.sensor.max_range =
      std::isfinite(o.sensor.max_range) ? std::optional(o.sensor.max_range) : std::nullopt;
  used.sensor.patch_size = plan.pieces.piece_length;
  used.clearance = std::max(0.0, o.free_space.clearance);
  used.mesh_flags.scale = job.load.scale.value_or(1.0);
  used.start = numbers_text({plan.start.x(), plan.start.y(), 0.0});
  used.exterior = source.exterior;
  used.margin = source.exterior ? std::optional(source.margin) : std::nullopt;
  used.max_guards = o.guards.max_guards != GuardOptions{}.max_guards
                        ? std::optional(o.guards.max_guards)
                        : std::nullopt;
  used.time_limit =
      std::isfinite(o.stop.time_limit_s) ? std::optional(o.stop.time_limit_s) : std::nullopt;
  used.camera.fov.reset();
  used.camera.yaw = "free";
  if (job.sector) {
    used.camera.fov = numbers_text({job.sector->fov_deg});
    if (job.sector->fixed_heading_deg) {
      used.camera.yaw = "fixed:" + numbers_text({*job.sector->fixed_heading_deg});
    }
  }
  used.no_prune = !o.improve.prune;
  used.no_render = !job.render;
  return "# Effective configuration of this plan; `sightline plan FILE --config THIS` repeats "
         "it.\n" +
         recorded_settings(used, io::InputKind::FloorPlan);
}

PlanarJobResult plan_planar_job(const PlanJob& job, const PlanarGuardProgressCallback& progress) {
  job.options.validate();
  if (job.load.up && !(*job.load.up == UpAxis{})) {
    throw ParameterError("up",
                         "a floor plan (GeoJSON, WKT) lies in the xy-plane with z up; "
                         "{up} applies to meshes");
  }
  PlanarJobResult r;
  r.options = planar_plan_options(job);
  r.source.path = job.mesh;
  r.source.scale = job.load.scale.value_or(1.0);
  r.source.exterior = job.exterior;
  auto t = std::chrono::steady_clock::now();
  const std::vector<PlanarPolygon> polys = load_polygons(job);
  PlanarWorkspace ws = [&] {
    try {
      if (!job.exterior) return PlanarWorkspace::interior(polys);
      const double margin = job.options.free_space.margin;
      r.source.margin = margin >= 0 ? margin : PlanarWorkspace::default_margin(polys);
      return PlanarWorkspace::exterior(polys, r.source.margin);
    } catch (const GeometryError& e) {
      throw InputError(job.mesh, e.what());
    }
  }();
  r.source.load_ms = elapsed_ms(t);
  t = std::chrono::steady_clock::now();
  r.scene = std::make_unique<const PlanarScene>(std::move(ws));
  r.source.grid_ms = elapsed_ms(t);
  r.plan = plan_planar_inspection(*r.scene, r.options, progress);
  r.lifted = io::lift_planar_plan(r.scene->workspace(), r.plan, r.source);
  r.json = io::planar_plan_to_json(r.scene->workspace(), r.plan, r.lifted, job.options, r.source);
  return r;
}

void write_planar_folder(const PlanJob& job, const PlanarJobResult& r,
                         const std::filesystem::path& outdir, bool render) {
  // All or nothing, as a mesh plan's folder (app/plan_folder.hpp).
  io::StagedFolder stage(outdir);
  report_removed_staging(stage);
  const std::filesystem::path& d = stage.dir();
  io::write_file_atomically(d / "guards.csv", io::planar_guards_csv(r.plan, r.lifted));
  io::write_file_atomically(d / "path.csv", io::planar_path_csv(r.plan, r.lifted));
  io::write_file_atomically(d / "path.ply", io::path_to_ply(r.lifted));
  io::write_file_atomically(d / "path.gltf", io::path_to_gltf(r.lifted));
  PlanJob recorded = job;
  recorded.render = render;  // config.toml's no_render
  io::write_file_atomically(d / "config.toml", planar_effective_config(recorded, r.plan, r.source));
  if (render) {
    try {
      write_planar_views(
          d, *r.scene, r.plan, r.lifted,
          {job.mesh, job.exterior, r.options.sensor.max_incidence_deg, r.options.sensor.max_range});
    } catch (const render::RenderError& e) {
      // The plan stands without its pictures (e.g. no OpenGL on this machine).
      std::fprintf(stderr, "warning: %s: no pictures: %s\n", outdir.string().c_str(), e.what());
    }
  }
  io::write_file_atomically(d / "plan.json", io::json_text(r.json));
  report_removed(stage.commit(io::is_plan_folder_file, "plan.json"));
}

PlanJobOutcome run_planar_plan_job(const PlanJob& job) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanarGuardProgressCallback progress;
  if (job.show_progress) {
    progress = [](const PlanarGuardProgress& p) {
      std::fprintf(stderr, "\rguards %zu  coverage %.1f%% of reachable  %.2f s   ", p.guards,
                   p.reachable > 0 ? 100.0 * p.covered / p.reachable : 0.0, p.elapsed_s);
    };
  }
  const PlanarJobResult r = plan_planar_job(job, progress);
  if (job.show_progress) std::fprintf(stderr, "\n");
  write_planar_folder(job, r, job.outdir, job.render);
  const PlanarPlan& plan = r.plan;

  PlanJobOutcome out;
  out.status = to_string(plan.guards.status);
  out.triangles = 0;
  out.surface_area = plan.pieces.total_length;
  out.coverage = plan.guards.fraction();
  out.coverage_of_reachable = plan.guards.fraction_of_reachable();
  out.guards = plan.guards.guards.size();
  out.unreachable_guards = plan.unreachable_guards.size();
  out.path_length = plan.path_length;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sightline::app
