#pragma once
// Planar visibility: which boundary pieces a viewpoint sees under the sensor's constraints.
// Piece i (midpoint c, inward normal n) is seen from v when
//   min_range <= |v - c| <= max_range,
//   the angle between (v - c) and n is at most max_incidence (n.(v - c) > 0 strictly, so a
//   wall is never seen edge-on), and
//   the sight line [c, v] stays in the closed free region (exact test, core/planar/segment_grid.hpp;
//   grazing a reflex vertex does not block).
// With a sector (core/planar/sector.hpp), the direction c - v must also be in view; the
// sector is tested before the sight line, so pieces outside it cost no walk.
// SensorConstraints::two_sided is ignored: every planar wall has exactly one free side.
// Range and incidence are culled first (with a range limit, only pieces in nearby cells of a
// bucket grid are touched); one exact sight-line walk per surviving piece.
#include <cstdint>
#include <span>
#include <vector>

#include "core/planar/pieces.hpp"
#include "core/planar/scene.hpp"
#include "core/planar/sector.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline {

class PlanarVisibility {
 public:
  // The scene and pieces must outlive the kernel. Validates the constraints.
  PlanarVisibility(const PlanarScene& scene, const PlanarPieceSet& pieces,
                   const SensorConstraints& constraints);

  // Range and incidence only: could v see piece id if nothing were in the way?
  bool within_constraints(std::uint32_t id, const Vec2& v) const;
  // The full test, occlusion included (and the sector, if given).
  bool sees(const Vec2& v, std::uint32_t id, const SectorView* view = nullptr) const;
  // Replaces `seen` with the ids (ascending) of the pieces seen from v; pieces with
  // skip[id] != 0, or outside `view` when given, are neither tested nor returned. `tests`, if
  // given, is increased by the number of sight lines walked.
  void visible_from(const Vec2& v, std::vector<std::uint32_t>& seen,
                    std::span<const std::uint8_t> skip = {}, std::size_t* tests = nullptr,
                    const SectorView* view = nullptr) const;
  // Length of the pieces seen from v that are not skipped, metres.
  double visible_length(const Vec2& v, std::span<const std::uint8_t> skip = {}) const;

  const PlanarScene& scene() const { return scene_; }
  const PlanarPieceSet& pieces() const { return pieces_; }
  const SensorConstraints& constraints() const { return constraints_; }

 private:
  const PlanarScene& scene_;
  const PlanarPieceSet& pieces_;
  SensorConstraints constraints_;
  double cos_limit_ = 0.0;
  // Bucket grid of piece midpoints, used only when the range prunes anything.
  bool bucketed_ = false;
  Vec2 origin_{0, 0};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_, ids_;
};

}  // namespace sightline
