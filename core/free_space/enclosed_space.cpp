#include "core/free_space/enclosed_space.hpp"

#include <atomic>
#include <cmath>

#include "core/geometry/winding_number.hpp"
#include "core/parallel.hpp"

namespace sightline {

std::size_t block_enclosed(const Mesh& mesh, const std::optional<Vec3>& start,
                           const VoxelGrid& reachable, VoxelGrid& blocked,
                           DeadlineLatch* deadline) {
  std::vector<std::uint8_t> open(mesh.triangle_count(), 0);
  bool any_open = false;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t o = mesh.object_ids[t];
    open[t] = !(o < mesh.object_closed.size() && mesh.object_closed[o]);
    any_open = any_open || open[t];
  }
  const Aabb& grid = reachable.box();
  const bool grid_holds_mesh = (grid.min.array() < mesh.bbox.min.array()).all() &&
                               (grid.max.array() > mesh.bbox.max.array()).all();
  // The closed objects' winding on the flooded region: exact at the start, 0 from a boundary
  // outside all of them; otherwise (the grid cuts the model) every triangle is evaluated.
  double closed_part = 0.0;
  if (start) {
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
      if (!open[t])
        closed_part += triangle_solid_angle(*start, mesh.corner(t, 0), mesh.corner(t, 1),
                                            mesh.corner(t, 2));
    closed_part = std::round(closed_part / (4.0 * kPi));
  } else if (!grid_holds_mesh) {
    std::fill(open.begin(), open.end(), 1);
    any_open = true;
  }
  if (!any_open || (deadline && deadline->expired())) return 0;
  // Pieces of at most two voxels, so that clusters near a voxel are small and far ones count
  // by their dipole.
  const WindingNumber winding(mesh, open, 2.0 * reachable.cell().maxCoeff());
  if (start && std::abs(closed_part + winding.at(*start)) > 0.5) return 0;

  // Only where |winding| can exceed 0.5 (when closed_part is 0): within the open part's box.
  // Outside it the open part lies in a half-space: a skin with gaps reads about 0 there, and any
  // surface subtends at most area / d^2 at distance d from its box.
  Aabb zone = grid;
  if (closed_part == 0.0) {
    const double reach = std::sqrt(winding.area() / (2.0 * kPi));
    zone = winding.box().grown(std::min(reach, reachable.cell().maxCoeff()));
  }
  VoxelIndex lo, hi;
  for (int i = 0; i < 3; ++i) {
    if (zone.max[i] < grid.min[i] || zone.min[i] > grid.max[i]) return 0;
    lo[i] = reachable.clamp_axis(i, zone.min[i]);
    hi[i] = reachable.clamp_axis(i, zone.max[i]);
  }
  const std::size_t ny = static_cast<std::size_t>(hi[1] - lo[1] + 1);
  const std::size_t rows = ny * static_cast<std::size_t>(hi[2] - lo[2] + 1);
  VoxelIndex start_voxel{-1, -1, -1};
  if (start) reachable.locate(*start, start_voxel);
  std::atomic<std::size_t> marked{0};
  // One row per item: rows own whole words, so plain writes to `blocked` do not race.
  parallel_for(rows, [&](std::size_t r) {
    if (deadline && deadline->expired()) return;
    VoxelIndex v{0, lo[1] + static_cast<std::int64_t>(r % ny), lo[2] + static_cast<std::int64_t>(r / ny)};
    std::size_t here = 0;
    for (v[0] = lo[0]; v[0] <= hi[0]; ++v[0]) {
      if (!reachable.test(v) || v == start_voxel) continue;
      if (std::abs(closed_part + winding.at(reachable.centre(v))) > 0.5) {
        blocked.set(v);
        ++here;
      }
    }
    if (here) marked += here;
  });
  return marked.load();
}

}  // namespace sightline
