#include "render/plan_report.hpp"

#include <cstdio>
#include <filesystem>

namespace sightline::render {
namespace {

using json = nlohmann::ordered_json;

// A field by path ("a/b"), or null when absent: a report of an older plan shows gaps, not errors.
const json& field(const json& j, std::initializer_list<const char*> path) {
  static const json null;
  const json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return null;
    at = &(*at)[k];
  }
  return *at;
}

std::string number(const json& v, const char* fmt, const char* unit = "") {
  if (!v.is_number()) return v.is_null() ? "—" : v.dump();
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v.get<double>());
  return std::string(buf) + unit;
}

std::string percent(const json& v) {
  return v.is_number() ? number(json(100.0 * v.get<double>()), "%.2f", " %") : "—";
}

std::string text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "—";
  return v.dump();
}

std::string point(const json& v) {
  if (!v.is_array() || v.size() != 3) return text(v);
  return "(" + number(v[0], "%.4g") + ", " + number(v[1], "%.4g") + ", " + number(v[2], "%.4g") + ")";
}

// What each any-placement bound means, in words.
std::string bound_method(const json& method) {
  if (method == "fractional_witness")
    return "fractional witness bound: weights on patches, certified by branch and bound over the "
           "workspace to total at most 1 as seen from any point";
  if (method == "witness") return "witness bound: patches no single viewpoint can see two of";
  return text(method);
}

// The gap, only against a bound that holds for any placement (an older plan's pool LP gap
// is not shown).
json any_placement_gap(const json& plan) {
  const json& m = field(plan, {"guard_bound", "method"});
  if (m != "fractional_witness" && m != "witness") return json(nullptr);
  return field(plan, {"guard_bound", "gap"});
}

}  // namespace

std::string plan_title(const json& plan) {
  const json& m = field(plan, {"input", "mesh"});
  if (!m.is_string()) return "plan";
  const std::string name = std::filesystem::path(m.get<std::string>()).filename().string();
  return name.empty() ? m.get<std::string>() : name;
}

