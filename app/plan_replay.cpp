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
  plan.sensor = stored.sensor;
  plan.camera = stored.camera;
  std::vector<Frustum> views;
  if (stored.camera) {
    for (std::size_t i = 0; i < stored.guards.size(); ++i)
      views.emplace_back(Pose{stored.guards[i], stored.views[i]}, *stored.camera);
  }
  const auto seen = kernel.visible_from_each(stored.guards, nullptr, nullptr, views);
  g.guards.resize(stored.guards.size());
  for (std::size_t i = 0; i < g.guards.size(); ++i) {
    Guard& guard = g.guards[i];
    guard.position = stored.guards[i];
    if (stored.camera) guard.view = stored.views[i];
    guard.seen = seen[i];
  }
  g.unreachable.assign(patches.size(), 0);
  for (const auto& [first, count] : stored.unreachable_patch_runs) {
    for (std::size_t id = first; id < first + count; ++id) g.unreachable[id] = 1;
  }
  // The planner's own tally (guard order, then patch order): the same sums to the last bit; a
  // stored unreachable mark that some guard sees is cleared.
  g.tally(
      patches.size(), [&](std::uint32_t id) { return patches[id].area; }, plan.patches.total_area);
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
