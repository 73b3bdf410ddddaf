#include "app/plan_replay.hpp"

#include "core/error.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"

namespace sightline::app {

Plan replay_plan(const Mesh& mesh, const io::StoredPlan& stored, const std::string& plan_file) {
  if (mesh.triangle_count() != stored.triangles) {
    throw InputError(plan_file, "the mesh has " + std::to_string(mesh.triangle_count()) +
                                    " triangles, the plan was made for " +
                                    std::to_string(stored.triangles));
  }
  Plan plan;
  plan.patches = make_patches(mesh, stored.patch_size);
  if (plan.patches.count() != stored.patch_count) {
    throw InputError(plan_file, "the rebuilt mesh has " + std::to_string(plan.patches.count()) +
                                    " patches, the plan " + std::to_string(stored.patch_count));
  }
  const RayCaster caster(mesh);
  const VisibilityKernel kernel(caster, plan.patches, stored.sensor);
  const auto& patches = plan.patches.patches;
  GuardResult& g = plan.guards;
  g.total_area = plan.patches.total_area;
  plan.sensor = stored.sensor;
  plan.camera = stored.camera;
  std::vector<Frustum> views;
  if (stored.camera) {
    for (std::size_t i = 0; i < stored.guards.size(); ++i)
      views.emplace_back(Pose{stored.guards[i], stored.views[i]}, *stored.camera);
  }
  const auto seen = kernel.visible_from_each(stored.guards, nullptr, nullptr, views);
  g.guards.resize(stored.guards.size());
  g.covered.assign(patches.size(), 0);
  // Areas summed in guard order then patch order, as the planner's own bookkeeping does.
  for (std::size_t i = 0; i < g.guards.size(); ++i) {
    Guard& guard = g.guards[i];
    guard.position = stored.guards[i];
    if (stored.camera) guard.view = stored.views[i];
    guard.seen = seen[i];
    for (auto id : guard.seen) {
      guard.seen_area += patches[id].area;
      if (!g.covered[id]) {
        g.covered[id] = 1;
        guard.new_area += patches[id].area;
      }
    }
    g.covered_area += guard.new_area;
  }
  g.unreachable.assign(patches.size(), 0);
  for (const auto& [first, count] : stored.unreachable_patch_runs) {
    for (std::size_t id = first; id < first + count; ++id) g.unreachable[id] = g.covered[id] ? 0 : 1;
  }
  for (std::size_t id = 0; id < patches.size(); ++id) {
    if (g.unreachable[id]) g.unreachable_area += patches[id].area;
  }
  for (std::size_t i = 0; i < stored.unreachable_guards.size(); ++i) {
    Guard u;
    u.position = stored.unreachable_guards[i];
    if (stored.camera) u.view = stored.unreachable_views[i];
    plan.unreachable_guards.push_back(std::move(u));
  }
  plan.start = stored.start;
  plan.closed = stored.closed;
  plan.tour = stored.tour;
  plan.path = stored.path;
  plan.path_length = stored.path_length;
  return plan;
}

}  // namespace sightline::app
