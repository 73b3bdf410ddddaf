#pragma once
// Free-space validity (OMPL's "state validity checker"): where the robot may be and which
// straight moves it may make. With a ReachableSpace (what the planner uses) a point is free
// when it lies in a reachable voxel (inside the workspace and connected to the start, whatever
// the mesh's closedness) and is itself at least `clearance` from every triangle (exact: an
// Embree point query). Without one (the legacy
// rule, kept for unit tests of the roadmap) it is free when inside the workspace, outside every
// closed solid and at least `clearance` from the surface.
#include <cstddef>
#include <vector>

#include "core/geometry/mesh.hpp"

#include "core/free_space/reachable_space.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/math.hpp"

namespace sightline {

class FreeSpace {
 public:
  // Space inside a closed object of `mesh` is not free: it is detected by the first surface met
  // along a few rays being a closed object's triangle seen from behind. The caster (built on
  // the same mesh) must outlive this object. Throws ParameterError("clearance") for a
  // negative or non-finite clearance and ParameterError("workspace") for an empty box.
  // `reachable`, when given, must outlive this object and be built with the same workspace
  // and clearance (ParameterError("clearance") otherwise).
  FreeSpace(const RayCaster& caster, const Mesh& mesh, const Aabb& workspace, double clearance,
            const ReachableSpace* reachable = nullptr);

  bool in_workspace(const Vec3& p) const { return workspace_.contains(p); }
  // Inside a closed solid (always false for open meshes).
  bool inside_solid(const Vec3& p) const;
  bool is_free(const Vec3& p) const;

  // The straight move a -> b stays in the workspace, crosses no surface and keeps `clearance`
  // everywhere along it. Exact up to `tolerance` (default: the caster's epsilon): the distance
  // field is 1-Lipschitz, so a sub-segment is proven clear once the distance at its midpoint
  // exceeds clearance + half its length; otherwise it is bisected. Endpoints must be free.
  bool segment_free(const Vec3& a, const Vec3& b) const;

  const Aabb& workspace() const { return workspace_; }
  double clearance() const { return clearance_; }
  const RayCaster& caster() const { return caster_; }
  // The reachable voxels, or nullptr (legacy rule).
  const ReachableSpace* reachable() const { return reachable_; }

 private:
  // da, db: distances of a and b to the surface, or infinity when beyond `reach` (the
  // clearance plus the whole segment's length, the most any test below compares them with).
  bool segment_clear(const Vec3& a, const Vec3& b, double da, double db, double reach,
                     int depth) const;

  const RayCaster& caster_;
  const ReachableSpace* reachable_ = nullptr;
  Aabb workspace_;
  double clearance_;
  std::vector<std::uint8_t> closed_triangle_;  // per triangle: belongs to a closed object
};

}  // namespace sightline
