#pragma once
// The inspection path: start -> guards in tour order (-> start when closed), joined by roadmap
// shortest paths and then shortened (path_shortcut) with every guard kept exactly.
// Units: metres.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/route/path_shortcut.hpp"
#include "core/route/roadmap.hpp"
#include "core/route/shortest_paths.hpp"

namespace sightline {

struct InspectionPath {
  std::vector<Vec3> points;
  // Per point: the guard index (input order) visited there, or -1 (the start, or a point in
  // between). A guard passed through on the way to another is marked only at its own visit.
  std::vector<std::int64_t> guard;
  double path_length = 0.0;  // sum of segment lengths
  bool closed = false;       // ends back at the start
  std::size_t roadmap_points = 0;  // points before shortcutting
};

// `order`: a permutation of the terminals 0..paths.n-1 (matrix indices of `paths`) with
// order[0] == 0, the start, as the tour solver returns it. Throws ParameterError("order") when
// it is not. `space` must be the free space the roadmap was built in.
InspectionPath build_inspection_path(const FreeSpace& space, const Roadmap& roadmap,
                                     const ShortestPaths& paths,
                                     std::span<const std::size_t> order, bool closed,
                                     const ShortcutOptions& options = {});

}  // namespace sightline
