#include "core/free_space/sparse_grid.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "core/free_space/triangle_box.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kAll = ~std::uint64_t{0};
constexpr std::uint64_t kColumnX0 = 0x0101010101010101ull;  // bits with x = 0 in a z-slab
constexpr std::uint64_t kColumnX7 = 0x8080808080808080ull;
// Triangles per work item of the classification. The deadline is checked per triangle and per
// row of tiles within one, so a few huge triangles cannot carry a run past its time limit.
constexpr std::size_t kTrianglesPerChunk = 256;

std::string megabytes(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f MB", bytes / 1e6);
  return buf;
}

double point_segment_distance2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// The 64 bits of a leaf's face plane `axis` = k, indexed (u, v) -> u + 8 v with (u, v) the
// other two coordinates in increasing axis order.
std::uint64_t extract_face(const std::array<std::uint64_t, 8>& m, int axis, int k) {
  std::uint64_t face = 0;
  if (axis == 2) return m[static_cast<std::size_t>(k)];
  for (int z = 0; z < 8; ++z) {
    const std::uint64_t w = m[static_cast<std::size_t>(z)];
    if (axis == 1) {
      face |= ((w >> (8 * k)) & 0xffu) << (8 * z);
    } else {
      for (int y = 0; y < 8; ++y) face |= ((w >> (k + 8 * y)) & 1u) << (y + 8 * z);
    }
  }
  return face;
}

// The leaf mask with the face bits (as extract_face) placed on plane `axis` = k.
std::array<std::uint64_t, 8> place_face(std::uint64_t face, int axis, int k) {
  std::array<std::uint64_t, 8> m{};
  if (axis == 2) {
    m[static_cast<std::size_t>(k)] = face;
    return m;
  }
  for (int z = 0; z < 8; ++z) {
    const std::uint64_t row = (face >> (8 * z)) & 0xffu;
    if (!row) continue;
    if (axis == 1) {
      m[static_cast<std::size_t>(z)] = row << (8 * k);
    } else {
      for (int y = 0; y < 8; ++y)
        if ((row >> y) & 1u) m[static_cast<std::size_t>(z)] |= std::uint64_t{1} << (k + 8 * y);
    }
  }
  return m;
}

// The infinite prism over a triangle along its normal: points whose projection onto the
// triangle's plane falls inside it (with a relative margin, so that points on an edge go to the
// exact test). Empty for a degenerate triangle (unit normal zero).
struct TrianglePrism {
  std::array<Vec3, 3> inward;  // edge normals in the plane, pointing into the triangle
  std::array<double, 3> offset;
  bool valid = false;
  TrianglePrism(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& unit) {
    if (unit.squaredNorm() == 0.0) return;
    const std::array<Vec3, 3> p{a, b, c};
    for (int i = 0; i < 3; ++i) {
      const Vec3& s = p[static_cast<std::size_t>(i)];
      const Vec3& e = p[static_cast<std::size_t>((i + 1) % 3)];
      Vec3 n = unit.cross(e - s);  // counter-clockwise about `unit`: points inward
      const double l = n.norm();
      if (!(l > 0.0)) return;
      n /= l;
      inward[static_cast<std::size_t>(i)] = n;
      // 1e-9 of the edge length inside: points on the boundary take the exact route.
      offset[static_cast<std::size_t>(i)] = n.dot(s) + 1e-9 * (e - s).norm();
    }
    valid = true;
  }
  bool contains(const Vec3& q) const {
    return valid && inward[0].dot(q) >= offset[0] && inward[1].dot(q) >= offset[1] &&
           inward[2].dot(q) >= offset[2];
  }
};

constexpr std::uint64_t item(GridUnit::Kind kind, std::uint64_t index) {
  return (std::uint64_t{kind} << 62) | index;
}

}  // namespace

void dilate_in_leaf(std::array<std::uint64_t, 8>& reach, const std::array<std::uint64_t, 8>& free) {
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t z = 0; z < 8; ++z) {
      const std::uint64_t r = reach[z];
      std::uint64_t n = r | ((r << 1) & ~kColumnX0) | ((r >> 1) & ~kColumnX7) | (r << 8) | (r >> 8);
      if (z > 0) n |= reach[z - 1];
      if (z < 7) n |= reach[z + 1];
      n &= free[z];
      if (n != r) reach[z] = n, changed = true;
    }
  }
}

double point_triangle_distance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the triangle (Ericson, Real-Time Collision Detection, 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  if (!(ab.cross(ac).squaredNorm() > 0.0)) {
    return std::min({point_segment_distance2(p, a, b), point_segment_distance2(p, b, c),
                     point_segment_distance2(p, c, a)});
  }
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return (a + v * ab - p).squaredNorm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return (a + w * ac - p).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (b + w * (c - b) - p).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (a + ab * v + ac * w - p).squaredNorm();
}

SparseFreeGrid::SparseFreeGrid(const Mesh& mesh, const Aabb& box, double voxel_size,
                               double free_distance, std::size_t memory_budget,
                               const char* memory_key, StopLatch* deadline)
    : box_(box), free_distance_(free_distance) {
  for (int i = 0; i < 3; ++i) {
    const double n = std::ceil(box.extent()[i] / voxel_size * (1.0 - 1e-12));
    dims_[i] = static_cast<std::int64_t>(std::clamp(n, 1.0, 4.0e9));
    cell_[i] = box.extent()[i] / static_cast<double>(dims_[i]);
    tdims_[i] = (dims_[i] + kTile - 1) / kTile;
    bdims_[i] = (tdims_[i] + 7) / 8;
  }
  const double blocks = static_cast<double>(bdims_[0]) * static_cast<double>(bdims_[1]) *
                        static_cast<double>(bdims_[2]);
  const double budget = static_cast<double>(memory_budget);
  auto over = [&](double bytes, const std::string& what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g m", cell_.maxCoeff());
    throw ParameterError(memory_key, "free space at voxels of " + std::string(buf) + " needs " +
                                         megabytes(bytes) + " (" + what + "), more than " +
                                         megabytes(budget) +
                                         "; raise it, or raise {voxel_size} or shrink "
                                         "{workspace}");
  };
  if (blocks * 5.0 > budget) over(blocks * 5.0, "the block index over the grid");
  block_.assign(static_cast<std::size_t>(blocks), kFree);
  block_reach_.assign(block_.size(), 0);
  const double need = classify(mesh, budget, deadline);
  if (need > budget) over(need, "its leaves near the surface");
}

