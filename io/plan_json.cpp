#include "io/plan_json.hpp"

#include <cstdio>

#include "sightline_version.hpp"

namespace sightline::io {
namespace {

using json = nlohmann::ordered_json;

json json_of(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// A guard's view fields (with a camera only, so omnidirectional plans keep their bytes).
void add_view(json& g, const Orientation& view) {
  g["yaw_deg"] = view.yaw_deg;
  g["pitch_deg"] = view.pitch_deg;
  g["direction"] = json_of(camera_frame(view).forward);
}

}  // namespace

std::vector<nlohmann::ordered_json> first_covered_centroids(const std::vector<Guard>& guards,
                                                            const std::vector<Vec3>& centres,
                                                            const std::vector<double>& measures) {
  std::vector<std::uint8_t> covered(centres.size(), 0);
  std::vector<json> out;
  for (const Guard& g : guards) {
    Vec3 sum = Vec3::Zero();
    double total = 0.0;
    for (auto id : g.seen) {
      if (id >= centres.size() || covered[id]) continue;
      covered[id] = 1;
      sum += measures[id] * centres[id];
      total += measures[id];
    }
    out.push_back(total > 0.0 ? json_of(sum / total) : json(nullptr));
  }
  return out;
}

nlohmann::ordered_json plan_to_json(const Mesh& mesh, const Plan& plan, const PlanOptions& options,
                            const PlanSource& source) {
  const GuardResult& g = plan.guards;
  json j;
  j["schema"] = "sightline.plan/1";
  j["version"] = SIGHTLINE_VERSION;
  const Mat3 r = to_plan_frame(source.up);
  j["input"] = {{"mesh", source.mesh_path},
                {"scale", source.scale},
                {"scale_source", source.scale_source},
                {"up", to_string(source.up)},
                {"up_source", source.up_source},
                {"to_plan_frame", json::array({r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2),
                                               r(2, 0), r(2, 1), r(2, 2)})},
                {"triangles", mesh.triangle_count()},
                {"surface_area", mesh.surface_area},
                {"closed", mesh.closed}};
  j["constraints"] = {{"max_range", finite_or_null(options.sensor.max_range)},
                      {"min_range", options.sensor.min_range},
                      {"max_incidence_deg", options.sensor.max_incidence_deg},
                      {"two_sided", options.sensor.two_sided},
                      {"clearance", plan.clearance}};
  // Only when given, so plans without it keep their bytes.
  if (options.free_space.min_altitude)
    j["constraints"]["min_altitude"] = *options.free_space.min_altitude;
  const MultiViewRule& rule = options.guards.views;
  if (rule.multiview()) {  // as min_altitude: single-view plans keep their bytes
    j["constraints"]["views_per_point"] = rule.views;
    j["constraints"]["triangulation_angle_deg"] =
        json::array({rule.angle_lo_deg, rule.angle_hi_deg});
  }
  if (const auto& cam = plan.camera) {
    json& c = j["constraints"];
    c["fov_h_deg"] = cam->fov_h_deg;
    c["fov_v_deg"] = cam->fov_v_deg;
    c["pitch_range_deg"] = json::array({cam->pitch_min_deg, cam->pitch_max_deg});
    c["yaw"] = cam->fixed_yaw_deg ? json(*cam->fixed_yaw_deg) : json("free");
    c["gsd_mm_per_px"] = cam->gsd_mm_per_px ? json(*cam->gsd_mm_per_px) : json(nullptr);
    c["camera"] = cam->name.empty() ? json(nullptr) : json(cam->name);
  }
  j["workspace"] = {{"min", json_of(plan.workspace.min)},
                    {"max", json_of(plan.workspace.max)},
                    {"margin", options.free_space.workspace ? json(nullptr) : json(plan.margin)}};
  const ReachableStats& fs = plan.free_space;
  j["free_space"] = {{"voxel_size", fs.voxel_size},
                     {"reachable_volume", fs.reachable_volume},
                     {"voxels", fs.voxels},
                     {"dims", json::array({fs.dims[0], fs.dims[1], fs.dims[2]})},
                     {"reachable_voxels", fs.reachable_voxels},
                     {"enclosed_voxels", fs.enclosed_voxels},
                     {"blocked_voxels", fs.blocked_voxels},
                     {"resolution", fs.resolution},
                     {"free_distance", fs.free_distance},
                     {"active_voxels", fs.active_voxels},
                     {"memory_bytes", fs.memory_bytes},
                     {"timed_out", fs.timed_out}};
  j["warnings"] = plan.warnings;
  j["patches"] = {{"count", plan.patches.count()}, {"size", plan.patches.patch_size}};
  j["method"] = options.selector.method == GuardMethod::Greedy ? "greedy" : "randomized";
  json guards = json::array();
  std::vector<Vec3> centres;
  std::vector<double> areas;
  for (const Patch& p : plan.patches.patches) {
    centres.push_back(p.centre);
    areas.push_back(p.area);
  }
  const std::vector<json> centroids = first_covered_centroids(g.guards, centres, areas);
  for (std::size_t i = 0; i < g.guards.size(); ++i) {
    json guard = {{"id", i},
                  {"position", json_of(g.guards[i].position)},
                  {"new_area", g.guards[i].new_area},
                  {"seen_area", g.guards[i].seen_area},
                  {"new_area_centroid", centroids[i]}};
    if (plan.camera) add_view(guard, g.guards[i].view);
    guards.push_back(std::move(guard));
  }
  j["guards"] = std::move(guards);
  std::size_t unreachable_patches = 0;
  for (auto u : g.unreachable) unreachable_patches += u;
  // Which patches are unreachable cannot be recomputed from the guards (it records where the
  // guard loop found no viewpoint), so `sightline render` reads it from here. Patch ids follow
  // make_patches' Morton order, so unreachable surface forms long runs: [first id, count].
  json unreachable_runs = json::array();
  for (std::size_t i = 0; i < g.unreachable.size();) {
    if (!g.unreachable[i]) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < g.unreachable.size() && g.unreachable[end]) ++end;
    unreachable_runs.push_back(json::array({i, end - i}));
    i = end;
  }
  j["coverage"] = {{"target", options.guards.coverage_target},
                   {"fraction", g.fraction()},
                   {"covered_area", g.covered_measure},
                   {"total_area", g.total_measure},
                   {"unreachable_area", g.unreachable_measure},
                   {"fraction_of_reachable", g.fraction_of_reachable()},
                   {"unreachable_patches", unreachable_patches},
                   {"unreachable_patch_runs", std::move(unreachable_runs)}};
  if (rule.multiview()) {
    // fraction, covered_area and fraction_of_reachable count the area meeting the rule.
    json& c = j["coverage"];
    c["fraction"] = g.rule_fraction();
    c["covered_area"] = g.views.met_area;
    c["fraction_of_reachable"] = g.rule_fraction_of_reachable();
    c["single_view_fraction"] = g.fraction();
    c["given_up_area"] = g.given_up_area;
    json hist = json::array();
    for (double a : g.views.histogram)
      hist.push_back(g.total_measure > 0 ? a / g.total_measure : 0.0);
    c["views_histogram"] = std::move(hist);  // area fractions seen by 0, 1, ..., 9, >= 10 guards
  }
  j["status"] = to_string(g.status);
  j["tour"] = plan.tour;
  json path = json::array();
  for (const auto& p : plan.path) path.push_back(json_of(p));
  j["path"] = std::move(path);
  j["path_length"] = plan.path_length;
  j["start"] = json_of(plan.start);
  j["closed"] = plan.closed;
  json unreachable = json::array();
  for (const auto& u : plan.unreachable_guards) {
    json guard = {{"position", json_of(u.position)}, {"seen_area", u.seen_area}};
    if (plan.camera) add_view(guard, u.view);
    unreachable.push_back(std::move(guard));
  }
  j["unreachable_guards"] = std::move(unreachable);
  j["roadmap"] = {{"nodes", plan.roadmap.nodes},
                  {"edges", plan.roadmap.edges},
                  {"build_ms", plan.roadmap.build_ms}};
  j["tour_stats"] = {{"mst_preorder_length", plan.tour_stats.mst_preorder_length},
                     {"improved_length", plan.tour_stats.improved_length},
                     {"lower_bound", plan.tour_stats.lower_bound}};
  const GuardBound& gb = plan.guard_bound;
  // `lower` and `gap` hold for any placement; pool_lp only for covers drawn from its pool.
  const FractionalWitness& fw = gb.fractional;
  j["guard_bound"] = {
      {"lower", gb.lower},
      {"method", gb.method},
      {"gap", gb.lower ? json(static_cast<double>(g.guards.size()) / static_cast<double>(gb.lower))
                       : json(nullptr)},
      {"witness", gb.witness},
      {"fractional_witness",
       {{"bound", fw.bound},
        {"sum", fw.sum},
        {"lp_sum", fw.lp_sum},
        {"scale", fw.scale},
        {"witnesses", fw.witnesses},
        {"boxes", fw.boxes},
        {"uncertified_boxes", fw.uncertified},
        {"sample_rows", fw.rows},
        {"rounds", fw.rounds},
        {"work", fw.work},
        {"out_of_work", fw.out_of_work},
        {"timed_out", fw.timed_out}}},
      {"pool_lp",
       {{"bound", gb.pool_lp}, {"value", gb.pool_lp_value}, {"pool", gb.pool}, {"rays", gb.rays}}}};
  if (plan.audit.samples > 0) {
    j["audit"] = {{"coverage", plan.audit.coverage},
                  {"standard_error", plan.audit.standard_error},
                  {"samples", plan.audit.samples},
                  {"rays", plan.audit.rays}};
    if (plan.audit.views_counted) {
      j["audit"]["views_coverage"] = plan.audit.views_coverage;
      j["audit"]["views_standard_error"] = plan.audit.views_standard_error;
    }
  }
  j["seed"] = options.seed;
  j["guard_stats"] = {{"rounds", g.rounds},
                      {"candidates_scored", g.candidates_scored},
                      {"draws", g.draws},
                      {"rays", g.rays},
                      {"pruned", g.pruned}};
  if (rule.multiview()) {
    j["guard_stats"]["dropped_into_slack"] = g.view_prune.dropped;
    if (g.multicover.pool > 0) {
      j["guard_stats"]["multicover"] = {{"pool", g.multicover.pool},
                                        {"loop_guards", g.multicover.loop_guards},
                                        {"greedy_guards", g.multicover.greedy_guards},
                                        {"used", g.multicover.used},
                                        {"rays", g.multicover.rays}};
    }
    if (g.view_merge.before > 0) {
      const auto& v = g.view_merge;
      j["guard_stats"]["view_merge"] = {
          {"before", v.before},         {"after", v.after}, {"merges", v.merges},
          {"from_draws", v.from_draws}, {"moves", v.moves}, {"dropped", v.dropped},
          {"pairs", v.pairs},           {"draws", v.draws}, {"rays", v.rays},
          {"budget_hit", v.budget_hit}, {"ms", v.ms}};
    }
  }
  if (g.resolve.pool > 0) {
    j["guard_stats"]["resolve"] = {{"pool", g.resolve.pool},
                                   {"before", g.resolve.before},
                                   {"after", g.resolve.after},
                                   {"used", g.resolve.used},
                                   {"rays", g.resolve.rays},
                                   {"ms", g.resolve.ms}};
  }
  if (g.merge.before > 0) {
    j["guard_stats"]["merge"] = {{"before", g.merge.before},   {"after", g.merge.after},
                                 {"merges", g.merge.merges},   {"dropped", g.merge.dropped},
                                 {"pairs", g.merge.pairs},     {"moves", g.merge.moves},
                                 {"moves_tried", g.merge.moves_tried},
                                 {"resolved", g.merge.resolved},
                                 {"rays", g.merge.rays},       {"budget_hit", g.merge.budget_hit}};
  }
  j["timings_ms"] = {{"load", source.load_ms},
                     {"bvh", plan.timings.bvh_ms},
                     {"patches", plan.timings.patches_ms},
                     {"free_space", plan.timings.free_space_ms},
                     {"guards", plan.timings.guards_ms},
                     {"roadmap", plan.timings.roadmap_ms},
                     {"tour", plan.timings.tour_ms},
                     {"guard_bound", plan.guard_bound.ms},
                     {"guard_bound_fractional", plan.guard_bound.fractional_ms},
                     {"audit", plan.audit.ms},
                     {"total", source.load_ms + plan.timings.total_ms}};
  return j;
}

std::string guards_to_csv(const Plan& plan) {
  std::string out = plan.camera ? "id,x,y,z,new_area,seen_area,yaw_deg,pitch_deg\n"
                                 : "id,x,y,z,new_area,seen_area\n";
  char line[256];
  for (std::size_t i = 0; i < plan.guards.guards.size(); ++i) {
    const Guard& g = plan.guards.guards[i];
    std::snprintf(line, sizeof line, "%zu,%.9g,%.9g,%.9g,%.9g,%.9g", i, g.position.x(),
                  g.position.y(), g.position.z(), g.new_area, g.seen_area);
    out += line;
    if (plan.camera) {
      std::snprintf(line, sizeof line, ",%.9g,%.9g", g.view.yaw_deg, g.view.pitch_deg);
      out += line;
    }
    out += "\n";
  }
  return out;
}

std::string json_text(const nlohmann::ordered_json& j) { return j.dump(2) + "\n"; }

}  // namespace sightline::io
