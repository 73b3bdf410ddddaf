// One row per waypoint: index,lat,lon,alt_m,heading_deg,gimbal_pitch_deg,photo
// alt_m is metres above home (the origin); photo is 1 at guards. Non-guard rows carry the
// vehicle heading and a gimbal pitch of 0.
#include "io/mission_formats.hpp"

namespace sightline::io {

std::string mission_to_csv(const Mission& m) {
  std::string out = "index,lat,lon,alt_m,heading_deg,gimbal_pitch_deg,photo\n";
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    const MissionWaypoint& w = m.waypoints[i];
    const bool guard = w.guard >= 0;
    out += std::to_string(i) + "," + exact_number(w.geo.lat) + "," + exact_number(w.geo.lon) + "," +
           exact_number(w.rel_alt) + "," + exact_number(w.heading_deg) + "," +
           exact_number(guard ? w.gimbal_pitch_deg : 0.0) + "," + (guard ? "1" : "0") + "\n";
  }
  return out;
}

}  // namespace sightline::io