double SparseFreeGrid::classify(const Mesh& mesh, double budget, StopLatch* deadline) {
  const double r = free_distance_;
  const std::size_t nt = mesh.triangle_count();
  const std::size_t chunks = (nt + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
  // Voxel-centre index range of a triangle's box grown by r; false when empty.
  auto centre_range = [&](std::size_t t, VoxelIndex& lo, VoxelIndex& hi) {
    const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
    for (int i = 0; i < 3; ++i) {
      const double mn = std::min({a[i], b[i], c[i]}) - r, mx = std::max({a[i], b[i], c[i]}) + r;
      const double f0 = std::ceil((mn - box_.min[i]) / cell_[i] - 0.5);
      const double f1 = std::floor((mx - box_.min[i]) / cell_[i] - 0.5);
      lo[i] = static_cast<std::int64_t>(std::max(f0, 0.0));
      hi[i] = static_cast<std::int64_t>(std::min(f1, static_cast<double>(dims_[i] - 1)));
      if (!(f1 >= 0.0) || !(f0 <= static_cast<double>(dims_[i] - 1)) || lo[i] > hi[i]) return false;
    }
    return true;
  };
  // Calls f(tile) for every tile whose voxel centres, grown by r, meet triangle t.
  // Only tiles whose box of voxel centres, grown by r, meets the triangle's plane can meet the
  // triangle. Along the axis the normal is largest in, those tiles form a short interval per
  // column, so a triangle visits tiles in proportion to its area, not to the volume of its
  // bounding box (a large slanted triangle spans many tiles of box); the exact test decides.
  auto for_each_tile = [&](std::size_t t, const auto& f) {
    VoxelIndex lo, hi;
    if (!centre_range(t, lo, hi)) return;
    const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
    const Vec3 nrm = (b - a).cross(c - a);
    const double len = nrm.norm();
    const Vec3 unit = len > 0.0 ? Vec3(nrm / len) : Vec3::Zero();
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(unit[i]) > std::abs(unit[k])) k = i;
    const int p = (k + 1) % 3, q = (k + 2) % 3;
    const double offset = unit.dot(a);
    // A whole tile's centres span kTile - 1 cells per axis; its grown box lies within `reach`
    // of its middle along the normal (a tile cut by the grid's end lies inside that box).
    double reach = 0.0;
    for (int i = 0; i < 3; ++i)
      reach += std::abs(unit[i]) * (0.5 * static_cast<double>(kTile - 1) * cell_[i] + r);
    reach = reach * (1.0 + 1e-9) + 1e-9 * (std::abs(offset) + box_.extent().maxCoeff());
    const double tile_k = static_cast<double>(kTile) * cell_[k];
    VoxelIndex tile;
    for (tile[q] = lo[q] / kTile; tile[q] <= hi[q] / kTile; ++tile[q]) {
      if (deadline && deadline->expired()) return;
      for (tile[p] = lo[p] / kTile; tile[p] <= hi[p] / kTile; ++tile[p]) {
        double k0 = static_cast<double>(lo[k] / kTile), k1 = static_cast<double>(hi[k] / kTile);
        if (len > 0.0 && std::abs(unit[k]) > 0.0) {
          // Tile middles: box_.min + (tile + 1/2) kTile cells; plane distance within reach.
          double rest = -offset;
          for (int i : {p, q})
            rest += unit[i] * (box_.min[i] + (static_cast<double>(tile[i]) + 0.5) *
                                                 static_cast<double>(kTile) * cell_[i]);
          double ta = ((-reach - rest) / unit[k] - box_.min[k]) / tile_k - 0.5;
          double tb = ((reach - rest) / unit[k] - box_.min[k]) / tile_k - 0.5;
          if (ta > tb) std::swap(ta, tb);
          k0 = std::max(k0, std::floor(ta) - 1.0);
          k1 = std::min(k1, std::ceil(tb) + 1.0);
          if (!(k0 <= k1)) continue;
        }
        for (tile[k] = static_cast<std::int64_t>(k0); tile[k] <= static_cast<std::int64_t>(k1);
             ++tile[k]) {
          VoxelIndex first, last;
          for (int i = 0; i < 3; ++i) {
            first[i] = tile[i] * kTile;
            last[i] = std::min(first[i] + kTile, dims_[i]) - 1;
          }
          const Vec3 c0 = centre(first), c1 = centre(last);
          if (triangle_box_overlap(0.5 * (c0 + c1), 0.5 * (c1 - c0) + Vec3::Constant(r), a, b, c))
            f(tile);
        }
      }
    }
  };
  auto tile_key = [&](const VoxelIndex& t) {
    return static_cast<std::uint64_t>((t[2] * tdims_[1] + t[1]) * tdims_[0] + t[0]);
  };

  // 1. The tiles near some triangle become leaves (sorted, so leaf ids are deterministic).
  std::vector<std::vector<std::uint64_t>> found(chunks);
  // Keys found so far (8 bytes each, before deduplication): the build stops once they alone
  // exceed the budget (then the total does too, whatever the order).
  std::atomic<std::size_t> emitted{0};
  const double base = static_cast<double>(block_.size()) * 5.0;
  const auto max_keys = static_cast<std::size_t>(std::max(0.0, (budget - base) / 8.0));
  parallel_for(chunks, [&](std::size_t k) {
    if (deadline && deadline->expired()) return;
    if (emitted.load(std::memory_order_relaxed) > max_keys) return;
    const std::size_t end = std::min(nt, (k + 1) * kTrianglesPerChunk);
    std::vector<std::uint64_t>& out = found[k];
    for (std::size_t t = k * kTrianglesPerChunk; t < end; ++t) {
      if (deadline && deadline->expired()) return;
      for_each_tile(t, [&](const VoxelIndex& tile) { out.push_back(tile_key(tile)); });
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    emitted += out.size();
  });
  if (deadline && deadline->hit()) return 0.0;
  if (emitted.load() > max_keys) return base + 8.0 * static_cast<double>(emitted.load());
  std::vector<std::uint64_t> keys;
  {
    std::size_t total = 0;
    for (const auto& f : found) total += f.size();
    keys.reserve(total);
    for (auto& f : found) {
      keys.insert(keys.end(), f.begin(), f.end());
      std::vector<std::uint64_t>().swap(f);
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  leaf_tile_.resize(keys.size());
  std::vector<std::uint64_t> block_ids(keys.size());
  for (std::size_t l = 0; l < keys.size(); ++l) {
    const auto k = static_cast<std::int64_t>(keys[l]);
    const VoxelIndex t{k % tdims_[0], (k / tdims_[0]) % tdims_[1], k / (tdims_[0] * tdims_[1])};
    leaf_tile_[l] = t;
    block_ids[l] = block_id({t[0] / 8, t[1] / 8, t[2] / 8});
  }
  std::vector<std::uint64_t> node_ids = block_ids;
  std::sort(node_ids.begin(), node_ids.end());
  node_ids.erase(std::unique(node_ids.begin(), node_ids.end()), node_ids.end());
  const double need = static_cast<double>(block_.size()) * 5.0 +
                      static_cast<double>(node_ids.size()) * (sizeof(Node) + sizeof(VoxelIndex)) +
                      static_cast<double>(keys.size()) * (sizeof(Leaf) + sizeof(VoxelIndex) + 1);
  if (need > budget) return need;
  nodes_.reserve(node_ids.size());
  node_block_.reserve(node_ids.size());
  for (std::uint64_t b : node_ids) {
    block_[b] = static_cast<std::uint32_t>(nodes_.size());
    Node n;
    n.tile.fill(kFree);
    n.reach.fill(0);
    nodes_.push_back(n);
    const auto bi = static_cast<std::int64_t>(b);
    node_block_.push_back(
        {bi % bdims_[0], (bi / bdims_[0]) % bdims_[1], bi / (bdims_[0] * bdims_[1])});
  }
  leaves_.resize(keys.size());
  leaf_queued_.assign(keys.size(), 0);
  for (std::size_t l = 0; l < keys.size(); ++l) {
    const VoxelIndex& t = leaf_tile_[l];
    Node& n = nodes_[block_[block_ids[l]]];
    n.tile[static_cast<std::size_t>(t[0] % 8 + 8 * (t[1] % 8) + 64 * (t[2] % 8))] =
        static_cast<std::uint32_t>(l);
    Leaf& leaf = leaves_[l];
    leaf.reach.fill(0);
    const std::int64_t nx = std::min(kTile, dims_[0] - t[0] * kTile);
    const std::int64_t ny = std::min(kTile, dims_[1] - t[1] * kTile);
    const std::int64_t nz = std::min(kTile, dims_[2] - t[2] * kTile);
    const std::uint64_t row = nx == 8 ? 0xffu : ((std::uint64_t{1} << nx) - 1);
    std::uint64_t slab = 0;
    for (std::int64_t y = 0; y < ny; ++y) slab |= row << (8 * y);
    for (std::int64_t z = 0; z < 8; ++z) leaf.free[static_cast<std::size_t>(z)] = z < nz ? slab : 0;
    active_voxels_ += static_cast<std::size_t>(nx * ny * nz);
  }
  if (keys.empty()) return need;

  // 2. Leaf voxels whose centre is closer than r to a triangle are blocked (atomic and-not:
  // the result does not depend on the order).
  const double r2 = r * r;
  parallel_for(chunks, [&](std::size_t k) {
    if (deadline && deadline->expired()) return;
    const std::size_t end = std::min(nt, (k + 1) * kTrianglesPerChunk);
    for (std::size_t t = k * kTrianglesPerChunk; t < end; ++t) {
      if (deadline && deadline->expired()) return;
      const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
      const Vec3 nrm = (b - a).cross(c - a);
      const double len = nrm.norm();
      const Vec3 unit = len > 0.0 ? Vec3(nrm / len) : Vec3::Zero();
      const double plane_offset = unit.dot(a);
      const TrianglePrism prism(a, b, c, unit);
      int rx = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(unit[i]) < std::abs(unit[rx])) rx = i;
      const int ra = (rx + 1) % 3, rb = (rx + 2) % 3;
      VoxelIndex lo, hi;
      if (!centre_range(t, lo, hi)) continue;
      for_each_tile(t, [&](const VoxelIndex& tile) {
        const Node& n = nodes_[block_[block_id({tile[0] / 8, tile[1] / 8, tile[2] / 8})]];
        Leaf& leaf = leaves_[n.tile[static_cast<std::size_t>(tile[0] % 8 + 8 * (tile[1] % 8) +
                                                             64 * (tile[2] % 8))]];
        VoxelIndex v0, v1;
        for (int i = 0; i < 3; ++i) {
          v0[i] = std::max(lo[i], tile[i] * kTile);
          v1[i] = std::min(hi[i], tile[i] * kTile + kTile - 1);
        }
        // Rows along the axis the triangle's plane is steepest in (smallest normal component),
        // so that a row runs inside the plane's r-slab for as long as possible and the row
        // overhead is paid per run, not per voxel.
        VoxelIndex v;
        for (v[rb] = v0[rb]; v[rb] <= v1[rb]; ++v[rb]) {
          for (v[ra] = v0[ra]; v[ra] <= v1[ra]; ++v[ra]) {
            std::int64_t x0 = v0[rx], x1 = v1[rx];
            // Voxels of the row certainly over the triangle's interior and within r of its
            // plane (by a voxel's margin): blocked without a distance test.
            std::int64_t run_lo = 1, run_hi = 0;
            if (len > 0.0) {
              v[rx] = 0;
              const Vec3 p = centre(v);
              const double rest = unit[ra] * p[ra] + unit[rb] * p[rb] - plane_offset;
              const double slack = 1e-9 * (r + std::abs(plane_offset) + box_.extent().maxCoeff());
              // Only centres within r of the triangle's plane: an interval along the row.
              if (std::abs(unit[rx]) > 1e-12) {
                double xa = (-r - slack - rest) / unit[rx], xb = (r + slack - rest) / unit[rx];
                if (xa > xb) std::swap(xa, xb);
                const double ia = std::ceil((xa - box_.min[rx]) / cell_[rx] - 0.5) - 1.0;
                const double ib = std::floor((xb - box_.min[rx]) / cell_[rx] - 0.5) + 1.0;
                x0 = std::max(x0, static_cast<std::int64_t>(std::max(ia, -1.0)));
                x1 = std::min(x1, static_cast<std::int64_t>(std::min(ib, 9.0e18)));
              } else if (std::abs(rest) > r + slack) {
                continue;
              }
              if (prism.valid && x0 <= x1) {
                double xlo = -kInf, xhi = kInf;
                // alpha x + beta >= 0 along the row.
                auto limit = [&](double alpha, double beta) {
                  if (alpha > 0.0)
                    xlo = std::max(xlo, -beta / alpha);
                  else if (alpha < 0.0)
                    xhi = std::min(xhi, -beta / alpha);
                  else if (beta <= 0.0)
                    xlo = kInf;
                };
                for (std::size_t j = 0; j < 3; ++j)
                  limit(prism.inward[j][rx], prism.inward[j][ra] * p[ra] +
                                                 prism.inward[j][rb] * p[rb] - prism.offset[j]);
                const double inner = r * (1.0 - 1e-9);  // strictly within r of the plane
                limit(unit[rx], rest + inner);
                limit(-unit[rx], inner - rest);
                if (xlo < xhi) {
                  const double m = 4.0 * cell_[rx];
                  const double lo_f = (std::max(xlo, box_.min[rx] - m) - box_.min[rx]) / cell_[rx];
                  const double hi_f = (std::min(xhi, box_.max[rx] + m) - box_.min[rx]) / cell_[rx];
                  run_lo = static_cast<std::int64_t>(std::ceil(lo_f - 0.5)) + 1;
                  run_hi = static_cast<std::int64_t>(std::floor(hi_f - 0.5)) - 1;
                }
              }
            }
            if (x0 > x1) continue;
            std::array<std::uint64_t, 8> clear{};  // per z-word: voxels found blocked
            for (v[rx] = x0; v[rx] <= x1; ++v[rx]) {
              const auto z = static_cast<std::size_t>(v[2] % 8);
              const std::uint64_t bit = std::uint64_t{1} << (v[0] % 8 + 8 * (v[1] % 8));
              if (v[rx] >= run_lo && v[rx] <= run_hi) {
                clear[z] |= bit;
                continue;
              }
              if (!(std::atomic_ref<std::uint64_t>(leaf.free[z]).load(std::memory_order_relaxed) &
                    bit))
                continue;  // blocked already (or outside the grid)
              const Vec3 q = centre(v);
              // Over the triangle's interior the distance is the plane distance; near its edges
              // and corners, the exact Voronoi-region distance.
              bool near;
              if (prism.contains(q)) {
                const double h = unit.dot(q) - plane_offset;
                near = h * h < r2;
              } else {
                near = point_triangle_distance2(q, a, b, c) < r2;
              }
              if (near) clear[z] |= bit;
            }
            // One atomic and-not per word touched: the result does not depend on the order.
            for (std::size_t z = 0; z < 8; ++z)
              if (clear[z])
                std::atomic_ref<std::uint64_t>(leaf.free[z])
                    .fetch_and(~clear[z], std::memory_order_relaxed);
          }
        }
      });
    }
  });
  return need;
}

std::size_t SparseFreeGrid::memory_bytes() const {
  return block_.size() * (sizeof(std::uint32_t) + 1) +
         nodes_.size() * (sizeof(Node) + sizeof(VoxelIndex)) +
         leaves_.size() * (sizeof(Leaf) + sizeof(VoxelIndex) + 1);
}

std::int64_t SparseFreeGrid::clamp_axis(int axis, double x) const {
  const double f = std::floor((x - box_.min[axis]) / cell_[axis]);
  if (!(f >= 0.0)) return 0;  // also NaN
  return std::min<std::int64_t>(dims_[axis] - 1, static_cast<std::int64_t>(std::min(f, 9.0e18)));
}

bool SparseFreeGrid::locate(const Vec3& p, VoxelIndex& out) const {
  if (!p.allFinite() || !box_.contains(p) || dims_[0] == 0) return false;
  for (int i = 0; i < 3; ++i) out[i] = clamp_axis(i, p[i]);
  return true;
}

Aabb SparseFreeGrid::unit_box(const GridUnit& u) const {
  Aabb b;
  for (int i = 0; i < 3; ++i) {
    b.min[i] = box_.min[i] + static_cast<double>(u.lo[i]) * cell_[i];
    b.max[i] =
        u.hi[i] == dims_[i] ? box_.max[i] : box_.min[i] + static_cast<double>(u.hi[i]) * cell_[i];
  }
  return b;
}

GridUnit SparseFreeGrid::unit_at(const VoxelIndex& v) const {
  GridUnit u;
  const VoxelIndex t{v[0] / kTile, v[1] / kTile, v[2] / kTile};
  const VoxelIndex bc{t[0] / 8, t[1] / 8, t[2] / 8};
  const std::size_t b = block_id(bc);
  const std::uint32_t bv = block_[b];
  if (bv == kFree || bv == kBlocked) {
    u.kind = GridUnit::Block;
    u.index = b;
    for (int i = 0; i < 3; ++i)
      u.lo[i] = bc[i] * kBlock, u.hi[i] = std::min(u.lo[i] + kBlock, dims_[i]);
    u.free = bv == kFree;
    u.reached = block_reach_[b] != 0;
    return u;
  }
  const Node& n = nodes_[bv];
  const std::size_t slot = static_cast<std::size_t>(t[0] % 8 + 8 * (t[1] % 8) + 64 * (t[2] % 8));
  const std::uint32_t tv = n.tile[slot];
  if (tv == kFree || tv == kBlocked) {
    u.kind = GridUnit::Tile;
    u.index = std::uint64_t{bv} * 512 + slot;
    for (int i = 0; i < 3; ++i)
      u.lo[i] = t[i] * kTile, u.hi[i] = std::min(u.lo[i] + kTile, dims_[i]);
    u.free = tv == kFree;
    u.reached = (n.reach[slot / 64] >> (slot % 64)) & 1u;
    return u;
  }
  const Leaf& leaf = leaves_[tv];
  const std::size_t z = static_cast<std::size_t>(v[2] % 8);
  const int bit = static_cast<int>(v[0] % 8 + 8 * (v[1] % 8));
  u.kind = GridUnit::Voxel;
  u.index = std::uint64_t{tv} * 512 + z * 64 + static_cast<std::uint64_t>(bit);
  u.lo = v;
  u.hi = {v[0] + 1, v[1] + 1, v[2] + 1};
  u.free = (leaf.free[z] >> bit) & 1u;
  u.reached = (leaf.reach[z] >> bit) & 1u;
  return u;
}

void SparseFreeGrid::enter_tile(const VoxelIndex& t, int axis, int side, std::uint64_t face,
                                std::vector<std::uint64_t>& stack) {
  if (!tile_inside(t) || !face) return;
  const std::size_t b = block_id({t[0] / 8, t[1] / 8, t[2] / 8});
  const std::uint32_t bv = block_[b];
  if (bv == kBlocked) return;
  if (bv == kFree) {
    if (!block_reach_[b]) block_reach_[b] = 1, stack.push_back(item(GridUnit::Block, b));
    return;
  }
  Node& n = nodes_[bv];
  const std::size_t slot = static_cast<std::size_t>(t[0] % 8 + 8 * (t[1] % 8) + 64 * (t[2] % 8));
  const std::uint32_t tv = n.tile[slot];
  if (tv == kBlocked) return;
  if (tv == kFree) {
    const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
    if (!(n.reach[slot / 64] & bit)) {
      n.reach[slot / 64] |= bit;
      stack.push_back(item(GridUnit::Tile, std::uint64_t{bv} * 512 + slot));
    }
    return;
  }
  Leaf& leaf = leaves_[tv];
  const auto seed = place_face(face, axis, side ? 7 : 0);
  bool any = false;
  for (std::size_t z = 0; z < 8; ++z) {
    const std::uint64_t s = seed[z] & leaf.free[z] & ~leaf.reach[z];
    if (s) leaf.reach[z] |= s, any = true;
  }
  if (!any) return;
  n.reach[slot / 64] |= std::uint64_t{1} << (slot % 64);  // the leaf's summary bit (walk())
  if (!leaf_queued_[tv]) leaf_queued_[tv] = 1, stack.push_back(item(GridUnit::Voxel, tv));
}

void SparseFreeGrid::process(std::uint64_t it, std::vector<std::uint64_t>& stack) {
  const auto kind = static_cast<GridUnit::Kind>(it >> 62);
  const std::uint64_t index = it & ((std::uint64_t{1} << 62) - 1);
  if (kind == GridUnit::Block) {
    const auto bi = static_cast<std::int64_t>(index);
    const VoxelIndex bc{bi % bdims_[0], (bi / bdims_[0]) % bdims_[1], bi / (bdims_[0] * bdims_[1])};
    for (int a = 0; a < 3; ++a) {
      for (int s = -1; s <= 1; s += 2) {
        VoxelIndex nb = bc;
        nb[a] += s;
        if (nb[a] < 0 || nb[a] >= bdims_[a]) continue;
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        VoxelIndex t;
        t[a] = nb[a] * 8 + (s > 0 ? 0 : 7);
        const std::size_t nbid = block_id(nb);
        if (block_[nbid] == kFree || block_[nbid] == kBlocked) {
          // One tile of it stands for the whole homogeneous block.
          t[u] = nb[u] * 8, t[w] = nb[w] * 8;
          enter_tile(t, a, s > 0 ? 0 : 1, kAll, stack);
          continue;
        }
        for (std::int64_t i = 0; i < 8; ++i)
          for (std::int64_t j = 0; j < 8; ++j) {
            t[u] = nb[u] * 8 + i, t[w] = nb[w] * 8 + j;
            enter_tile(t, a, s > 0 ? 0 : 1, kAll, stack);
          }
      }
    }
  } else if (kind == GridUnit::Tile) {
    const std::size_t node = index / 512, slot = index % 512;
    const VoxelIndex& bc = node_block_[node];
    const VoxelIndex t{bc[0] * 8 + static_cast<std::int64_t>(slot % 8),
                       bc[1] * 8 + static_cast<std::int64_t>((slot / 8) % 8),
                       bc[2] * 8 + static_cast<std::int64_t>(slot / 64)};
    for (int a = 0; a < 3; ++a)
      for (int s = -1; s <= 1; s += 2) {
        VoxelIndex nt = t;
        nt[a] += s;
        enter_tile(nt, a, s > 0 ? 0 : 1, kAll, stack);
      }
  } else {
    Leaf& leaf = leaves_[index];
    leaf_queued_[index] = 0;
    dilate_in_leaf(leaf.reach, leaf.free);
    const VoxelIndex& t = leaf_tile_[index];
    for (int a = 0; a < 3; ++a)
      for (int s = -1; s <= 1; s += 2) {
        const std::uint64_t face = extract_face(leaf.reach, a, s > 0 ? 7 : 0);
        if (!face) continue;
        VoxelIndex nt = t;
        nt[a] += s;
        enter_tile(nt, a, s > 0 ? 0 : 1, face, stack);
      }
  }
}

void SparseFreeGrid::run_stack(std::vector<std::uint64_t>& stack, StopLatch* deadline) {
  for (std::size_t pops = 0; !stack.empty(); ++pops) {
    if (deadline && pops % 4096 == 0 && deadline->expired()) return;
    const std::uint64_t it = stack.back();
    stack.pop_back();
    process(it, stack);
  }
}

void SparseFreeGrid::seed_voxel(const VoxelIndex& v, std::vector<std::uint64_t>& stack) {
  if (!inside(v)) return;
  const GridUnit u = unit_at(v);
  if (!u.free || u.reached) return;
  if (u.kind == GridUnit::Block) {
    block_reach_[u.index] = 1;
  } else if (u.kind == GridUnit::Tile) {
    const std::size_t slot = u.index % 512;
    nodes_[u.index / 512].reach[slot / 64] |= std::uint64_t{1} << (slot % 64);
  } else {
    const std::size_t leaf = u.index / 512, bit = u.index % 512;
    leaves_[leaf].reach[bit / 64] |= std::uint64_t{1} << (bit % 64);
    const VoxelIndex& t = leaf_tile_[leaf];
    const std::size_t slot = static_cast<std::size_t>(t[0] % 8 + 8 * (t[1] % 8) + 64 * (t[2] % 8));
    nodes_[block_[block_id({t[0] / 8, t[1] / 8, t[2] / 8})]].reach[slot / 64] |=
        std::uint64_t{1} << (slot % 64);  // the leaf's summary bit (walk())
    if (leaf_queued_[leaf]) return;
    leaf_queued_[leaf] = 1;
    stack.push_back(item(GridUnit::Voxel, leaf));
    return;
  }
  stack.push_back(item(u.kind, u.index));
}

void SparseFreeGrid::flood(const std::vector<VoxelIndex>& seeds, StopLatch* deadline) {
  std::vector<std::uint64_t> stack;
  for (const auto& s : seeds) seed_voxel(s, stack);
  run_stack(stack, deadline);
}

void SparseFreeGrid::flood_from_boundary(const Vec3& anchor, std::optional<Vec3>& nearest,
                                         StopLatch* deadline) {
  std::vector<std::uint64_t> stack;
  double best = kInf;
  VoxelIndex av;
  for (int i = 0; i < 3; ++i) av[i] = clamp_axis(i, anchor[i]);
  auto consider = [&](const VoxelIndex& v) {
    const Vec3 c = centre(v);
    const double d = (c - anchor).squaredNorm();
    if (d < best) best = d, nearest = c;
  };
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      const std::int64_t plane = side ? dims_[a] - 1 : 0;
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      VoxelIndex bc;
      bc[a] = plane / kBlock;
      for (bc[u] = 0; bc[u] < bdims_[u]; ++bc[u])
        for (bc[w] = 0; bc[w] < bdims_[w]; ++bc[w]) {
          const std::uint32_t bv = block_[block_id(bc)];
          if (bv == kBlocked) continue;
          if (bv == kFree) {
            VoxelIndex v;
            v[a] = plane;
            for (int i : {u, w})
              v[i] = std::clamp(av[i], bc[i] * kBlock,
                                std::min(bc[i] * kBlock + kBlock, dims_[i]) - 1);
            consider(v);
            seed_voxel(v, stack);
            continue;
          }
          VoxelIndex t;
          t[a] = plane / kTile;
          for (t[u] = bc[u] * 8; t[u] < std::min(bc[u] * 8 + 8, tdims_[u]); ++t[u])
            for (t[w] = bc[w] * 8; t[w] < std::min(bc[w] * 8 + 8, tdims_[w]); ++t[w]) {
              const Node& n = nodes_[bv];
              const std::uint32_t tv =
                  n.tile[static_cast<std::size_t>(t[0] % 8 + 8 * (t[1] % 8) + 64 * (t[2] % 8))];
              if (tv == kBlocked) continue;
              VoxelIndex v;
              v[a] = plane;
              if (tv == kFree) {
                for (int i : {u, w})
                  v[i] =
                      std::clamp(av[i], t[i] * kTile, std::min(t[i] * kTile + kTile, dims_[i]) - 1);
                consider(v);
                seed_voxel(v, stack);
                continue;
              }
              for (std::int64_t i = t[u] * kTile; i < std::min(t[u] * kTile + kTile, dims_[u]); ++i)
                for (std::int64_t j = t[w] * kTile; j < std::min(t[w] * kTile + kTile, dims_[w]);
                     ++j) {
                  v[u] = i, v[w] = j;
                  const Leaf& leaf = leaves_[tv];
                  const std::size_t z = static_cast<std::size_t>(v[2] % 8);
                  if (!((leaf.free[z] >> (v[0] % 8 + 8 * (v[1] % 8))) & 1u)) continue;
                  consider(v);
                  seed_voxel(v, stack);
                }
            }
        }
    }
  }
  run_stack(stack, deadline);
}

