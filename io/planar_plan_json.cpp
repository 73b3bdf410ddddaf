#include "io/planar_plan_json.hpp"

#include <cstdio>

#include "io/path_export.hpp"
#include "io/plan_json.hpp"

namespace sightline::io {
namespace {

using json = nlohmann::ordered_json;

Vec3 lift(const Vec2& p) { return {p.x(), p.y(), 0.0}; }

Guard lift(const PlanarGuard& g) {
  Guard out;
  out.position = lift(g.position);
  out.new_area = g.new_length;
  out.seen_area = g.seen_length;
  out.seen = g.seen;
  return out;
}

// Appends ",cell" to every line of a CSV text: the header gets `name`, row r gets cell(r).
template <class Cell>
std::string add_column(const std::string& csv, const char* name, Cell cell) {
  std::string out;
  std::size_t row = 0, begin = 0;
  for (std::size_t end; (end = csv.find('\n', begin)) != std::string::npos; begin = end + 1) {
    out.append(csv, begin, end - begin);
    out += ',';
    out += row == 0 ? std::string(name) : cell(row - 1);
    out += '\n';
    ++row;
  }
  return out;
}

std::string degrees(double a) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", a);
  return text;
}

}  // namespace

std::string planar_guards_csv(const PlanarPlan& plan, const Plan& lifted) {
  const std::string csv = guards_to_csv(lifted);
  if (!plan.sector) return csv;
  return add_column(csv, "heading_deg",
                    [&](std::size_t g) { return degrees(plan.guards.guards[g].heading_deg); });
}

std::string planar_path_csv(const PlanarPlan& plan, const Plan& lifted) {
  const std::string csv = path_to_csv(lifted);
  if (!plan.sector) return csv;
  return add_column(csv, "heading_deg", [&](std::size_t i) {
    const std::int64_t g = i < plan.path_guard.size() ? plan.path_guard[i] : -1;
    return g >= 0 ? degrees(plan.guards.guards[static_cast<std::size_t>(g)].heading_deg)
                  : std::string();
  });
}

Plan lift_planar_plan(const PlanarWorkspace& ws, const PlanarPlan& plan,
                      const PlanarPlanSource& source) {
  Plan p;
  p.patches.patch_size = plan.pieces.piece_length;
  p.patches.total_area = plan.pieces.total_length;
  p.workspace.add(lift(ws.bounds().min));
  p.workspace.add(lift(ws.bounds().max));
  p.margin = source.exterior ? source.margin : 0.0;
  const PlanarGuardResult& g = plan.guards;
  for (const auto& x : g.guards) p.guards.guards.push_back(lift(x));
  p.guards.covered = g.covered;
  p.guards.unreachable = g.unreachable;
  p.guards.total_measure = g.total_measure;
  p.guards.covered_measure = g.covered_measure;
  p.guards.unreachable_measure = g.unreachable_measure;
  p.guards.status = g.status;
  p.guards.rounds = g.rounds;
  p.guards.candidates_scored = g.candidates_scored;
  p.guards.draws = g.draws;
  p.guards.rays = g.sight_tests;
  p.guards.pruned = g.pruned;
  for (const auto& x : plan.unreachable_guards) p.unreachable_guards.push_back(lift(x));
  p.start = lift(plan.start);
  p.closed = plan.closed;
  p.tour = plan.tour;
  for (const auto& x : plan.path) p.path.push_back(lift(x));
  p.path_guard = plan.path_guard;
  p.path_length = plan.path_length;
  p.tour_stats = {plan.mst_preorder_length, plan.improved_length, plan.lower_bound};
  p.roadmap.nodes = plan.roadmap_nodes;
  p.roadmap.edges = plan.roadmap_edges;
  p.roadmap.build_ms = plan.timings.roadmap_ms;
  p.timings.bvh_ms = source.grid_ms;
  p.timings.patches_ms = plan.timings.pieces_ms;
  p.timings.guards_ms = plan.timings.guards_ms;
  p.timings.roadmap_ms = plan.timings.roadmap_ms;
  p.timings.tour_ms = plan.timings.tour_ms;
  p.timings.total_ms = source.grid_ms + plan.timings.total_ms;
  return p;
}

nlohmann::ordered_json planar_plan_to_json(const PlanarWorkspace& ws, const PlanarPlan& plan,
                                           const Plan& lifted, const PlanOptions& options,
                                           const PlanarPlanSource& source) {
  // The 3D writer fills every shared key, so the two schemas cannot drift apart; only the
  // planar readings are patched in below.
  Mesh stand_in;  // no triangles
  stand_in.surface_area = plan.pieces.total_length;
  stand_in.closed = true;
  json base = plan_to_json(stand_in, lifted, options, {source.path, source.scale, source.load_ms});
  base["input"]["edges"] = ws.edges().size();
  base["patches"] = {{"count", plan.pieces.count()}, {"size", plan.pieces.piece_length}};
  // The lifted plan has no patches; aim at the wall pieces each guard covered first instead.
  std::vector<Vec3> centres;
  std::vector<double> lengths;
  for (const PlanarPiece& p : plan.pieces.pieces) {
    centres.push_back(lift(p.centre));
    lengths.push_back(p.length);
  }
  const auto centroids = first_covered_centroids(lifted.guards.guards, centres, lengths);
  for (std::size_t i = 0; i < centroids.size(); ++i) base["guards"][i]["new_area_centroid"] = centroids[i];
  if (const auto& sector = plan.sector) {
    base["constraints"]["fov_h_deg"] = sector->fov_deg;
    base["constraints"]["heading"] =
        sector->fixed_heading_deg ? json(*sector->fixed_heading_deg) : json("free");
    for (std::size_t i = 0; i < plan.guards.guards.size(); ++i)
      base["guards"][i]["heading_deg"] = plan.guards.guards[i].heading_deg;
    for (std::size_t i = 0; i < plan.unreachable_guards.size(); ++i)
      base["unreachable_guards"][i]["heading_deg"] = plan.unreachable_guards[i].heading_deg;
  }

  // Same key order as 3D, with the planar markers right after "version".
  json out;
  for (auto it = base.begin(); it != base.end(); ++it) {
    out[it.key()] = std::move(it.value());
    if (it.key() == "version") {
      out["planar"] = true;
      out["mode"] = source.exterior ? "exterior" : "interior";
    }
  }
  return out;
}

}  // namespace sightline::io
