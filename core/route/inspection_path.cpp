#include "core/route/inspection_path.hpp"

#include "core/error.hpp"

namespace sightline {

InspectionPath build_inspection_path(const FreeSpace& space, const Roadmap& roadmap,
                                     const ShortestPaths& paths,
                                     std::span<const std::size_t> order, bool closed,
                                     const ShortcutOptions& options) {
  if (order.size() != paths.n || order.empty() || order[0] != 0) {
    throw ParameterError("order", "must list every terminal once, starting with 0 (the start)");
  }
  std::vector<std::uint8_t> seen(paths.n, 0);
  for (std::size_t t : order) {
    if (t >= paths.n || seen[t]) {
      throw ParameterError("order", "must be a permutation of the terminals");
    }
    seen[t] = 1;
  }

  // Concatenate the legs; each leg starts where the previous one ended.
  std::vector<Vec3> raw{roadmap.nodes[paths.terminal_node[0]]};
  std::vector<std::size_t> keep{0};
  std::vector<std::int64_t> keep_guard{-1};
  auto leg = [&](std::size_t from, std::size_t to) {
    const std::vector<Vec3> piece = paths.polyline(roadmap, from, to);
    raw.insert(raw.end(), piece.begin() + 1, piece.end());
    // A zero-length leg (two guards at one node) still records the visit as its own point.
    if (piece.size() == 1) raw.push_back(piece.front());
    keep.push_back(raw.size() - 1);
    keep_guard.push_back(paths.terminal_guard[to]);
  };
  for (std::size_t k = 1; k < order.size(); ++k) leg(order[k - 1], order[k]);
  if (closed && order.size() > 1) leg(order.back(), 0);

  InspectionPath out;
  out.closed = closed;
  out.roadmap_points = raw.size();
  const ShortcutResult cut = shortcut_path(space, raw, keep, options);
  out.points = cut.points;
  out.guard.assign(out.points.size(), -1);
  // Kept vertices come out in order with their input index as source.
  std::size_t next = 0;
  for (std::size_t i = 0; i < out.points.size() && next < keep.size(); ++i) {
    if (cut.source[i] == keep[next]) out.guard[i] = keep_guard[next++];
  }
  out.path_length = polyline_length(out.points);
  return out;
}

}  // namespace sightline
