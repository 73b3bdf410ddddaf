#include "core/free_space/enclosed_space.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "core/geometry/winding_number.hpp"
#include "core/parallel.hpp"

namespace sightline {

std::size_t block_enclosed(const Mesh& mesh, const std::optional<Vec3>& start, SparseFreeGrid& grid,
                           StopLatch* deadline) {
  std::vector<std::uint8_t> open(mesh.triangle_count(), 0);
  bool any_open = false;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t o = mesh.object_ids[t];
    open[t] = !(o < mesh.object_closed.size() && mesh.object_closed[o]);
    any_open = any_open || open[t];
  }
  const Aabb& box = grid.box();
  const bool grid_holds_mesh = (box.min.array() < mesh.bbox.min.array()).all() &&
                               (box.max.array() > mesh.bbox.max.array()).all();
  // The scale the rule is read at: a voxel, but no finer than the free distance (the old dense
  // grid's voxels), so that finer voxels do not multiply the winding pieces.
  const double scale = std::max(grid.cell().maxCoeff(), grid.free_distance());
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
  const WindingNumber winding(mesh, open, 2.0 * scale);
  if (start && std::abs(closed_part + winding.at(*start)) > 0.5) return 0;

  // Only where |winding| can exceed 0.5 (when closed_part is 0): within the open part's box.
  // Outside it the open part lies in a half-space: a skin with gaps reads about 0 there, and any
  // surface subtends at most area / d^2 at distance d from its box.
  Aabb zone = box;
  if (closed_part == 0.0) {
    const double reach = std::sqrt(winding.area() / (2.0 * kPi));
    zone = winding.box().grown(std::min(reach, scale));
  }
  // Read per homogeneous unit, and per connected part of a leaf's reached voxels: the voxels of
  // one part are joined by segments between free centres that cross no surface, so the winding
  // number changes continuously across the part. It is read at the part's first and last voxel;
  // when the two disagree or either is near the threshold, voxel by voxel (below). Cost: a few
  // readings per leaf, not one per few voxels.
  struct Point {
    GridUnit unit;
    std::array<std::uint64_t, 8> mask;
    bool leaf;
    Vec3 at, at_last;
  };
  std::vector<Point> points;
  grid.for_each_reached(8, [&](const GridUnit& u, const std::uint64_t* mask) {
    if (!mask) {
      const Aabb b = grid.unit_box(u);
      const Vec3 c = 0.5 * (b.min + b.max);
      if (zone.contains(c)) points.push_back({u, {}, false, c, c});
      return;
    }
    const VoxelIndex base{u.lo[0] - u.lo[0] % SparseFreeGrid::kTile,
                          u.lo[1] - u.lo[1] % SparseFreeGrid::kTile,
                          u.lo[2] - u.lo[2] % SparseFreeGrid::kTile};
    const std::uint64_t leaf = u.index / 512;
    auto voxel = [&](int z, int b) {
      return VoxelIndex{base[0] + b % 8, base[1] + b / 8, base[2] + z};
    };
    std::array<std::uint64_t, 8> rest;
    std::copy(mask, mask + 8, rest.begin());
    for (int z0 = 0; z0 < 8; ++z0) {
      while (rest[static_cast<std::size_t>(z0)]) {
        const int b0 = std::countr_zero(rest[static_cast<std::size_t>(z0)]);
        std::array<std::uint64_t, 8> part{};
        part[static_cast<std::size_t>(z0)] = std::uint64_t{1} << b0;
        dilate_in_leaf(part, rest);
        int z1 = 7;
        while (!part[static_cast<std::size_t>(z1)]) --z1;
        const int b1 = 63 - std::countl_zero(part[static_cast<std::size_t>(z1)]);
        for (std::size_t z = 0; z < 8; ++z) rest[z] &= ~part[z];
        Point p{u, part, true, grid.centre(voxel(z0, b0)), grid.centre(voxel(z1, b1))};
        p.unit.lo = voxel(z0, b0);
        p.unit.hi = {p.unit.lo[0] + 1, p.unit.lo[1] + 1, p.unit.lo[2] + 1};
        p.unit.index = leaf * 512 + static_cast<std::uint64_t>(z0 * 64 + b0);
        if (zone.contains(p.at) || zone.contains(p.at_last)) points.push_back(p);
      }
    }
  });
  VoxelIndex start_voxel{-1, -1, -1};
  if (start) grid.locate(*start, start_voxel);
  std::vector<std::uint8_t> enclosed(points.size(), 0);
  // A leaf group whose reading is near the threshold is read voxel by voxel (the winding
  // changes fastest near gaps, where the decision matters); `mask` then keeps only the voxels
  // that read above it.
  constexpr double kNearThreshold = 0.2;
  parallel_for(
      points.size(),
      [&](std::size_t i) {
        if (deadline && deadline->expired()) return;
        Point& p = points[i];
        const double w = std::abs(closed_part + winding.at(p.at));
        const double w_last = p.at_last == p.at ? w : std::abs(closed_part + winding.at(p.at_last));
        if (std::abs(w - 0.5) >= kNearThreshold && std::abs(w_last - 0.5) >= kNearThreshold &&
            (w > 0.5) == (w_last > 0.5)) {
          enclosed[i] = w > 0.5;
          return;
        }
        if (!p.leaf) {
          // A homogeneous unit is blocked whole when any of its voxel centres (every one of a
          // tile, every 8th of a block) reads above the threshold: it seals a little more, never
          // less.
          const std::int64_t step = p.unit.kind == GridUnit::Tile ? 1 : 8;
          VoxelIndex v;
          for (v[2] = p.unit.lo[2]; v[2] < p.unit.hi[2] && !enclosed[i]; v[2] += step)
            for (v[1] = p.unit.lo[1]; v[1] < p.unit.hi[1] && !enclosed[i]; v[1] += step)
              for (v[0] = p.unit.lo[0]; v[0] < p.unit.hi[0] && !enclosed[i]; v[0] += step)
                enclosed[i] = std::abs(closed_part + winding.at(grid.centre(v))) > 0.5;
          return;
        }
        const VoxelIndex base{p.unit.lo[0] - p.unit.lo[0] % SparseFreeGrid::kTile,
                              p.unit.lo[1] - p.unit.lo[1] % SparseFreeGrid::kTile,
                              p.unit.lo[2] - p.unit.lo[2] % SparseFreeGrid::kTile};
        for (std::size_t z = 0; z < 8; ++z) {
          for (std::uint64_t bits = p.mask[z]; bits; bits &= bits - 1) {
            const int b = std::countr_zero(bits);
            const VoxelIndex v{base[0] + b % 8, base[1] + b / 8,
                               base[2] + static_cast<std::int64_t>(z)};
            if (std::abs(closed_part + winding.at(grid.centre(v))) <= 0.5)
              p.mask[z] &= ~(std::uint64_t{1} << b);
          }
          enclosed[i] = enclosed[i] || p.mask[z] != 0;
        }
      },
      64);
  if (deadline && deadline->hit()) return 0;
  std::size_t marked = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!enclosed[i]) continue;
    Point& p = points[i];
    // The start's own voxel stays free (a start reading exactly 0.5 is not walled in).
    if (start && grid.inside(start_voxel)) {
      const GridUnit at_start = grid.unit_at(start_voxel);
      if (at_start.key() == p.unit.key() && !p.leaf) continue;
      if (p.leaf && at_start.kind == GridUnit::Voxel &&
          at_start.index / 512 == p.unit.index / 512) {
        const std::size_t bit = at_start.index % 512;
        p.mask[bit / 64] &= ~(std::uint64_t{1} << (bit % 64));
      }
    }
    std::size_t n = 0;
    if (p.leaf) {
      for (auto w : p.mask) n += static_cast<std::size_t>(std::popcount(w));
    } else {
      n = p.unit.voxel_count();
    }
    grid.block(p.unit, p.leaf ? p.mask.data() : nullptr);
    marked += n;
  }
  return marked;
}

}  // namespace sightline
