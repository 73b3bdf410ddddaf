#include "core/route/flight_time.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace sightline {

void FlightModel::validate() const {
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw ParameterError("speed", "must be a positive number of m/s");
  if (!(hold_s >= 0.0) || !std::isfinite(hold_s))
    throw ParameterError("hold", "must be a number of seconds >= 0");
  if (!std::isfinite(takeoff_alt))
    throw ParameterError("takeoff_alt", "must be a finite number of metres");
}

double takeoff_height(const Vec3& home, const Vec3& first, const FlightModel& m) {
  return m.takeoff_alt >= 0.0 ? m.takeoff_alt : std::max(2.0, first.z() - home.z());
}

double sortie_length_m(const Vec3& home, std::span<const Vec3> waypoints, const FlightModel& m) {
  if (waypoints.empty()) throw ParameterError("waypoints", "a sortie needs at least one waypoint");
  const double climb = takeoff_height(home, waypoints.front(), m);
  double length = climb + (home + Vec3(0, 0, climb) - waypoints.front()).norm();
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i)
    length += (waypoints[i + 1] - waypoints[i]).norm();
  return length + (waypoints.back() - home).norm();
}

double sortie_flight_time_s(const Vec3& home, std::span<const Vec3> waypoints, std::size_t photos,
                            const FlightModel& m) {
  return sortie_length_m(home, waypoints, m) / m.speed + static_cast<double>(photos) * m.hold_s;
}

}  // namespace sightline
