#pragma once
// The ids still open in a covering loop (not yet guarded, not given up on), with O(1) removal
// by swapping with the last. The order depends only on the sequence of removals, so drawing
// "a random open id" by index is deterministic for a seed.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline {

class OpenIdSet {
 public:
  explicit OpenIdSet(std::size_t n) : ids_(n), pos_(n) {
    for (std::size_t i = 0; i < n; ++i) ids_[i] = pos_[i] = static_cast<std::uint32_t>(i);
  }
  bool empty() const { return ids_.empty(); }
  std::size_t size() const { return ids_.size(); }
  std::uint32_t at(std::size_t i) const { return ids_[i]; }
  // Removing an id that is not (or no longer) open does nothing.
  void remove(std::uint32_t id) {
    const std::uint32_t p = pos_[id];
    if (p == kGone) return;
    const std::uint32_t last = ids_.back();
    ids_[p] = last;
    pos_[last] = p;
    ids_.pop_back();
    pos_[id] = kGone;
  }

 private:
  static constexpr std::uint32_t kGone = UINT32_MAX;
  std::vector<std::uint32_t> ids_;
  std::vector<std::uint32_t> pos_;
};

}  // namespace sightline
