#include "core/free_space/enclosed_space.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <optional>

#include "core/geometry/winding_gradient.hpp"
#include "core/geometry/winding_number.hpp"
#include "core/parallel.hpp"

namespace sightline {

namespace {

// The open part's net boundary may have at most this many edges for readings to be carried
// along the gradient: beyond it a gradient costs about as much as a reading.
constexpr std::size_t kMaxCarriedEdges = 64;
// Carried values within this of the threshold are read again exactly. The carried value's own
// error is the midpoint rule's: about (h / d)^3 / (48 pi) per step of length h at distance d
// from a boundary edge of unit weight, so up to 2e-4 at the 4-step cutoff, and steps add up
// along a path through the lattice (up to 511 steps in a winding leaf part). So this band does
// not bound it everywhere: next to a rim, a carried decision within about 1e-3 of 0.5 can
// differ from a reading's. The reading it started from has the larger error (its far field
// counts clusters by their dipole: up to about 0.1 next to a large sheet), so a carried
// decision is no worse than a reading's. Simpson's rule on the steps would bound it here.
constexpr double kExactBand = 0.002;

// Up to 8^3 voxel centres origin + stride * (x, y, z), bit z * 64 + y * 8 + x of `members`.
struct Lattice {
  VoxelIndex origin{0, 0, 0};
  std::int64_t stride = 1;
  std::array<std::uint64_t, 8> members{};
};

// Reads u = closed part + winding at every member of `lattice` and calls decide(bit, u) on each
// until it returns true. The first member is read exactly; the others are reached through face
// neighbours (whose connecting segment crosses no surface: both are free centres of a leaf, or
// points of one free convex unit) and take the neighbour's value plus the gradient at the
// segment's midpoint along it. A reading is exact instead when no gradient is given, when the
// midpoint is within `near` metres of a boundary edge (where the gradient changes fast), or
// when the carried value is within kExactBand of 0.5.
template <class Reading, class Decide>
void read_lattice(const Lattice& lattice, const SparseFreeGrid& grid, const Reading& reading,
                  const WindingGradient* gradient, double near, const Decide& decide) {
  const auto has = [&](int bit) {
    return (lattice.members[static_cast<std::size_t>(bit / 64)] >> (bit % 64)) & 1u;
  };
  const auto centre = [&](int bit) {
    return grid.centre({lattice.origin[0] + (bit % 8) * lattice.stride,
                        lattice.origin[1] + (bit / 8 % 8) * lattice.stride,
                        lattice.origin[2] + (bit / 64) * lattice.stride});
  };
  if (!gradient) {
    for (int bit = 0; bit < 512; ++bit)
      if (has(bit) && decide(bit, reading(centre(bit)))) return;
    return;
  }
  std::array<double, 512> value{};
  std::array<std::uint64_t, 8> seen{};
  std::array<std::int16_t, 512> queue{};
  int head = 0, tail = 0;
  for (int bit = 0; bit < 512 && tail == 0; ++bit) {
    if (!has(bit)) continue;
    value[static_cast<std::size_t>(bit)] = reading(centre(bit));
    seen[static_cast<std::size_t>(bit / 64)] |= std::uint64_t{1} << (bit % 64);
    queue[static_cast<std::size_t>(tail++)] = static_cast<std::int16_t>(bit);
    if (decide(bit, value[static_cast<std::size_t>(bit)])) return;
  }
  const double near2 = near * near;
  // Members not connected to the first through the lattice are started afresh.
  for (int next_start = 0;;) {
    while (head < tail) {
      const int from = queue[static_cast<std::size_t>(head++)];
      const Vec3 c_from = centre(from);
      const int x = from % 8, y = from / 8 % 8, z = from / 64;
      const int neighbours[6][2] = {{x > 0, from - 1}, {x < 7, from + 1},  {y > 0, from - 8},
                                    {y < 7, from + 8}, {z > 0, from - 64}, {z < 7, from + 64}};
      for (const auto& [ok, to] : neighbours) {
        if (!ok || !has(to) || ((seen[static_cast<std::size_t>(to / 64)] >> (to % 64)) & 1u))
          continue;
        seen[static_cast<std::size_t>(to / 64)] |= std::uint64_t{1} << (to % 64);
        const Vec3 c_to = centre(to);
        double edge2 = 0.0;
        const Vec3 g = gradient->at(0.5 * (c_from + c_to), &edge2);
        double u = value[static_cast<std::size_t>(from)] + g.dot(c_to - c_from);
        if (edge2 < near2 || std::abs(std::abs(u) - 0.5) < kExactBand) u = reading(c_to);
        value[static_cast<std::size_t>(to)] = u;
        queue[static_cast<std::size_t>(tail++)] = static_cast<std::int16_t>(to);
        if (decide(to, u)) return;
      }
    }
    while (next_start < 512 &&
           (!has(next_start) ||
            ((seen[static_cast<std::size_t>(next_start / 64)] >> (next_start % 64)) & 1u)))
      ++next_start;
    if (next_start == 512) return;
    const int bit = next_start;
    value[static_cast<std::size_t>(bit)] = reading(centre(bit));
    seen[static_cast<std::size_t>(bit / 64)] |= std::uint64_t{1} << (bit % 64);
    queue[static_cast<std::size_t>(tail++)] = static_cast<std::int16_t>(bit);
    if (decide(bit, value[static_cast<std::size_t>(bit)])) return;
  }
}

}  // namespace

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
  // First each part's readings at its two ends: where they agree, away from 0.5, they decide.
  constexpr double kNearThreshold = 0.2;
  std::vector<std::uint8_t> near(points.size(), 0);
  parallel_for(
      points.size(),
      [&](std::size_t i) {
        if (deadline && deadline->expired()) return;
        const Point& p = points[i];
        const double w = std::abs(closed_part + winding.at(p.at));
        const double w_last = p.at_last == p.at ? w : std::abs(closed_part + winding.at(p.at_last));
        if (std::abs(w - 0.5) >= kNearThreshold && std::abs(w_last - 0.5) >= kNearThreshold &&
            (w > 0.5) == (w_last > 0.5)) {
          enclosed[i] = w > 0.5;
        } else {
          near[i] = 1;
        }
      },
      64);
  if (deadline && deadline->hit()) return 0;
  // The other parts are read voxel by voxel. Where the open part's net boundary has few edges
  // (a skin closed but for some holes, or one flat sheet), most of those readings are carried
  // from a neighbour along the winding number's gradient instead (see read_lattice); with many
  // edges the gradient costs as much as a reading. Its edges are gathered only when some part
  // needs them.
  const bool any_near = std::find(near.begin(), near.end(), 1) != near.end();
  std::optional<WindingGradient> gradient;
  if (any_near) gradient.emplace(mesh, open);
  const bool carry = gradient && gradient->edge_count() <= kMaxCarriedEdges;
  const double voxel = grid.cell().maxCoeff();
  parallel_for(
      any_near ? points.size() : 0,
      [&](std::size_t i) {
        if (!near[i] || (deadline && deadline->expired())) return;
        Point& p = points[i];
        // The lattice of voxel centres to read: a leaf part's voxels; every voxel of a tile;
        // every 8th voxel of a block (a homogeneous unit is blocked whole when any of them reads
        // above the threshold: it seals a little more, never less).
        Lattice lattice;
        if (p.leaf) {
          lattice.origin = {p.unit.lo[0] - p.unit.lo[0] % SparseFreeGrid::kTile,
                            p.unit.lo[1] - p.unit.lo[1] % SparseFreeGrid::kTile,
                            p.unit.lo[2] - p.unit.lo[2] % SparseFreeGrid::kTile};
          lattice.members = p.mask;
        } else {
          lattice.origin = p.unit.lo;
          lattice.stride = p.unit.kind == GridUnit::Tile ? 1 : 8;
          lattice.members.fill(0);
          for (int z = 0; z < 8; ++z)
            for (int y = 0; y < 8; ++y)
              for (int x = 0; x < 8; ++x) {
                const VoxelIndex v{lattice.origin[0] + x * lattice.stride,
                                   lattice.origin[1] + y * lattice.stride,
                                   lattice.origin[2] + z * lattice.stride};
                if (v[0] < p.unit.hi[0] && v[1] < p.unit.hi[1] && v[2] < p.unit.hi[2])
                  lattice.members[static_cast<std::size_t>(z)] |= std::uint64_t{1} << (y * 8 + x);
              }
        }
        const auto reading = [&](const Vec3& at) { return closed_part + winding.at(at); };
        std::array<std::uint64_t, 8> above{};
        read_lattice(lattice, grid, reading, carry ? &*gradient : nullptr,
                     4.0 * voxel * static_cast<double>(lattice.stride), [&](int bit, double u) {
                       if (std::abs(u) <= 0.5) return false;
                       above[static_cast<std::size_t>(bit / 64)] |= std::uint64_t{1} << (bit % 64);
                       return !p.leaf;  // a unit is decided by its first voxel above
                     });
        for (std::size_t z = 0; z < 8; ++z) {
          if (p.leaf) p.mask[z] = above[z];
          enclosed[i] = enclosed[i] || above[z] != 0;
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