void SparseFreeGrid::clear_reach() {
  std::fill(block_reach_.begin(), block_reach_.end(), 0);
  for (auto& n : nodes_) n.reach.fill(0);
  for (auto& l : leaves_) l.reach.fill(0);
  std::fill(leaf_queued_.begin(), leaf_queued_.end(), 0);
}

namespace {

GridUnit block_unit(std::size_t b, const VoxelIndex& bc, const VoxelIndex& dims, bool free,
                    bool reached) {
  GridUnit u;
  u.kind = GridUnit::Block;
  u.index = b;
  for (int i = 0; i < 3; ++i)
    u.lo[i] = bc[i] * SparseFreeGrid::kBlock,
    u.hi[i] = std::min(u.lo[i] + SparseFreeGrid::kBlock, dims[i]);
  u.free = free;
  u.reached = reached;
  return u;
}

}  // namespace

void SparseFreeGrid::for_each_reached(
    int group, const std::function<void(const GridUnit&, const std::uint64_t*)>& f) const {
  const int g = std::clamp(group, 1, 8);
  VoxelIndex bc;
  for (bc[2] = 0; bc[2] < bdims_[2]; ++bc[2])
    for (bc[1] = 0; bc[1] < bdims_[1]; ++bc[1])
      for (bc[0] = 0; bc[0] < bdims_[0]; ++bc[0]) {
        const std::size_t b = block_id(bc);
        const std::uint32_t bv = block_[b];
        if (bv == kBlocked) continue;
        if (bv == kFree) {
          if (block_reach_[b]) f(block_unit(b, bc, dims_, true, true), nullptr);
          continue;
        }
        const Node& n = nodes_[bv];
        for (std::size_t slot = 0; slot < 512; ++slot) {
          const std::uint32_t tv = n.tile[slot];
          const VoxelIndex t{bc[0] * 8 + static_cast<std::int64_t>(slot % 8),
                             bc[1] * 8 + static_cast<std::int64_t>((slot / 8) % 8),
                             bc[2] * 8 + static_cast<std::int64_t>(slot / 64)};
          if (!tile_inside(t) || tv == kBlocked) continue;
          if (tv == kFree) {
            if (!((n.reach[slot / 64] >> (slot % 64)) & 1u)) continue;
            GridUnit u;
            u.kind = GridUnit::Tile;
            u.index = std::uint64_t{bv} * 512 + slot;
            for (int i = 0; i < 3; ++i)
              u.lo[i] = t[i] * kTile, u.hi[i] = std::min(u.lo[i] + kTile, dims_[i]);
            u.free = u.reached = true;
            f(u, nullptr);
            continue;
          }
          const Leaf& leaf = leaves_[tv];
          for (int gz = 0; gz < 8; gz += g)
            for (int gy = 0; gy < 8; gy += g)
              for (int gx = 0; gx < 8; gx += g) {
                std::array<std::uint64_t, 8> mask{};
                std::uint64_t row = (g == 8 ? 0xffu : ((std::uint64_t{1} << g) - 1)) << gx;
                std::uint64_t slab = 0;
                for (int y = gy; y < gy + g; ++y) slab |= row << (8 * y);
                bool any = false;
                int first = -1;
                for (int z = gz; z < gz + g; ++z) {
                  mask[static_cast<std::size_t>(z)] =
                      slab & leaf.reach[static_cast<std::size_t>(z)];
                  if (mask[static_cast<std::size_t>(z)]) {
                    any = true;
                    if (first < 0)
                      first = z * 64 + std::countr_zero(mask[static_cast<std::size_t>(z)]);
                  }
                }
                if (!any) continue;
                GridUnit u;
                u.kind = GridUnit::Voxel;
                u.index = std::uint64_t{tv} * 512 + static_cast<std::uint64_t>(first);
                const int bit = first % 64;
                u.lo = {t[0] * kTile + bit % 8, t[1] * kTile + bit / 8, t[2] * kTile + first / 64};
                u.hi = {u.lo[0] + 1, u.lo[1] + 1, u.lo[2] + 1};
                u.free = u.reached = true;
                f(u, mask.data());
              }
        }
      }
}

