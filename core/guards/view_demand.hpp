#pragma once
// Photogrammetry coverage: a surface patch is covered when at least K guards see it (each under
// every single-view constraint: range, incidence, frustum, occlusion) and, for K >= 2, two of
// them subtend an angle in [lo, hi] at the patch (wide enough to triangulate, narrow enough to
// match; Smith et al., SIGGRAPH Asia 2018, count a pair between about 11 and 45 degrees).
//
// A patch's demand is K views plus, for K >= 2, one good pair: K + 1 units. Its progress is
// min(views, K) + (a good pair exists), so a view that only pairs well with one already taken
// still meets demand on a patch seen K times from one side. The loop scores a candidate by the
// area-weighted progress it adds (core/guards/multiview_demand.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.hpp"

namespace sightline {

struct MultiViewRule {
  std::size_t views = 1;       // K, guards that must see each point; 1 = single coverage
  double angle_lo_deg = 10.0;  // the pair's angle at the point, degrees, used when K >= 2
  double angle_hi_deg = 45.0;

  bool multiview() const { return views >= 2; }
  // Demand units of one patch: K views, plus a pair when K >= 2.
  std::size_t units() const { return multiview() ? views + 1 : 1; }
  // Throws ParameterError naming views_per_point or triangulation_angle.
  void validate() const;
  // Do unit view directions a and b (patch to viewpoint) subtend an angle in [lo, hi]?
  // Precondition: prepare() since the angles were last set.
  bool pair_ok(const Vec3& a, const Vec3& b) const {
    const double c = a.dot(b);
    return c <= cos_lo_ + 1e-12 && c >= cos_hi_ - 1e-12;
  }
  // Caches the angles' cosines for pair_ok (ViewDemand, meets_rule and tally_views call it).
  void prepare();

 private:
  double cos_lo_ = 0.984807753012208;  // cos 10 deg
  double cos_hi_ = 0.707106781186548;  // cos 45 deg
};

// The views of every patch taken so far, as unit directions from the patch centre to the
// viewpoint, and each patch's progress towards its demand.
class ViewDemand {
 public:
  ViewDemand(const MultiViewRule& rule, std::span<const Vec3> centres);

  const MultiViewRule& rule() const { return rule_; }
  std::size_t progress(std::uint32_t id) const { return progress_[id]; }
  bool met(std::uint32_t id) const { return progress_[id] >= rule_.units(); }
  std::size_t views(std::uint32_t id) const { return dirs_[id].size(); }
  // Units a view from `position` would add to patch id (0, 1 or 2), when it sees the patch.
  std::size_t gain(std::uint32_t id, const Vec3& position) const;
  // Records a view from `position` seeing patch id; returns the units it added.
  std::size_t add(std::uint32_t id, const Vec3& position);

 private:
  Vec3 direction(std::uint32_t id, const Vec3& position) const;
  MultiViewRule rule_;
  std::span<const Vec3> centres_;
  std::vector<std::vector<Vec3>> dirs_;
  std::vector<std::uint8_t> paired_;
  std::vector<std::uint32_t> progress_;
};

// Views-per-point coverage of a set of guards. Histogram bins: 0, 1, ..., 9 and >= 10 views.
struct ViewCoverage {
  static constexpr std::size_t kBins = 11;
  MultiViewRule rule;
  double total_area = 0.0;
  double met_area = 0.0;          // area meeting the rule (K views and, K >= 2, a good pair)
  double single_view_area = 0.0;  // area seen by at least one guard
  std::array<double, kBins> histogram{};  // area by number of guards seeing it
  std::vector<std::uint8_t> met;          // per patch
  std::vector<std::uint32_t> count;       // per patch: guards seeing it
  double fraction() const { return total_area > 0 ? met_area / total_area : 0.0; }
  double single_view_fraction() const {
    return total_area > 0 ? single_view_area / total_area : 0.0;
  }
};

// Does a point with these view directions (unit, point to viewpoint) meet the rule?
bool meets_rule(const MultiViewRule& rule, std::span<const Vec3> directions);

// The coverage of guards at `positions` whose visible sets (patch ids, ascending) are `seen`.
ViewCoverage tally_views(const MultiViewRule& rule, std::span<const Vec3> centres,
                         std::span<const double> area, std::span<const Vec3> positions,
                         std::span<const std::span<const std::uint32_t>> seen);

}  // namespace sightline