Report plan_report(const json& plan, const std::vector<View>& views,
                           const std::vector<std::string>& files, const std::string& outputs_prefix) {
  Report r;
  r.title = plan_title(plan);
  for (std::size_t i = 0; i < files.size() && i < views.size(); ++i) {
    r.images.push_back({files[i], view_name(views[i]) + " view"});
  }
  const auto cov = [&](const char* k) { return field(plan, {"coverage", k}); };
  const std::size_t guards = field(plan, {"guards"}).size();
  const auto gb = [&](const char* k) { return field(plan, {"guard_bound", k}); };
  const std::size_t unreachable_guards = field(plan, {"unreachable_guards"}).size();
  r.metrics = {
      {"status", text(field(plan, {"status"}))},
      {"coverage of the surface", percent(cov("fraction")) + "  (" +
                                      number(cov("covered_area"), "%.4g") + " of " +
                                      number(cov("total_area"), "%.4g", " m²") + ")"},
      {"coverage of the reachable surface", percent(cov("fraction_of_reachable"))},
      {"coverage target (of reachable)", percent(cov("target"))},
      {"unreachable surface", number(cov("unreachable_area"), "%.4g", " m²") + "  (" +
                                  text(cov("unreachable_patches")) + " patches)"},
      {"coverage as audited (independent samples)",
       field(plan, {"audit", "coverage"}).is_number()
           ? percent(field(plan, {"audit", "coverage"})) + " ± " +
                 percent(field(plan, {"audit", "standard_error"})) + "  (planned " +
                 percent(cov("fraction")) + ")"
           : "—"},
      {"guards", std::to_string(guards)},
      {"guard lower bound (any placement)",
       gb("lower").is_number() && gb("lower").get<double>() > 0 &&
               any_placement_gap(plan).is_number()
           ? text(gb("lower")) +
                 "  (no viewpoints in the workspace, placed anywhere, see every "
                 "covered patch with fewer; " +
                 bound_method(gb("method")) + ")"
           : "—"},
      {"guard gap (guards / any-placement bound)", number(any_placement_gap(plan), "%.3f")},
      {"pool LP (this plan's candidates only)",
       field(plan, {"guard_bound", "pool_lp", "bound"}).is_number()
           ? text(field(plan, {"guard_bound", "pool_lp", "bound"})) +
                 "  (bounds only covers chosen from the " +
                 text(field(plan, {"guard_bound", "pool_lp", "pool"})) +
                 " candidates this plan drew; not a bound on other placements)"
           : "—"},
      {"tour gap (length / Held–Karp)",
       field(plan, {"tour_stats", "lower_bound"}).is_number() &&
               field(plan, {"tour_stats", "lower_bound"}).get<double>() > 0
           ? number(json(field(plan, {"tour_stats", "improved_length"}).get<double>() /
                         field(plan, {"tour_stats", "lower_bound"}).get<double>()),
                    "%.3f")
           : "—"},
      {"unreachable guards (dropped)", std::to_string(unreachable_guards)},
      {"path length", number(field(plan, {"path_length"}), "%.3f", " m") +
                          (field(plan, {"closed"}) == true ? " (closed tour)" : " (open path)")},
      {"tour length (shortest-path metric)",
       number(field(plan, {"tour_stats", "improved_length"}), "%.3f", " m")},
      {"tour lower bound (Held–Karp)",
       number(field(plan, {"tour_stats", "lower_bound"}), "%.3f", " m")},
      {"roadmap", text(field(plan, {"roadmap", "nodes"})) + " nodes, " +
                      text(field(plan, {"roadmap", "edges"})) + " edges"},
      {"free space: narrowest opening that passes",
       number(field(plan, {"free_space", "resolution"}), "%.4g", " m") + " (voxels " +
           number(field(plan, {"free_space", "voxel_size"}), "%.4g", " m") + ")"},
      {"free space: active voxels",
       text(field(plan, {"free_space", "active_voxels"})) + " (" +
           number(field(plan, {"free_space", "memory_bytes"}), "%.4g", " bytes") + ")"},
  };
  // Photogrammetry coverage (views_per_point >= 2): the rule, and the area by view count.
  if (const json& hist = cov("views_histogram"); hist.is_array()) {
    const json& angles = field(plan, {"constraints", "triangulation_angle_deg"});
    std::string bins;
    for (std::size_t b = 0; b < hist.size(); ++b) {
      bins += (b ? ", " : "") + std::string(b + 1 == hist.size() ? "≥" : "") + std::to_string(b) +
              ": " + percent(hist[b]);
    }
    const std::vector<ReportRow> rows = {
        {"coverage rule",
         text(field(plan, {"constraints", "views_per_point"})) + " views per point, a pair " +
             number(angles.is_array() ? angles[0] : json(), "%g") + "–" +
             number(angles.is_array() ? angles[1] : json(), "%g", "°") +
             " apart; seen at least once: " + percent(cov("single_view_fraction"))},
        {"views per point (area)", bins},
    };
    r.metrics.insert(r.metrics.begin() + 2, rows.begin(), rows.end());
  }
  const json& timings = field(plan, {"timings_ms"});
  if (timings.is_object()) {
    for (const auto& [stage, ms] : timings.items()) {
      r.metrics.push_back({"time: " + stage, number(ms, "%.1f", " ms")});
    }
  }
  const auto con = [&](const char* k) { return field(plan, {"constraints", k}); };
  r.parameters = {
      {"mesh", text(field(plan, {"input", "mesh"}))},
      {"scale (m per unit)", number(field(plan, {"input", "scale"}), "%.6g")},
      {"triangles", text(field(plan, {"input", "triangles"}))},
      {"closed mesh", text(field(plan, {"input", "closed"}))},
      {"max range", con("max_range").is_null() ? "unlimited" : number(con("max_range"), "%.6g", " m")},
      {"min range", number(con("min_range"), "%.6g", " m")},
      {"max incidence", number(con("max_incidence_deg"), "%.6g", "°")},
      {"two-sided", text(con("two_sided"))},
      {"clearance", number(con("clearance"), "%.6g", " m")},
      {"camera", con("fov_h_deg").is_null()
                     ? std::string("omnidirectional")
                     : (con("camera").is_string() ? text(con("camera")) + ": " : std::string()) +
                           "FOV " + number(con("fov_h_deg"), "%.4g", "°") + " × " +
                           number(con("fov_v_deg"), "%.4g", "°") + ", pitch " +
                           number(con("pitch_range_deg")[0], "%.4g", "°") + " to " +
                           number(con("pitch_range_deg")[1], "%.4g", "°") + ", yaw " +
                           (con("yaw").is_number() ? number(con("yaw"), "%.4g", "° fixed")
                                                   : std::string("free"))},
      {"ground sample distance", con("gsd_mm_per_px").is_null()
                                     ? std::string("—")
                                     : number(con("gsd_mm_per_px"), "%.4g", " mm/px") +
                                           " (max range " + number(con("max_range"), "%.4g", " m") +
                                           ")"},
      {"patch size", number(field(plan, {"patches", "size"}), "%.6g", " m") + "  (" +
                         text(field(plan, {"patches", "count"})) + " patches)"},
      {"workspace", point(field(plan, {"workspace", "min"})) + " to " +
                        point(field(plan, {"workspace", "max"}))},
      {"method", text(field(plan, {"method"}))},
      {"start", point(field(plan, {"start"}))},
      {"seed", text(field(plan, {"seed"}))},
      {"version", text(field(plan, {"version"}))},
  };
  for (const char* f : {"plan.json", "guards.csv", "path.csv", "path.ply", "path.gltf", "config.toml"}) {
    r.links.push_back({f, outputs_prefix + f});
  }
  return r;
}

}  // namespace sightline::render