void SparseFreeGrid::block(const GridUnit& u, const std::uint64_t* mask) {
  if (u.kind == GridUnit::Block) {
    block_[u.index] = kBlocked;
    block_reach_[u.index] = 0;
  } else if (u.kind == GridUnit::Tile) {
    Node& n = nodes_[u.index / 512];
    const std::size_t slot = u.index % 512;
    n.tile[slot] = kBlocked;
    n.reach[slot / 64] &= ~(std::uint64_t{1} << (slot % 64));
  } else {
    Leaf& leaf = leaves_[u.index / 512];
    for (std::size_t z = 0; z < 8; ++z) {
      const std::uint64_t m =
          mask ? mask[z] : (z == (u.index % 512) / 64 ? std::uint64_t{1} << (u.index % 64) : 0);
      leaf.free[z] &= ~m;
      leaf.reach[z] &= ~m;
    }
  }
}

std::size_t SparseFreeGrid::free_voxels() const {
  std::size_t n = 0;
  VoxelIndex bc;
  for (bc[2] = 0; bc[2] < bdims_[2]; ++bc[2])
    for (bc[1] = 0; bc[1] < bdims_[1]; ++bc[1])
      for (bc[0] = 0; bc[0] < bdims_[0]; ++bc[0]) {
        const std::uint32_t bv = block_[block_id(bc)];
        if (bv == kBlocked) continue;
        if (bv == kFree) {
          n += block_unit(0, bc, dims_, true, false).voxel_count();
          continue;
        }
        const Node& node = nodes_[bv];
        for (std::size_t slot = 0; slot < 512; ++slot) {
          const std::uint32_t tv = node.tile[slot];
          const VoxelIndex t{bc[0] * 8 + static_cast<std::int64_t>(slot % 8),
                             bc[1] * 8 + static_cast<std::int64_t>((slot / 8) % 8),
                             bc[2] * 8 + static_cast<std::int64_t>(slot / 64)};
          if (!tile_inside(t) || tv == kBlocked) continue;
          if (tv == kFree) {
            std::size_t c = 1;
            for (int i = 0; i < 3; ++i)
              c *=
                  static_cast<std::size_t>(std::min(t[i] * kTile + kTile, dims_[i]) - t[i] * kTile);
            n += c;
            continue;
          }
          for (auto w : leaves_[tv].free) n += static_cast<std::size_t>(std::popcount(w));
        }
      }
  return n;
}

