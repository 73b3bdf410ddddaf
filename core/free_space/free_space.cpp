#include "core/free_space/free_space.hpp"

#include "core/error.hpp"

namespace sightline {

FreeSpace::FreeSpace(const RayCaster& caster, const Mesh& mesh, const Aabb& workspace,
                     double clearance, const ReachableSpace* reachable)
    : caster_(caster), reachable_(reachable), workspace_(workspace), clearance_(clearance) {
  closed_triangle_.resize(mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t o = mesh.object_ids[t];
    closed_triangle_[t] = o < mesh.object_closed.size() && mesh.object_closed[o];
  }
  if (!std::isfinite(clearance) || clearance < 0.0) {
    throw ParameterError("clearance", "must be a finite number >= 0");
  }
  if (workspace.empty() || !workspace.min.allFinite() || !workspace.max.allFinite()) {
    throw ParameterError("workspace", "the box is empty or not finite");
  }
  if (reachable && (reachable->clearance() != clearance ||
                    reachable->workspace().min != workspace.min ||
                    reachable->workspace().max != workspace.max)) {
    throw ParameterError("clearance",
                         "the reachable space was built for another clearance "
                         "or workspace");
  }
}

bool FreeSpace::inside_solid(const Vec3& p) const {
  // Outward-facing closed mesh: the first surface met from inside is seen from behind. Three
  // skewed directions vote, so a ray grazing an edge cannot flip the answer on its own.
  static const Vec3 dirs[3] = {Vec3(0.5773, 0.5774, 0.5775).normalized(),
                               Vec3(-0.6, 0.48, -0.64).normalized(),
                               Vec3(0.31, -0.9, 0.3).normalized()};
  int inside = 0;
  for (const Vec3& d : dirs) {
    const Hit h = caster_.first_hit({p, d, 0.0, kInf});
    if (h.hit() && h.back_face && closed_triangle_[h.triangle]) ++inside;
  }
  return inside >= 2;
}

bool FreeSpace::is_free(const Vec3& p) const {
  if (!p.allFinite() || !in_workspace(p)) return false;
  // A reachable voxel is clear by construction (its box grown by the clearance meets no
  // triangle) and connected to the start, which also rules out every enclosed cavity.
  // Exact clearance on top: a point of a reachable leaf voxel may lie closer to the surface than
  // its voxel's centre.
  if (reachable_) {
    if (!reachable_->contains(p)) return false;
    // Every point of a homogeneous tile or block (and of the workspace beyond the grid, further
    // than the range from every surface) is clear; only leaf voxels need the query.
    VoxelIndex v;
    const SparseFreeGrid& grid = reachable_->grid();
    if (clearance_ <= 0.0 || !grid.locate(p, v) || grid.unit_at(v).kind != GridUnit::Voxel)
      return true;
    return caster_.distance_to_surface(p, clearance_) >= clearance_;
  }
  if (clearance_ > 0.0 && caster_.distance_to_surface(p, clearance_) < clearance_) return false;
  return !inside_solid(p);
}

bool FreeSpace::segment_free(const Vec3& a, const Vec3& b) const {
  // The workspace is convex, so both ends inside keeps the whole segment inside.
  if (!in_workspace(a) || !in_workspace(b)) return false;
  if (caster_.occluded(a, b)) return false;
  if (clearance_ <= 0.0) return true;
  // Distances are only compared with the clearance plus at most the segment's length, so the
  // point queries search no farther (beyond it they answer infinity, which decides the same
  // way as the true distance would).
  const double reach = clearance_ + (b - a).norm();
  const double da = caster_.distance_to_surface(a, reach);
  const double db = caster_.distance_to_surface(b, reach);
  if (da < clearance_ || db < clearance_) return false;
  return segment_clear(a, b, da, db, reach, 0);
}

bool FreeSpace::segment_clear(const Vec3& a, const Vec3& b, double da, double db, double reach,
                              int depth) const {
  const double half = 0.5 * (b - a).norm();
  // Every point of [a, b] is within `half` of an end... and of the midpoint: use both bounds.
  if (std::min(da, db) - 2.0 * half >= clearance_) return true;
  const Vec3 m = 0.5 * (a + b);
  const double dm = caster_.distance_to_surface(m, reach);
  if (dm < clearance_) return false;
  if (dm - half >= clearance_) return true;
  // Below the tolerance the dip between sampled points is at most `half`.
  if (half <= caster_.surface_epsilon() || depth > 40) return dm - half >= clearance_ - half;
  return segment_clear(a, m, da, dm, reach, depth + 1) &&
         segment_clear(m, b, dm, db, reach, depth + 1);
}

}  // namespace sightline
