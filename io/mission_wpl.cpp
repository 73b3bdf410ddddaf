// MAVLink waypoint text file as QGroundControl and Mission Planner read it: the line
// "QGC WPL 110", then one tab-separated line per item
//   seq  current  frame  command  p1 p2 p3 p4  lat lon alt  autocontinue
// where item 0 is the home position (absolute altitude, frame GLOBAL) and the rest are the
// same items as the .plan file.
#include "io/mission_formats.hpp"

namespace sightline::io {

std::string mission_to_wpl(const Mission& m) {
  std::string out = "QGC WPL 110\n";
  auto line = [&out](std::size_t seq, bool current, int frame, int command,
                     const std::array<double, 7>& p) {
    out += std::to_string(seq) + "\t" + (current ? "1" : "0") + "\t" + std::to_string(frame) +
           "\t" + std::to_string(command);
    for (double v : p) out += "\t" + exact_number(v);
    out += "\t1\n";
  };
  line(0, true, mav::kFrameGlobal, mav::kNavWaypoint, {0, 0, 0, 0, m.home.lat, m.home.lon, m.home.alt});
  for (std::size_t i = 0; i < m.items.size(); ++i) {
    line(i + 1, false, m.items[i].frame, m.items[i].command, m.items[i].params);
  }
  return out;
}

}  // namespace sightline::io