std::size_t SparseFreeGrid::reached_voxels() const {
  std::size_t n = 0;
  for_each_reached(8, [&](const GridUnit& u, const std::uint64_t* mask) {
    if (!mask) {
      n += u.voxel_count();
      return;
    }
    for (int z = 0; z < 8; ++z) n += static_cast<std::size_t>(std::popcount(mask[z]));
  });
  return n;
}

bool SparseFreeGrid::face_reached(int a, int side) const {
  const std::int64_t plane = side ? dims_[a] - 1 : 0;
  const int u = (a + 1) % 3, w = (a + 2) % 3;
  VoxelIndex v;
  v[a] = plane;
  // Walk the face unit by unit: each unit found is skipped over whole along u.
  for (v[w] = 0; v[w] < dims_[w]; ++v[w]) {
    for (v[u] = 0; v[u] < dims_[u];) {
      const GridUnit g = unit_at(v);
      if (g.reached) return true;
      v[u] = g.hi[u];
    }
  }
  return false;
}

// One step per unit: a homogeneous block or tile, a block or a leaf with nothing reached (one
// step over 64 or 8 voxels), or one voxel of a leaf with something reached. The unit is found
// with shifts only, and a voxel step leaves the other two indices as they are (no floor);
// after a larger unit they are read from the exit point. The exit parameters are computed
// exactly as unit_box() and a division give them, so the walk visits the units of the
// straightforward walk over unit_at() (tests/unit/test_reachable_space.cpp).
void SparseFreeGrid::walk(const Vec3& origin, const Vec3& d, double ta, double tb,
                          std::vector<RayInterval>& out, bool first_only) const {
  double t = ta;
  const Vec3 p = origin + t * d;
  VoxelIndex v;
  for (int i = 0; i < 3; ++i) v[i] = clamp_axis(i, p[i]);
  for (std::size_t guard = 0; guard < (std::size_t{1} << 40); ++guard) {
    bool reached = false;
    const std::int64_t side = walk_unit(v, reached);
    std::int64_t lo[3], hi[3];
    double t_exit = kInf;
    int axis = -1;
    for (int i = 0; i < 3; ++i) {
      lo[i] = v[i] & ~(side - 1);
      hi[i] = std::min(lo[i] + side, dims_[i]);
      double te;
      if (d[i] > 0.0) {
        const double plane =
            hi[i] == dims_[i] ? box_.max[i] : box_.min[i] + static_cast<double>(hi[i]) * cell_[i];
        te = (plane - origin[i]) / d[i];
      } else if (d[i] < 0.0) {
        te = (box_.min[i] + static_cast<double>(lo[i]) * cell_[i] - origin[i]) / d[i];
      } else {
        continue;
      }
      if (te < t_exit) t_exit = te, axis = i;
    }
    t_exit = std::min(tb, std::max(t, t_exit));
    if (reached) {
      if (!out.empty() && out.back().second >= t)
        out.back().second = std::max(out.back().second, t_exit);
      else
        out.emplace_back(t, t_exit);
      if (first_only) return;
    }
    if (axis < 0 || t_exit >= tb) return;
    t = t_exit;
    if (side > 1) {
      const Vec3 q = origin + t * d;
      for (int i = 0; i < 3; ++i)
        if (i != axis) v[i] = std::clamp(clamp_axis(i, q[i]), lo[i], hi[i] - 1);
    }
    v[axis] = d[axis] > 0.0 ? hi[axis] : lo[axis] - 1;
    if (v[axis] < 0 || v[axis] >= dims_[axis]) return;
  }
}

