#include "core/free_space/flood_fill.hpp"

#include <bit>

namespace sightline {
namespace {

// Word-wide scans along one row of voxels (x), where a voxel is closed when blocked, already
// filled, or past the row's end (padding bits of the last word).
class RowScanner {
 public:
  RowScanner(const VoxelGrid& blocked, VoxelGrid& filled)
      : b_(blocked.words()), f_(filled.words()), nx_(blocked.dims()[0]),
        words_(blocked.row_words()) {
    const int tail = static_cast<int>(nx_ % 64);
    pad_ = tail ? ~((std::uint64_t{1} << tail) - 1) : 0;
  }

  std::uint64_t closed(std::size_t row, std::size_t w) const {
    std::uint64_t c = b_[row + w] | f_[row + w];
    if (w + 1 == words_) c |= pad_;
    return c;
  }
  bool is_closed(std::size_t row, std::int64_t x) const {
    return (closed(row, static_cast<std::size_t>(x >> 6)) >> (x & 63)) & 1u;
  }
  // First open x in [x, end), or end.
  std::int64_t next_open(std::size_t row, std::int64_t x, std::int64_t end) const {
    while (x < end) {
      const auto w = static_cast<std::size_t>(x >> 6);
      const std::uint64_t open = ~closed(row, w) & (~std::uint64_t{0} << (x & 63));
      if (open) return std::min(end, static_cast<std::int64_t>(w * 64) + std::countr_zero(open));
      x = static_cast<std::int64_t>(w + 1) * 64;
    }
    return end;
  }
  // First closed x >= x (the padding guarantees one at or before nx).
  std::int64_t next_closed(std::size_t row, std::int64_t x) const {
    while (x < nx_) {
      const auto w = static_cast<std::size_t>(x >> 6);
      const std::uint64_t c = closed(row, w) & (~std::uint64_t{0} << (x & 63));
      if (c) return std::min(nx_, static_cast<std::int64_t>(w * 64) + std::countr_zero(c));
      x = static_cast<std::int64_t>(w + 1) * 64;
    }
    return nx_;
  }
  // Last closed x' < x, or -1.
  std::int64_t prev_closed(std::size_t row, std::int64_t x) const {
    while (x > 0) {
      const std::int64_t last = x - 1;
      const auto w = static_cast<std::size_t>(last >> 6);
      const int b = static_cast<int>(last & 63);
      const std::uint64_t mask = b == 63 ? ~std::uint64_t{0} : ((std::uint64_t{1} << (b + 1)) - 1);
      const std::uint64_t c = closed(row, w) & mask;
      if (c) return static_cast<std::int64_t>(w * 64) + 63 - std::countl_zero(c);
      x = static_cast<std::int64_t>(w) * 64;
    }
    return -1;
  }
  void fill(std::size_t row, std::int64_t x0, std::int64_t x1) {  // [x0, x1)
    for (std::int64_t x = x0; x < x1;) {
      const auto w = static_cast<std::size_t>(x >> 6);
      const int lo = static_cast<int>(x & 63);
      const int hi = static_cast<int>(std::min<std::int64_t>(64, x1 - static_cast<std::int64_t>(w) * 64));
      const std::uint64_t upto = hi == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << hi) - 1);
      f_[row + w] |= upto & (~std::uint64_t{0} << lo);
      x = static_cast<std::int64_t>(w + 1) * 64;
    }
  }

 private:
  const std::vector<std::uint64_t>& b_;
  std::vector<std::uint64_t>& f_;
  std::int64_t nx_;
  std::size_t words_;
  std::uint64_t pad_ = 0;
};

// Seeds popped between deadline checks (each costs at most a word scan of five rows).
constexpr std::size_t kPopsPerCheck = 4096;

}  // namespace

VoxelGrid flood_fill(const VoxelGrid& blocked, const std::vector<VoxelIndex>& seeds,
                     DeadlineLatch* deadline) {
  VoxelGrid filled(blocked.box(), blocked.dims());
  RowScanner scan(blocked, filled);
  const VoxelIndex& n = blocked.dims();
  std::vector<VoxelIndex> stack;
  stack.reserve(seeds.size() + static_cast<std::size_t>(4 * n[1] + 4 * n[2]));
  for (const auto& s : seeds)
    if (blocked.inside(s)) stack.push_back(s);
  for (std::size_t pops = 0; !stack.empty(); ++pops) {
    if (deadline && pops % kPopsPerCheck == 0 && deadline->expired()) break;
    const VoxelIndex v = stack.back();
    stack.pop_back();
    const std::size_t row = blocked.word(v[1], v[2]);
    if (scan.is_closed(row, v[0])) continue;
    const std::int64_t x0 = scan.prev_closed(row, v[0]) + 1;
    const std::int64_t x1 = scan.next_closed(row, v[0]);
    scan.fill(row, x0, x1);
    // Seed every open run of the four neighbouring rows under [x0, x1).
    const std::int64_t nb[4][2] = {{v[1] - 1, v[2]}, {v[1] + 1, v[2]}, {v[1], v[2] - 1},
                                   {v[1], v[2] + 1}};
    for (const auto& [y, z] : nb) {
      if (y < 0 || z < 0 || y >= n[1] || z >= n[2]) continue;
      const std::size_t r = blocked.word(y, z);
      for (std::int64_t x = scan.next_open(r, x0, x1); x < x1; x = scan.next_open(r, x, x1)) {
        stack.push_back({x, y, z});
        x = scan.next_closed(r, x);
      }
    }
  }
  return filled;
}

}  // namespace sightline
