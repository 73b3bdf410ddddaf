#pragma once
// Shortens a free polyline while keeping chosen vertices (the guards) exactly.
//
// Between every two consecutive kept vertices, independently (in parallel):
//   1. greedy shortcut: from the current vertex jump to the furthest later vertex that a
//      straight free segment reaches (FreeSpace::segment_free), then repeat from there;
//   2. up to `smoothing_passes` rounds (until a round gains less than `min_gain`):
//      a. cut every interior corner p (neighbours a, c) by replacing it with q1 = p + s (a - p)
//         and q2 = p + s (c - p) when the segment q1 -> q2 is free (s = 1/2, else 1/4, else
//         1/8; a -> q1 and q2 -> c lie on free segments already);
//      b. relax every interior vertex towards the straight line of its neighbours, sliding
//         along the clearance surface when blocked (see relax() in the .cpp);
//      c. greedy-shortcut again.
// Roadmap vertices are random, so step 1 alone leaves the path bending at sample points near,
// not at, the obstacle corners; corner cutting pulls it towards the taut path around them.
//
// Every step replaces a sub-path by a straight segment between its ends, so the length never
// increases (triangle inequality), and the result is deterministic for the input (no
// randomness; parallel work is per interval). Input segments are assumed free (as roadmap
// paths are); every segment the output adds was accepted by segment_free.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/free_space/free_space.hpp"

namespace sightline {

struct ShortcutOptions {
  std::size_t smoothing_passes = 30;  // at most this many smoothing rounds per interval
  // Stop once a round shortens the interval by less than this fraction. Every round adds
  // corner points, so late rounds cost most and gain least: on a 1,787-guard CAD plan 1e-4
  // took 5x the shortcut time of 1e-3 for 0.03% of the path length.
  double min_gain = 1e-3;
};

struct ShortcutResult {
  static constexpr std::size_t kNew = static_cast<std::size_t>(-1);
  std::vector<Vec3> points;
  // Per output point: the index of the input vertex it is, or kNew for a corner-cut point.
  std::vector<std::size_t> source;
  std::size_t segment_checks = 0;  // FreeSpace::segment_free calls
};

// `keep`: ascending input indices that must stay exactly (the first and last vertices are
// always kept). Throws ParameterError("keep") if an index is out of range or not ascending.
ShortcutResult shortcut_path(const FreeSpace& space, std::span<const Vec3> points,
                             std::span<const std::size_t> keep,
                             const ShortcutOptions& options = {});

// Sum of segment lengths, metres.
double polyline_length(std::span<const Vec3> points);

}  // namespace sightline
