#include "render/plan_picture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace sightline::render {
namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// The guards in the order the path visits them (the tour), or in guard order when the plan
// was not connected into a path.
std::vector<Vec3> guards_in_tour_order(const Plan& plan) {
  const auto& guards = plan.guards.guards;
  std::vector<Vec3> out;
  if (plan.tour.size() == guards.size()) {
    for (auto id : plan.tour) out.push_back(guards[id].position);
  } else {
    for (const auto& g : guards) out.push_back(g.position);
  }
  return out;
}

}  // namespace

ColourBy parse_colour_by(std::string_view name) {
  if (name == "coverage") return ColourBy::Coverage;
  if (name == "count") return ColourBy::Count;
  throw ParameterError("--colour-by", "'" + std::string(name) + "' is not one of coverage, count");
}

std::vector<CoverageState> triangle_states(const Mesh& mesh, const Plan& plan) {
  const auto& patches = plan.patches.patches;
  const auto& covered = plan.guards.covered;
  const auto& unreachable = plan.guards.unreachable;
  // Patches per state for each triangle: [seen, not seen, unreachable].
  std::vector<std::array<std::uint32_t, 3>> tally(mesh.triangle_count(), {0, 0, 0});
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const bool seen = i < covered.size() && covered[i];
    const bool unreach = !seen && i < unreachable.size() && unreachable[i];
    ++tally[patches[i].triangle][seen ? 0 : unreach ? 2 : 1];
  }
  std::vector<CoverageState> out(mesh.triangle_count(), CoverageState::NotSeen);
  for (std::size_t t = 0; t < tally.size(); ++t) {
    const auto& c = tally[t];
    // Ties favour the worse state: not seen, then unreachable, then seen.
    if (c[1] >= c[0] && c[1] >= c[2]) out[t] = CoverageState::NotSeen;
    else if (c[2] >= c[0]) out[t] = CoverageState::Unreachable;
    else out[t] = CoverageState::Seen;
  }
  return out;
}

std::vector<std::size_t> triangle_guard_counts(const Mesh& mesh, const Plan& plan) {
  const auto& patches = plan.patches.patches;
  std::vector<std::size_t> per_patch(patches.size(), 0);
  for (const auto& g : plan.guards.guards)
    for (auto id : g.seen) ++per_patch[id];
  std::vector<std::size_t> sum(mesh.triangle_count(), 0), n(mesh.triangle_count(), 0);
  for (std::size_t i = 0; i < patches.size(); ++i) {
    sum[patches[i].triangle] += per_patch[i];
    ++n[patches[i].triangle];
  }
  std::vector<std::size_t> out(mesh.triangle_count(), 0);
  // Integer rounding (sum / n to nearest, halves up) keeps the result exact and portable.
  for (std::size_t t = 0; t < out.size(); ++t) out[t] = n[t] ? (2 * sum[t] + n[t]) / (2 * n[t]) : 0;
  return out;
}

std::string caption_title(const Mesh& mesh, const std::string& title, const std::string& view) {
  return title + "   (" + view + " view, " + std::to_string(mesh.triangle_count()) + " triangles)";
}

RenderScene plan_scene(const Mesh& mesh, const Plan& plan, const std::string& title,
                       ColourBy colour_by, const std::string& view) {
  RenderScene scene;
  scene.mesh = &mesh;
  const std::vector<CoverageState> states = triangle_states(mesh, plan);
  if (colour_by == ColourBy::Coverage) {
    scene.triangle_colours = colours_for_coverage(states);
    scene.legend = coverage_legend();
  } else {
    const std::vector<std::size_t> counts = triangle_guard_counts(mesh, plan);
    const std::size_t max_count =
        std::max<std::size_t>(1, counts.empty() ? 1 : *std::max_element(counts.begin(), counts.end()));
    scene.triangle_colours.resize(counts.size());
    for (std::size_t t = 0; t < counts.size(); ++t) {
      // Unreachable surface keeps its own colour: "no guard can see it" differs from "none does".
      scene.triangle_colours[t] = states[t] == CoverageState::Unreachable
                                      ? coverage_colour(CoverageState::Unreachable)
                                      : guard_count_colour(counts[t], max_count);
    }
    scene.legend.push_back({guard_count_colour(1, max_count), "seen by 1 guard"});
    if (max_count > 2) {
      const std::size_t mid = (1 + max_count) / 2;
      scene.legend.push_back({guard_count_colour(mid, max_count),
                              "seen by " + std::to_string(mid) + " guards"});
    }
    if (max_count > 1) {
      scene.legend.push_back({guard_count_colour(max_count, max_count),
                              "seen by " + std::to_string(max_count) + " guards"});
    }
    scene.legend.push_back({coverage_colour(CoverageState::NotSeen), "not seen"});
    scene.legend.push_back({coverage_colour(CoverageState::Unreachable), "unreachable"});
  }
  scene.path = plan.path;
  scene.guards = guards_in_tour_order(plan);
  if (!plan.path.empty()) scene.start = plan.start;

  scene.caption.push_back(caption_title(mesh, title, view));
  std::string line = "coverage " + format("%.1f", 100.0 * plan.guards.fraction()) +
                     " % of surface, " +
                     format("%.1f", 100.0 * plan.guards.fraction_of_reachable()) +
                     " % of reachable   guards " + std::to_string(plan.guards.guards.size());
  if (!plan.unreachable_guards.empty()) {
    line += " (+" + std::to_string(plan.unreachable_guards.size()) + " unreachable)";
  }
  if (!plan.path.empty()) {
    line += "   path " + format("%.2f", plan.path_length) + " m" + (plan.closed ? " (closed)" : "");
  }
  scene.caption.push_back(line);
  return scene;
}

}  // namespace sightline::render
