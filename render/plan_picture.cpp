#include "render/plan_picture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>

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
  throw ParameterError("colour_by", "'" + std::string(name) + "' is not one of coverage, count");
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
    for (auto t : plan.patches.triangles_of(i)) ++tally[t][seen ? 0 : unreach ? 2 : 1];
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
    for (auto t : plan.patches.triangles_of(i)) sum[t] += per_patch[i], ++n[t];
  }
  std::vector<std::size_t> out(mesh.triangle_count(), 0);
  // Integer rounding (sum / n to nearest, halves up) keeps the result exact and portable.
  for (std::size_t t = 0; t < out.size(); ++t) out[t] = n[t] ? (2 * sum[t] + n[t]) / (2 * n[t]) : 0;
  return out;
}

std::string caption_title(const Mesh& mesh, const std::string& title, const std::string& view) {
  return title + "   (" + view + " view, " + std::to_string(mesh.triangle_count()) + " triangles)";
}

namespace {

// Appends the piece of triangle t (as make_patches() cut it, `pieces`) of each patch in `ids`,
// coloured. Pieces come from one bisection, so neighbouring pieces share bit-identical corners.
void append_patches(const Mesh& mesh, std::size_t t, const std::vector<std::array<Vec3, 3>>& pieces,
                    const std::vector<Patch>& patches, std::span<const std::uint32_t> ids,
                    const std::vector<Rgb>& colour, Mesh& out, std::vector<Rgb>& out_colours,
                    std::vector<std::uint32_t>& out_patches) {
  for (const auto id : ids) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (const Vec3& corner : pieces[patches[id].piece]) out.vertices.push_back(corner);
    out.triangles.push_back({base, base + 1, base + 2});
    out.normals.push_back(mesh.normals[t]);
    out_colours.push_back(colour[id]);
    out_patches.push_back(id);
  }
}

}  // namespace

