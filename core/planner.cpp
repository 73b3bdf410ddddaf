#include "core/planner.hpp"

#include <chrono>

#include "core/error.hpp"
#include "core/free_space.hpp"
#include "core/parallel.hpp"
#include "core/ray_caster.hpp"
#include "core/visibility.hpp"

namespace sightline {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

void PlanOptions::validate() const {
  sensor.validate();
  guards.validate();
  if (std::isnan(patch_size) || patch_size < 0.0 || !std::isfinite(patch_size)) {
    throw ParameterError("--patch-size", "must be a positive number of metres");
  }
  if (std::isnan(margin) || !std::isfinite(margin)) {
    throw ParameterError("--margin", "must be a finite number of metres");
  }
  if (!std::isfinite(clearance) || clearance < 0.0) {
    throw ParameterError("--clearance", "must be a finite number >= 0");
  }
  if (workspace) {
    if (!workspace->min.allFinite() || !workspace->max.allFinite() || workspace->empty() ||
        !(workspace->extent().minCoeff() > 0.0)) {
      throw ParameterError("--workspace", "needs xmin < xmax, ymin < ymax, zmin < zmax, finite");
    }
  }
  if (greedy_pool == 0) throw ParameterError("--pool", "must be at least 1");
}

double default_margin(const Mesh& mesh, const SensorConstraints& sensor) {
  return std::min(0.2 * mesh.bbox.diagonal(), sensor.max_range);
}

Plan plan_inspection(const Mesh& mesh, const PlanOptions& options,
                     const GuardProgressCallback& progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ThreadLimit limit(options.threads);
  Plan plan;

  auto t = std::chrono::steady_clock::now();
  RayCaster caster(mesh);
  plan.timings.bvh_ms = ms_since(t);

  t = std::chrono::steady_clock::now();
  const double size =
      options.patch_size > 0 ? options.patch_size : default_patch_size(mesh, options.sensor.max_range);
  plan.patches = make_patches(mesh, size);
  plan.timings.patches_ms = ms_since(t);

  plan.margin = options.margin >= 0 ? options.margin : default_margin(mesh, options.sensor);
  plan.workspace = options.workspace ? *options.workspace : mesh.bbox.grown(plan.margin);
  const FreeSpace space(caster, mesh, plan.workspace, options.clearance);
  const VisibilityKernel kernel(caster, plan.patches, options.sensor);

  t = std::chrono::steady_clock::now();
  if (options.method == GuardMethod::Greedy) {
    GreedyOptions g;
    g.coverage_target = options.guards.coverage_target;
    g.pool_size = options.greedy_pool;
    g.max_guards = options.guards.max_guards;
    g.time_limit_s = options.guards.time_limit_s;
    g.prune = options.guards.prune;
    plan.guards = select_guards_greedy(kernel, space, g);
  } else {
    plan.guards = select_guards(kernel, space, options.guards, progress);
  }
  plan.timings.guards_ms = ms_since(t);
  plan.timings.total_ms = ms_since(t0);
  return plan;
}

}  // namespace sightline
