#pragma once
// A dense voxel bitset over an axis-aligned box: one bit per voxel, rows of voxels along x
// packed into 64-bit words (so runs along x are scanned a word at a time). Voxels are boxes of
// size cell() = box extent / dims, so the grid covers the box exactly.
//
// Dense, not sparse (OpenVDB): the workspace is one box around the model and the grid is
// bounded by a voxel budget, so the whole grid is a few megabytes; a dense bitset needs no
// library, gives O(1) lookups without locks from any number of threads, and word-wide scans
// for the flood fill.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/math.hpp"

namespace sightline {

using VoxelIndex = std::array<std::int64_t, 3>;

class VoxelGrid {
 public:
  VoxelGrid() = default;
  // All voxels clear. Requires a non-empty box and dims >= 1 on each axis.
  VoxelGrid(const Aabb& box, const VoxelIndex& dims);

  const Aabb& box() const { return box_; }
  const VoxelIndex& dims() const { return dims_; }
  const Vec3& cell() const { return cell_; }
  std::size_t voxel_count() const {
    return static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  }
  double voxel_volume() const { return cell_.prod(); }

  bool inside(const VoxelIndex& v) const {
    return v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[0] < dims_[0] && v[1] < dims_[1] &&
           v[2] < dims_[2];
  }
  // The voxel containing p (points on the box's max faces belong to the last voxel); false
  // when p is outside the box or not finite.
  bool locate(const Vec3& p, VoxelIndex& out) const;
  // Voxel index along one axis of coordinate x, clamped to [0, dims - 1].
  std::int64_t clamp_axis(int axis, double x) const;
  Vec3 centre(const VoxelIndex& v) const {
    return box_.min + cell_.cwiseProduct(Vec3(static_cast<double>(v[0]) + 0.5,
                                              static_cast<double>(v[1]) + 0.5,
                                              static_cast<double>(v[2]) + 0.5));
  }

  bool test(const VoxelIndex& v) const {
    const std::size_t w = word(v[1], v[2]) + static_cast<std::size_t>(v[0] >> 6);
    return (bits_[w] >> (v[0] & 63)) & 1u;
  }
  void set(const VoxelIndex& v) {
    bits_[word(v[1], v[2]) + static_cast<std::size_t>(v[0] >> 6)] |= bit(v[0]);
  }
  // set() and test() that may run concurrently with other set_atomic() calls.
  void set_atomic(const VoxelIndex& v);
  bool test_atomic(const VoxelIndex& v) const;
  std::size_t count() const;

  // Row access for word-wide scans: the words of row (y, z), bit x of the row at word x / 64.
  std::size_t row_words() const { return row_words_; }
  std::size_t word(std::int64_t y, std::int64_t z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(y)) * row_words_;
  }
  std::vector<std::uint64_t>& words() { return bits_; }
  const std::vector<std::uint64_t>& words() const { return bits_; }

 private:
  static std::uint64_t bit(std::int64_t x) { return std::uint64_t{1} << (x & 63); }

  Aabb box_;
  VoxelIndex dims_{0, 0, 0};
  Vec3 cell_ = Vec3::Zero();
  std::size_t row_words_ = 0;
  std::vector<std::uint64_t> bits_;
};

}  // namespace sightline
