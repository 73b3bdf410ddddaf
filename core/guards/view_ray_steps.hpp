#pragma once
// view_ray_span (core/guards/surface_workspace.hpp) in two steps, for callers that can often
// decide without its long first-hit ray (the up-front unreachable classification).
#include <cstdint>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/view_region.hpp"

namespace sightline {

// Clips to range and workspace only (region: candidate_view_region of the patch); sets origin,
// lo and hi as view_ray_span does. False when nothing is left.
bool view_ray_extent(const ViewRegion& region, const VisibilityKernel& kernel,
                     const FreeSpace& space, std::uint32_t patch_id, const Vec3& d, Vec3& origin,
                     double& lo, double& hi);
// view_ray_span's last step: hi becomes min(hi, first hit - clearance - eps); false when the
// span is then empty.
bool clip_view_ray_at_hit(const VisibilityKernel& kernel, const FreeSpace& space,
                          const Vec3& origin, const Vec3& d, double lo, double& hi);
// The span is non-empty after clip_view_ray_at_hit exactly when nothing is met within this
// distance of the origin.
double view_ray_reach(const VisibilityKernel& kernel, const FreeSpace& space, double lo,
                      double hi);

}  // namespace sightline
