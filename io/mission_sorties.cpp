#include "io/mission_sorties.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/route/path_graph.hpp"

namespace sightline::io {
namespace {

// Straight legs are tried from every guard to this many of its nearest guards (and from the
// start to every guard): longer hops are composed on the graph, and all pairs would cost
// n^2 segment checks on plans with hundreds of guards.
constexpr std::size_t kStraightNeighbours = 24;

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::vector<Vec3> local_waypoints(const Mission& m) {
  std::vector<Vec3> out;
  out.reserve(m.waypoints.size());
  for (const MissionWaypoint& w : m.waypoints) out.push_back(w.local);
  return out;
}

std::string limits_text(const SortieLimits& l) {
  std::string t;
  if (l.max_flight_time_s > 0.0) {
    t = fixed(l.budget_s(), 1) + " s (--max-flight-time " + fixed(l.max_flight_time_s / 60.0, 2) +
        " min less --reserve " + fixed(l.reserve, 2) + ")";
  }
  if (l.max_waypoints > 0)
    t += (t.empty() ? "" : " and ") + std::to_string(l.max_waypoints) +
         " waypoints (--max-waypoints)";
  return t;
}

}  // namespace

std::string sortie_file_stem(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "mission_%02zu", index + 1);
  return buf;
}

std::string sortie_file_name(std::size_t index, MissionFormat f) {
  const std::string single = mission_file_name(f);  // "mission.plan": keep its extension
  return sortie_file_stem(index) + single.substr(single.find('.'));
}

