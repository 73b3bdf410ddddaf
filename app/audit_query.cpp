#include "app/audit_query.hpp"

#include <algorithm>

#include "core/free_space/prepare.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/planner.hpp"

namespace sightline::app {

AuditResult audit_viewpoints(const Mesh& mesh, std::span<const AuditViewpoint> views,
                             const AuditOptions& options, double clearance, std::string& warning,
                             const AuditProgressCallback& progress) {
  const RayCaster caster(mesh);
  const Aabb box = mesh.bbox.grown(default_margin(mesh, options.sensor));
  const ReachableSpace reachable(
      mesh, box, clearance,
      reachable_options(mesh, options.sensor, clearance,
                        default_patch_size(mesh, options.sensor.max_range)));
  warning = reachable.warning();
  const FreeSpace space(caster, mesh, box, clearance, &reachable);
  if (!options.sensor.two_sided) {
    // Objects wound away from the reachable space are audited turned round, as the planner
    // plans them, probed at one patch per triangle.
    PatchSet probes = make_patches(mesh, std::max(mesh.bbox.diagonal(), 1e-9));
    std::string flipped;
    if (const auto turned = face_reachable_space(mesh, caster, probes, reachable, flipped)) {
      warning += (warning.empty() ? "" : "; ") + flipped;
      return audit_coverage(*turned, caster, space, views, options, progress);
    }
  }
  return audit_coverage(mesh, caster, space, views, options, progress);
}

}  // namespace sightline::app
