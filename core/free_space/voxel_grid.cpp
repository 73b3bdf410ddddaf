#include "core/free_space/voxel_grid.hpp"

#include <atomic>
#include <bit>

namespace sightline {

VoxelGrid::VoxelGrid(const Aabb& box, const VoxelIndex& dims) : box_(box), dims_(dims) {
  for (int i = 0; i < 3; ++i) cell_[i] = box.extent()[i] / static_cast<double>(dims[i]);
  row_words_ = static_cast<std::size_t>((dims[0] + 63) / 64);
  bits_.assign(row_words_ * static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(dims[2]),
               0);
}

std::int64_t VoxelGrid::clamp_axis(int axis, double x) const {
  const double f = std::floor((x - box_.min[axis]) / cell_[axis]);
  if (!(f >= 0.0)) return 0;  // also NaN
  return std::min<std::int64_t>(dims_[axis] - 1, static_cast<std::int64_t>(
                                                     std::min(f, 9.0e18)));
}

bool VoxelGrid::locate(const Vec3& p, VoxelIndex& out) const {
  if (!p.allFinite() || !box_.contains(p)) return false;
  for (int i = 0; i < 3; ++i) out[i] = clamp_axis(i, p[i]);
  return true;
}

void VoxelGrid::set_atomic(const VoxelIndex& v) {
  std::atomic_ref<std::uint64_t> w(bits_[word(v[1], v[2]) + static_cast<std::size_t>(v[0] >> 6)]);
  w.fetch_or(bit(v[0]), std::memory_order_relaxed);
}

bool VoxelGrid::test_atomic(const VoxelIndex& v) const {
  // atomic_ref needs a mutable object; the load does not write.
  auto& word_ref =
      const_cast<std::uint64_t&>(bits_[word(v[1], v[2]) + static_cast<std::size_t>(v[0] >> 6)]);
  return (std::atomic_ref<std::uint64_t>(word_ref).load(std::memory_order_relaxed) >> (v[0] & 63)) &
         1u;
}

std::size_t VoxelGrid::count() const {
  std::size_t n = 0;
  for (auto w : bits_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

}  // namespace sightline
