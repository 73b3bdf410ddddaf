#pragma once
// Free space on a sparse voxel grid: fine voxels near the surface, whole tiles and blocks of
// voxels far from it, so memory and time follow surface area / resolution^2, not workspace
// volume / resolution^3.
//
// Three levels over one fine grid (cells = box extent / dims, at most the requested side h):
//   block = 8^3 tiles (64^3 voxels): homogeneous (free / blocked) or a node of 512 tile slots;
//   tile  = 8^3 voxels: homogeneous (free / blocked) or a leaf of 512 voxel bits;
//   voxel = one bit of a leaf.
// A leaf exists where a triangle comes within `free_distance` of a voxel centre of its tile
// (exact triangle/box test on the tile grown by that distance); a leaf voxel is free when its
// centre is at least `free_distance` from every triangle (exact Euclidean point-triangle
// distance); every point of a homogeneous free tile or block is further than that.
//
// Certificate. With free_distance = clearance + dip, dip = sqrt(c^2 + L^2 / 4) - c for the
// largest cell side L, the straight segment between the centres of two face-adjacent free
// voxels keeps the clearance c along its whole length (a triangle point closer than c to the
// segment would be closer than c + dip to one of its ends), and a homogeneous free unit is a
// convex box of free points. So the unit graph (homogeneous units and leaf voxels, adjacent
// through a face) proves connectivity; see ReachableSpace for what the flood makes of it.
//
// Why home-made and not OpenVDB: the grid needs only a fixed three-level topology, bit-wise
// flood fill, a ray walk and a unit graph, about 700 lines; OpenVDB's templates would be
// compiled into every file that touches free space (and its sanitizer builds), and its
// mesh-to-volume and segmentation tools compute more than the exact free / blocked decision at
// voxel centres that the certificate above needs.
//
// Queries are const and lock-free: safe from any number of threads. Building is parallel and
// deterministic (the result does not depend on the thread count).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/math.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

using VoxelIndex = std::array<std::int64_t, 3>;

// One unit of the sparse grid: a homogeneous block or tile, or one voxel of a leaf, as the box
// of voxel indices [lo, hi) it covers (clipped to the grid).
struct GridUnit {
  enum Kind : std::uint8_t { Voxel = 0, Tile = 1, Block = 2 };
  Kind kind = Voxel;
  // Block: block id; tile: node id * 512 + slot; voxel: leaf id * 512 + bit.
  std::uint64_t index = 0;
  VoxelIndex lo{0, 0, 0}, hi{0, 0, 0};
  bool free = false;
  bool reached = false;
  std::uint64_t key() const { return (std::uint64_t{kind} << 62) | index; }
  std::size_t voxel_count() const {
    return static_cast<std::size_t>((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
  }
};

// A ray parameter interval [first, second].
using RayInterval = std::pair<double, double>;

class SparseFreeGrid {
 public:
  static constexpr std::int64_t kTile = 8;    // voxels per tile side
  static constexpr std::int64_t kBlock = 64;  // voxels per block side

  // Bytes per million active voxels (leaf voxels), for the memory budget's documentation: two
  // bits per voxel (free, reached) plus the leaf's tile coordinates.
  static constexpr double kBytesPerMillionActive = 1e6 / 512.0 * (128.0 + 24.0);

  SparseFreeGrid() = default;
  // Classifies the voxels of `box`: dims = ceil(extent / voxel_size) per axis, cells
  // extent / dims. Throws ParameterError(memory_key) naming the bytes needed when the grid
  // would need more than `memory_budget` bytes (checked before each large allocation). With a
  // deadline, stops early once it has passed: then deadline->hit() and the grid is not to be
  // used.
  SparseFreeGrid(const Mesh& mesh, const Aabb& box, double voxel_size, double free_distance,
                 std::size_t memory_budget, const char* memory_key, StopLatch* deadline = nullptr);

  const Aabb& box() const { return box_; }
  const VoxelIndex& dims() const { return dims_; }
  const Vec3& cell() const { return cell_; }
  double free_distance() const { return free_distance_; }
  std::size_t voxel_count() const {
    return static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]) *
           static_cast<std::size_t>(dims_[2]);
  }
  // Voxels inside leaves (within the grid): the ones classified one by one.
  std::size_t active_voxels() const { return active_voxels_; }
  std::size_t memory_bytes() const;
  std::size_t leaf_count() const { return leaves_.size(); }

  bool locate(const Vec3& p, VoxelIndex& out) const;  // false outside the box or not finite
  std::int64_t clamp_axis(int axis, double x) const;
  Vec3 centre(const VoxelIndex& v) const {
    return box_.min +
           cell_.cwiseProduct(Vec3(static_cast<double>(v[0]) + 0.5, static_cast<double>(v[1]) + 0.5,
                                   static_cast<double>(v[2]) + 0.5));
  }
  // World box of voxel indices [lo, hi).
  Aabb unit_box(const GridUnit& u) const;
  bool inside(const VoxelIndex& v) const {
    return v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[0] < dims_[0] && v[1] < dims_[1] &&
           v[2] < dims_[2];
  }

  // The unit holding voxel v (which must be inside).
  GridUnit unit_at(const VoxelIndex& v) const;
  bool voxel_free(const VoxelIndex& v) const { return unit_at(v).free; }
  bool voxel_reached(const VoxelIndex& v) const { return unit_at(v).reached; }

