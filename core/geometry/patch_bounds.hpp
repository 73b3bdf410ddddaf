#pragma once
// Bounding volumes over runs of consecutive patches (patches are Morton-sorted, so a run is
// spatially compact): a sphere around their centres and a cone around their normals. They let
// the visibility kernel decide for a whole run at once that no patch, or every patch, passes
// the range and incidence limits — a two-level spatial index, without trigonometry per query.
#include <cstdint>
#include <vector>

#include "core/geometry/patches.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline {

enum class BoundVerdict : std::uint8_t { None, Some, All };

class PatchBounds {
 public:
  // Bounds over runs of `run` patches [first, first + run). `slack` (metres) is added to every
  // radius to cover round-off.
  PatchBounds(const PatchSet& patches, std::size_t first, std::size_t count, std::size_t run,
              const SensorConstraints& sensor, double slack);

  std::size_t size() const { return runs_.size(); }
  // The verdict for run r seen from v: None / All are proven (All with a margin far above
  // round-off); Some means the patches must be tested one by one.
  BoundVerdict classify(std::size_t r, const Vec3& v) const;

 private:
  struct Run {
    Vec3 centre;
    double radius;
    Vec3 axis;  // unit mean normal
    // For the incidence limit L and cone half-angle a: the angles L + a (may pass) and
    // L - a - margin (all pass), as cos / sin, and whether each is beyond its range.
    double cos_may, sin_may, cos_all, sin_all;
    bool may_always;  // L + a >= pi/2 + ... : no incidence rejection possible
    bool all_never;   // L - a - margin < 0: never proven all
  };
  bool side_may(const Run& run, double cos_to_axis, double sin_beta, double cos_beta) const;
  bool side_all(const Run& run, double cos_to_axis, double sin_beta, double cos_beta) const;

  std::vector<Run> runs_;
  SensorConstraints sensor_;
};

}  // namespace sightline
