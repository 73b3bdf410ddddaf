#include "tools/audit_query.hpp"

#include <algorithm>
#include <cmath>

#include "core/free_space/facing.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/planner.hpp"

namespace sightline::cli {

AuditResult audit_viewpoints(const Mesh& mesh, std::span<const AuditViewpoint> views,
                             const AuditOptions& options, double clearance, std::string& warning) {
  const RayCaster caster(mesh);
  const Aabb box = mesh.bbox.grown(default_margin(mesh, options.sensor));
  ReachableOptions ro;
  ro.fallback_voxel_size = default_clearance(default_patch_size(mesh, options.sensor.max_range));
  if (std::isfinite(options.sensor.max_range))
    ro.region = mesh.bbox.grown(1.05 * options.sensor.max_range + 2.0 * clearance);
  const ReachableSpace reachable(mesh, box, clearance, ro);
  warning = reachable.warning();
  const FreeSpace space(caster, mesh, box, clearance, &reachable);
  if (!options.sensor.two_sided) {
    // As the planner does: objects wound away from the reachable space are audited turned
    // round (core/free_space/facing.hpp), probed at one patch per triangle.
    PatchSet probes = make_patches(mesh, std::max(mesh.bbox.diagonal(), 1e-9));
    const FacingVotes facing = facing_votes(mesh, caster, probes, reachable);
    if (facing.any_away()) {
      Mesh turned = mesh;
      flip_objects(facing.away, turned, probes);
      warning += (warning.empty() ? "" : "; ") + describe_flips(mesh, facing);
      return audit_coverage(turned, caster, space, views, options);
    }
  }
  return audit_coverage(mesh, caster, space, views, options);
}

}  // namespace sightline::cli
