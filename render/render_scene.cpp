#include "render/render_scene.hpp"

namespace sightline::render {

std::vector<Rgb> colours_for_coverage(const std::vector<CoverageState>& states) {
  std::vector<Rgb> out;
  out.reserve(states.size());
  for (const auto s : states) out.push_back(coverage_colour(s));
  return out;
}

std::vector<LegendEntry> coverage_legend() {
  return {{coverage_colour(CoverageState::Seen), "seen"},
          {coverage_colour(CoverageState::NotSeen), "not seen"},
          {coverage_colour(CoverageState::Unreachable), "unreachable"}};
}

}  // namespace sightline::render