PlanPicture::PlanPicture(const Mesh& mesh, const Plan& plan, const std::string& title,
                         ColourBy colour_by, const std::string& view,
                         std::size_t max_drawn_triangles) {
  const auto& patches = plan.patches.patches;
  const auto& covered = plan.guards.covered;
  const auto& unreachable = plan.guards.unreachable;
  const std::size_t nt = mesh.triangle_count();

  // Every patch's colour.
  std::vector<std::size_t> count(patches.size(), 0);
  for (const auto& g : plan.guards.guards)
    for (auto id : g.seen) ++count[id];
  const std::size_t max_count =
      std::max<std::size_t>(1, count.empty() ? 1 : *std::max_element(count.begin(), count.end()));
  std::vector<Rgb> colour(patches.size());
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const bool seen = i < covered.size() && covered[i];
    const CoverageState state = seen ? CoverageState::Seen
                                : (i < unreachable.size() && unreachable[i]) ? CoverageState::Unreachable
                                                                             : CoverageState::NotSeen;
    // Unreachable surface keeps its own colour in the heat map too: "no guard can see it"
    // differs from "no chosen guard does".
    colour[i] = colour_by == ColourBy::Coverage || state == CoverageState::Unreachable
                    ? coverage_colour(state)
                    : guard_count_colour(count[i], max_count);
  }

  // Patch ids grouped by the triangles they cover (ascending within each), by counting sort:
  // a split triangle has its pieces' patches, any other the one patch covering it whole (a
  // shared patch's members each draw whole in its colour).
  std::vector<std::uint32_t> first(nt + 1, 0);
  for (std::size_t i = 0; i < patches.size(); ++i)
    for (auto t : plan.patches.triangles_of(i)) ++first[t + 1];
  for (std::size_t t = 0; t < nt; ++t) first[t + 1] += first[t];
  std::vector<std::uint32_t> ids(first[nt]);
  {
    std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < patches.size(); ++i)
      for (auto t : plan.patches.triangles_of(i)) ids[next[t]++] = static_cast<std::uint32_t>(i);
  }

  // Fallback colours for mixed triangles beyond the budget.
  const std::vector<CoverageState> states = triangle_states(mesh, plan);
  const std::vector<std::size_t> mean_counts =
      colour_by == ColourBy::Count ? triangle_guard_counts(mesh, plan) : std::vector<std::size_t>{};

  surface_.vertices = mesh.vertices;
  surface_.bbox = mesh.bbox;
  surface_.triangles.reserve(nt);
  surface_.normals.reserve(nt);
  scene.triangle_colours.reserve(nt);
  triangle_patch.reserve(nt);
  std::size_t budget = max_drawn_triangles > nt ? max_drawn_triangles - nt : 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::span<const std::uint32_t> own(ids.data() + first[t], first[t + 1] - first[t]);
    const bool uniform = std::all_of(own.begin(), own.end(),
                                     [&](std::uint32_t id) { return colour[id] == colour[own[0]]; });
    if (!own.empty() && !uniform && own.size() - 1 <= budget) {
      const auto pieces = triangle_pieces(mesh, t, plan.patches.patch_size);
      if (pieces.size() == own.size()) {
        budget -= own.size() - 1;
        ++split_triangles;
        append_patches(mesh, t, pieces, patches, own, colour, surface_, scene.triangle_colours,
                       triangle_patch);
        continue;
      }
    }
    surface_.triangles.push_back(mesh.triangles[t]);
    surface_.normals.push_back(mesh.normals[t]);
    triangle_patch.push_back(own.empty() ? kNoPatch : own[0]);
    if (uniform && !own.empty()) {
      scene.triangle_colours.push_back(colour[own[0]]);
    } else if (colour_by == ColourBy::Coverage || states[t] == CoverageState::Unreachable) {
      scene.triangle_colours.push_back(coverage_colour(states[t]));
    } else {
      scene.triangle_colours.push_back(guard_count_colour(mean_counts[t], max_count));
    }
  }
  scene.mesh = &surface_;

  if (colour_by == ColourBy::Coverage) {
    // Only the states the surface has: a fully covered model shows no "not seen" swatch, so
    // any red in its picture would be a real hole.
    for (const auto& entry : coverage_legend()) {
      if (std::find(colour.begin(), colour.end(), entry.colour) != colour.end()) {
        scene.legend.push_back(entry);
      }
    }
  } else {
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
  if (plan.camera) {
    // Depth from the range, capped by the model's size (the workspace may be far larger).
    const double depth = frustum_marker_length(plan.sensor.max_range, mesh.bbox.diagonal());
    const bool full = plan.guards.guards.size() <= kMaxFrustaDrawn;
    for (const Guard& g : plan.guards.guards) {
      const CameraFrame f = camera_frame(g.view);
      if (!full) {
        scene.view_outlines.push_back(
            {g.position, g.position + kViewRayFraction * depth * f.forward});
        continue;
      }
      const double h = depth * plan.camera->tan_half_h(), v = depth * plan.camera->tan_half_v();
      const Vec3 c = g.position + depth * f.forward;
      scene.frusta.push_back({g.position,
                              {c - h * f.right - v * f.up, c + h * f.right - v * f.up,
                               c + h * f.right + v * f.up, c - h * f.right + v * f.up}});
    }
  }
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
  if (plan.camera) {
    std::string cam = "camera " + format("%.4g", plan.camera->fov_h_deg) + " x " +
                      format("%.4g", plan.camera->fov_v_deg) + " deg, pitch " +
                      format("%.4g", plan.camera->pitch_min_deg) + ".." +
                      format("%.4g", plan.camera->pitch_max_deg);
    if (plan.camera->gsd_mm_per_px) {
      cam += ", GSD " + format("%.3g", *plan.camera->gsd_mm_per_px) + " mm/px";
    }
    if (!plan.camera->name.empty()) cam += "  " + plan.camera->name;
    scene.caption.push_back(cam);
  }
}

}  // namespace sightline::render