  // Flood fill (6-connected over the unit graph) from the given voxels (blocked ones are
  // ignored), adding to what is already reached. With a deadline, stops early once it has
  // passed (then deadline->hit() and the reach is incomplete).
  void flood(const std::vector<VoxelIndex>& seeds, StopLatch* deadline = nullptr);
  // Flood from every free voxel on the grid's six faces. `nearest` gets the centre of the free
  // face voxel nearest `anchor` (unchanged when there is none).
  void flood_from_boundary(const Vec3& anchor, std::optional<Vec3>& nearest,
                           StopLatch* deadline = nullptr);
  void clear_reach();

  // Counts (voxels): free in total, reached.
  std::size_t free_voxels() const;
  std::size_t reached_voxels() const;
  // Some voxel on the face `side` (0 = min, 1 = max) of `axis` is reached.
  bool face_reached(int axis, int side) const;

  // Every reached unit in a fixed order; leaf voxels come as groups of up to g^3 voxels
  // (g = group, a power of two <= 8): `f(unit, mask)` gets, for a leaf group, the first reached
  // voxel as the unit and the group's reached bits as an 8-word mask; for homogeneous units an
  // empty mask pointer.
  void for_each_reached(
      int group, const std::function<void(const GridUnit&, const std::uint64_t* mask)>& f) const;
  // Turns a homogeneous unit blocked, or clears the given bits of a leaf (unit.kind == Voxel:
  // the unit's leaf, index / 512). Not thread-safe.
  void block(const GridUnit& unit, const std::uint64_t* mask);

  // Appends the reached parts of the ray origin + t d, t in [ta, tb] (inside the box), to
  // `out`, merged with its last interval when they touch. With first_only, stops at the first.
  void walk(const Vec3& origin, const Vec3& direction, double ta, double tb,
            std::vector<RayInterval>& out, bool first_only) const;

  // Face-adjacent units of u (in a fixed order; a large unit may be listed more than once) and
  // for each a point on the face they share: the midpoint of the centres of one adjacent voxel
  // pair.
  void neighbours(const GridUnit& u, std::vector<std::pair<GridUnit, Vec3>>& out) const;

 private:
  static constexpr std::uint32_t kFree = 0xffffffffu;
  static constexpr std::uint32_t kBlocked = 0xfffffffeu;
  struct Node {
    std::array<std::uint32_t, 512> tile;  // kFree, kBlocked or a leaf id
    std::array<std::uint64_t, 8> reach;   // per slot: tile reached (a leaf: maybe; walk())
  };
  struct Leaf {
    std::array<std::uint64_t, 8> free;  // word z, bit x + 8 y
    std::array<std::uint64_t, 8> reach;
  };

  std::size_t block_id(const VoxelIndex& b) const {
    return static_cast<std::size_t>((b[2] * bdims_[1] + b[1]) * bdims_[0] + b[0]);
  }
  bool tile_inside(const VoxelIndex& t) const {
    return t[0] >= 0 && t[1] >= 0 && t[2] >= 0 && t[0] < tdims_[0] && t[1] < tdims_[1] &&
           t[2] < tdims_[2];
  }
  // Allocates and classifies the leaves; returns the bytes the grid needs (it stops, leaving
  // the grid unusable, once that exceeds the budget).
  double classify(const Mesh& mesh, double budget, StopLatch* deadline);
  // The unit walk() steps over at v (inside): its side in voxels (64, 8 or 1; aligned to it)
  // and whether it is reached. A block or leaf with no reached voxel comes whole (not reached).
  std::int64_t walk_unit(const VoxelIndex& v, bool& reached) const;
  void enter_tile(const VoxelIndex& t, int axis, int side, std::uint64_t face,
                  std::vector<std::uint64_t>& stack);
  void process(std::uint64_t item, std::vector<std::uint64_t>& stack);
  void run_stack(std::vector<std::uint64_t>& stack, StopLatch* deadline);
  void seed_voxel(const VoxelIndex& v, std::vector<std::uint64_t>& stack);

  Aabb box_;
  VoxelIndex dims_{0, 0, 0}, tdims_{0, 0, 0}, bdims_{0, 0, 0};
  Vec3 cell_ = Vec3::Zero();
  double free_distance_ = 0.0;
  std::size_t active_voxels_ = 0;
  std::vector<std::uint32_t> block_;       // per block: kFree, kBlocked or a node id
  std::vector<std::uint8_t> block_reach_;  // per block: a homogeneous free block is reached
  std::vector<Node> nodes_;
  std::vector<VoxelIndex> node_block_;  // block coordinates per node
  std::vector<Leaf> leaves_;
  std::vector<VoxelIndex> leaf_tile_;      // tile coordinates per leaf
  std::vector<std::uint8_t> leaf_queued_;  // flood bookkeeping
};

// Grows `reach` inside `free` (6-connected, within one leaf: word z, bit x + 8 y) until nothing
// changes.
void dilate_in_leaf(std::array<std::uint64_t, 8>& reach, const std::array<std::uint64_t, 8>& free);

// Squared distance from p to the closed triangle (a, b, c).
double point_triangle_distance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace sightline
