#pragma once
// Spatial index over patch centres (a k-d tree), so range-limited queries touch only the
// patches within range.
#include <cstdint>
#include <memory>
#include <vector>

#include "core/patches.hpp"

namespace sightline {

class PatchIndex {
 public:
  explicit PatchIndex(const PatchSet& patches);
  ~PatchIndex();
  PatchIndex(const PatchIndex&) = delete;
  PatchIndex& operator=(const PatchIndex&) = delete;

  // Replaces `out` with the ids of patches whose centre lies within `radius` of p (any order).
  void within(const Vec3& p, double radius, std::vector<std::uint32_t>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline
