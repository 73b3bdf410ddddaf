#pragma once
// The route stage's options, shared by the 3D and the planar planner (Point = Vec3 or Vec2):
// where the path starts, whether it returns there, and the tour's own time cap.
#include <cmath>
#include <optional>

#include "core/error.hpp"

namespace sightline {

template <class Point>
struct RouteOptions {
  // An open path from `start`, or a closed tour back to it (metres, the plan frame). nullopt:
  // the planner picks one (3D: the free workspace-boundary point nearest the bounding box's
  // minimum corner; 2D: the guard nearest the inspected walls' minimum corner). In 3D the start
  // also defines the inside: the reachable space is what can be reached from it.
  std::optional<Point> start;
  bool closed = false;
  bool connect = true;  // false: guards only, no roadmap, tour or path
  // The tour's own cap in seconds (> 0). In 3D the tour gets what the run's stop leaves (at
  // least 50 ms), at most this; in 2D this alone, counted from the tour's start.
  double tour_time_limit_s = 30.0;

  // Throws ParameterError naming the setting (start, tour_time_limit).
  void validate() const {
    if (start && !start->allFinite()) throw ParameterError("start", "must be finite");
    if (std::isnan(tour_time_limit_s) || !(tour_time_limit_s > 0.0)) {
      throw ParameterError("tour_time_limit", "must be a positive number of seconds");
    }
  }
};

}  // namespace sightline