// A node's reach word holds, besides the reached homogeneous tiles, a summary bit per leaf: set
// whenever the flood adds voxels to the leaf (enter_tile, seed_voxel) and kept when block()
// clears some, so a clear bit means "nothing reached in this leaf" and a node whose eight words
// are all zero has nothing reached at all. unit_at and for_each_reached read the word for
// homogeneous tiles only, so the leaf bits change nothing there.
std::int64_t SparseFreeGrid::walk_unit(const VoxelIndex& v, bool& reached) const {
  const auto x = static_cast<std::uint64_t>(v[0]), y = static_cast<std::uint64_t>(v[1]),
             z = static_cast<std::uint64_t>(v[2]);
  const std::size_t b =
      static_cast<std::size_t>(((z >> 6) * static_cast<std::uint64_t>(bdims_[1]) + (y >> 6)) *
                                   static_cast<std::uint64_t>(bdims_[0]) +
                               (x >> 6));
  const std::uint32_t bv = block_[b];
  if (bv == kFree || bv == kBlocked) {
    reached = block_reach_[b] != 0;
    return kBlock;
  }
  const Node& n = nodes_[bv];
  if (!(n.reach[0] | n.reach[1] | n.reach[2] | n.reach[3] | n.reach[4] | n.reach[5] | n.reach[6] |
        n.reach[7])) {
    reached = false;  // nothing reached in this block: one step over all of it
    return kBlock;
  }
  const std::size_t slot =
      static_cast<std::size_t>(((x >> 3) & 7) + 8 * ((y >> 3) & 7) + 64 * ((z >> 3) & 7));
  const std::uint32_t tv = n.tile[slot];
  const bool tile_bit = (n.reach[slot / 64] >> (slot % 64)) & 1u;
  if (tv == kFree || tv == kBlocked || !tile_bit) {
    reached = tile_bit;  // a homogeneous tile, or a leaf with nothing reached (bit clear)
    return kTile;
  }
  const Leaf& leaf = leaves_[tv];
  reached = (leaf.reach[z & 7] >> ((x & 7) + 8 * (y & 7))) & 1u;
  return 1;
}

void SparseFreeGrid::neighbours(const GridUnit& u,
                                std::vector<std::pair<GridUnit, Vec3>>& out) const {
  out.clear();
  for (int a = 0; a < 3; ++a) {
    for (int s = -1; s <= 1; s += 2) {
      VoxelIndex w;
      w[a] = s > 0 ? u.hi[a] : u.lo[a] - 1;
      if (w[a] < 0 || w[a] >= dims_[a]) continue;
      const int p = (a + 1) % 3, q = (a + 2) % 3;
      for (w[q] = u.lo[q]; w[q] < u.hi[q]; ++w[q]) {
        for (w[p] = u.lo[p]; w[p] < u.hi[p];) {
          const GridUnit g = unit_at(w);
          // A unit met again along the next row is listed again: callers skip units seen.
          if (out.empty() || out.back().first.key() != g.key()) {
            VoxelIndex inner = w;
            inner[a] -= s;
            out.emplace_back(g, 0.5 * (centre(w) + centre(inner)));
          }
          // The rest of this unit along p on this face row is the same unit.
          w[p] = std::min(g.hi[p], u.hi[p]);
        }
      }
    }
  }
}

}  // namespace sightline