SortieMissions build_sortie_missions(const StoredPlan& plan, const std::string& plan_file,
                                     const MissionOptions& options,
                                     const std::function<const FreeSpace*()>& space_of) {
  const SortieLimits& limits = options.limits;
  SortieMissions out;
  out.limits = limits;
  out.model = FlightModel{options.speed, options.hold_s, options.takeoff_alt};
  out.home = options.home_local;
  const Mission single = build_mission(plan, plan_file, options);
  std::size_t photos = 0;
  for (const MissionWaypoint& w : single.waypoints) photos += w.guard >= 0;
  const std::vector<Vec3> single_wps = local_waypoints(single);
  const double single_s = sortie_flight_time_s(out.home, single_wps, photos, out.model);
  const double budget = limits.budget_s();
  if (single_s <= budget &&
      (limits.max_waypoints == 0 || single_wps.size() <= limits.max_waypoints)) {
    SortieMission s;
    s.mission = single;
    for (const MissionWaypoint& w : single.waypoints) {
      if (w.guard >= 0) s.guards.push_back(static_cast<std::size_t>(w.guard));
    }
    s.waypoints = single_wps;
    s.length_m = sortie_length_m(out.home, single_wps, out.model);
    s.flight_time_s = single_s;
    out.total_s = out.longest_s = single_s;
    out.sorties.push_back(std::move(s));
    return out;
  }
  out.split = true;

  // The path as a graph; sources: the start, then every guard in tour order.
  PathGraph graph(plan.path, kWaypointMergeDistance);
  const std::size_t n = plan.tour.size();
  std::vector<std::size_t> stop_node(n);
  {
    std::size_t t = 0;
    for (const MissionWaypoint& w : single.waypoints) {
      if (w.guard < 0) continue;
      stop_node[t++] = graph.node_of_point(w.path_index);
    }
  }
  const std::size_t start = graph.node_of_point(0);
  if (const FreeSpace* space = space_of ? space_of() : nullptr) {
    out.straight_legs_checked = true;
    auto try_edge = [&](std::size_t a, std::size_t b) {
      const Vec3 &pa = graph.node(a), &pb = graph.node(b);
      if (a == b || !space->is_free(pa) || !space->is_free(pb) || !space->segment_free(pa, pb))
        return;
      graph.add_edge(a, b);
      ++out.straight_legs;
    };
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t a = 0; a < n; ++a) {
      pairs.emplace_back(std::minmax(start, stop_node[a]));
      std::vector<std::pair<double, std::size_t>> near;
      for (std::size_t b = 0; b < n; ++b) {
        if (b != a)
          near.emplace_back((graph.node(stop_node[a]) - graph.node(stop_node[b])).norm(), b);
      }
      const std::size_t keep = std::min(near.size(), kStraightNeighbours);
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end());
      for (std::size_t k = 0; k < keep; ++k) {
        pairs.emplace_back(std::minmax(stop_node[a], stop_node[near[k].second]));
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [a, b] : pairs) try_edge(a, b);
  }
  std::vector<std::size_t> sources{start};
  sources.insert(sources.end(), stop_node.begin(), stop_node.end());
  graph.solve_from(sources);

  const Vec3 start_p = graph.node(start);
  const double climb = takeoff_height(out.home, start_p, out.model);
  const double way_out_m = climb + (out.home + Vec3(0, 0, climb) - start_p).norm();
  const double way_back_m = (start_p - out.home).norm();
  SortieCosts c;
  c.n = n;
  c.hold_s = out.model.hold_s;
  c.leg_s.assign((n + 1) * (n + 1), 0.0);
  c.leg_wp.assign((n + 1) * (n + 1), 0);
  const double v = out.model.speed;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      c.leg_s[a * (n + 1) + b] = graph.distance(a + 1, stop_node[b]) / v;
      c.leg_wp[a * (n + 1) + b] = static_cast<std::uint32_t>(graph.hops(a + 1, stop_node[b]));
    }
    c.leg_s[n * (n + 1) + a] = (way_out_m + graph.distance(0, stop_node[a])) / v;
    c.leg_wp[n * (n + 1) + a] = static_cast<std::uint32_t>(graph.hops(0, stop_node[a]) + 1);
    c.leg_s[a * (n + 1) + n] = (graph.distance(a + 1, start) + way_back_m) / v;
    c.leg_wp[a * (n + 1) + n] = static_cast<std::uint32_t>(graph.hops(a + 1, start));
  }
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  const SortieSplit split = split_into_sorties(c, limits, order);
  if (split.status == SplitStatus::StopOutOfReach) {
    const std::size_t g = plan.tour[split.stop_out_of_reach];
    throw InputError(plan_file,
                     "guard " + std::to_string(g) +
                         " cannot be reached and flown back within the limits: alone it needs " +
                         fixed(split.stop_time_s, 1) + " s and " +
                         std::to_string(split.stop_waypoints) + " waypoints; the limit is " +
                         limits_text(limits));
  }
  out.naive = naive_cut(c, limits, order);
  out.reference = split_reference(c, limits, order);

  for (const Sortie& r : split.sorties) {
    // The sortie's polyline: start -> its guards along the path graph -> start.
    std::vector<std::size_t> nodes = graph.walk(0, stop_node[r.stops.front()]);
    auto append = [&nodes](const std::vector<std::size_t>& walk) {
      nodes.insert(nodes.end(), walk.begin() + 1, walk.end());
    };
    for (std::size_t i = 0; i + 1 < r.stops.size(); ++i)
      append(graph.walk(r.stops[i] + 1, stop_node[r.stops[i + 1]]));
    append(graph.walk(r.stops.back() + 1, start));
    StoredPlan piece = plan;
    piece.path.clear();
    for (std::size_t k : nodes) piece.path.push_back(graph.node(k));
    piece.tour.clear();
    for (std::size_t k : r.stops) piece.tour.push_back(plan.tour[k]);
    piece.closed = false;
    SortieMission s;
    s.mission = build_mission(piece, plan_file, options);
    for (const MissionWaypoint& w : s.mission.waypoints) {
      if (w.guard >= 0) s.guards.push_back(static_cast<std::size_t>(w.guard));
    }
    s.waypoints = local_waypoints(s.mission);
    if (s.waypoints.size() != r.waypoints) {
      throw InputError(plan_file, "sortie waypoints: " + std::to_string(s.waypoints.size()) +
                                      " built, " + std::to_string(r.waypoints) + " counted");
    }
    s.length_m = sortie_length_m(out.home, s.waypoints, out.model);
    s.flight_time_s = sortie_flight_time_s(out.home, s.waypoints, s.guards.size(), out.model);
    out.total_s += s.flight_time_s;
    out.longest_s = std::max(out.longest_s, s.flight_time_s);
    out.sorties.push_back(std::move(s));
  }
  return out;
}

}  // namespace sightline::io
