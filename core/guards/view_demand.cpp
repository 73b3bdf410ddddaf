#include "core/guards/view_demand.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace sightline {

void MultiViewRule::validate() const {
  if (views < 1) throw ParameterError("views_per_point", "must be at least 1");
  if (!(angle_lo_deg >= 0.0) || !(angle_hi_deg <= 180.0) || !(angle_lo_deg <= angle_hi_deg)) {
    throw ParameterError("triangulation_angle", "needs 0 <= LO <= HI <= 180 degrees (got " +
                                                    std::to_string(angle_lo_deg) + "," +
                                                    std::to_string(angle_hi_deg) + ")");
  }
}

void MultiViewRule::prepare() {
  cos_lo_ = std::cos(deg_to_rad(angle_lo_deg));
  cos_hi_ = std::cos(deg_to_rad(angle_hi_deg));
}

bool meets_rule(const MultiViewRule& given, std::span<const Vec3> directions) {
  if (directions.size() < given.views) return false;
  if (!given.multiview()) return true;
  MultiViewRule rule = given;
  rule.prepare();
  for (std::size_t a = 0; a < directions.size(); ++a)
    for (std::size_t b = a + 1; b < directions.size(); ++b)
      if (rule.pair_ok(directions[a], directions[b])) return true;
  return false;
}

ViewDemand::ViewDemand(const MultiViewRule& rule, std::span<const Vec3> centres)
    : rule_(rule),
      centres_(centres),
      dirs_(centres.size()),
      paired_(centres.size(), 0),
      progress_(centres.size(), 0) {
  rule_.prepare();
}

Vec3 ViewDemand::direction(std::uint32_t id, const Vec3& position) const {
  const Vec3 d = position - centres_[id];
  const double len = d.norm();
  return len > 0 ? Vec3(d / len) : Vec3::UnitZ();
}

std::size_t ViewDemand::gain(std::uint32_t id, const Vec3& position) const {
  if (met(id)) return 0;
  std::size_t g = dirs_[id].size() < rule_.views ? 1 : 0;
  if (rule_.multiview() && !paired_[id]) {
    const Vec3 d = direction(id, position);
    for (const Vec3& e : dirs_[id]) {
      if (rule_.pair_ok(d, e)) {
        ++g;
        break;
      }
    }
  }
  return g;
}

std::size_t ViewDemand::add(std::uint32_t id, const Vec3& position) {
  const std::size_t before = progress_[id];
  const Vec3 d = direction(id, position);
  if (rule_.multiview() && !paired_[id]) {
    for (const Vec3& e : dirs_[id]) {
      if (rule_.pair_ok(d, e)) {
        paired_[id] = 1;
        break;
      }
    }
  }
  // Directions past the demand are kept: a later view may pair with any of them.
  dirs_[id].push_back(d);
  progress_[id] = static_cast<std::uint32_t>(std::min(dirs_[id].size(), rule_.views) + paired_[id]);
  return progress_[id] - before;
}

ViewCoverage tally_views(const MultiViewRule& rule, std::span<const Vec3> centres,
                         std::span<const double> area, std::span<const Vec3> positions,
                         std::span<const std::span<const std::uint32_t>> seen) {
  ViewCoverage out;
  out.rule = rule;
  out.rule.prepare();
  const std::size_t n = centres.size();
  std::vector<std::vector<Vec3>> dirs(n);
  for (std::size_t g = 0; g < seen.size(); ++g) {
    for (auto id : seen[g]) {
      const Vec3 d = positions[g] - centres[id];
      const double len = d.norm();
      dirs[id].push_back(len > 0 ? Vec3(d / len) : Vec3::UnitZ());
    }
  }
  out.met.assign(n, 0);
  out.count.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    out.total_area += area[i];
    const std::size_t c = dirs[i].size();
    out.count[i] = static_cast<std::uint32_t>(c);
    out.histogram[std::min(c, ViewCoverage::kBins - 1)] += area[i];
    if (c > 0) out.single_view_area += area[i];
    if (meets_rule(out.rule, dirs[i])) {
      out.met[i] = 1;
      out.met_area += area[i];
    }
  }
  return out;
}

}  // namespace sightline
