#pragma once
// A set of element ids (surface patches, planar wall pieces) to leave out of visibility queries
// (e.g. those already guarded), with a count of members per run of `kRun` consecutive ids, so
// that queries skip a fully masked run without looking at its elements. Coverage in a covering
// loop grows to nearly all elements, and then almost every run is skipped whole. Kept beside
// the other generic helpers so geometry/ and guards/ can both use it.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline {

class PatchMask {
 public:
  static constexpr std::size_t kRun = 64;  // equals the visibility kernel's fine run length

  explicit PatchMask(std::size_t patches)
      : bits_(patches, 0), run_count_((patches + kRun - 1) / kRun, 0) {}

  bool test(std::size_t id) const { return bits_[id] != 0; }
  void set(std::size_t id) {
    if (bits_[id]) return;
    bits_[id] = 1;
    ++run_count_[id / kRun];
  }
  // Every patch of run r (patches [r*kRun, (r+1)*kRun) clipped to the size) is in the mask.
  bool run_full(std::size_t r) const {
    const std::size_t len = std::min(kRun, bits_.size() - r * kRun);
    return run_count_[r] == len;
  }
  const std::vector<std::uint8_t>& bits() const { return bits_; }
  std::size_t size() const { return bits_.size(); }

 private:
  std::vector<std::uint8_t> bits_;
  std::vector<std::uint32_t> run_count_;
};

}  // namespace sightline
