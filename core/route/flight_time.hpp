#pragma once
// The flight-time model missions are split by (docs/missions.md, "Sorties"): a vertical climb
// from home to the takeoff altitude, a straight line from there to the first waypoint, straight
// legs between waypoints, a hold per photo, and a straight line from the last waypoint back to
// home, all at one speed. Units: metres, seconds, metres per second.
#include <cstddef>
#include <span>

#include "core/math.hpp"

namespace sightline {

struct FlightModel {
  double speed = 3.0;         // m/s, > 0
  double hold_s = 1.0;        // seconds per photo, >= 0
  double takeoff_alt = -1.0;  // metres above home; < 0: the first waypoint's height above home,
                              // at least 2 m (as the mission's takeoff item)
  void validate() const;      // throws ParameterError
};

// The climb's height above home for a sortie whose first waypoint is `first`.
double takeoff_height(const Vec3& home, const Vec3& first, const FlightModel& m);

// Distance flown: climb + home-above to waypoints[0] + legs + last waypoint to home. `waypoints`
// must not be empty.
double sortie_length_m(const Vec3& home, std::span<const Vec3> waypoints, const FlightModel& m);

// sortie_length_m / speed + photos * hold.
double sortie_flight_time_s(const Vec3& home, std::span<const Vec3> waypoints, std::size_t photos,
                            const FlightModel& m);

}  // namespace sightline
