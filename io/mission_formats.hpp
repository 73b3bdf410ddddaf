#pragma once
// The mission files `sightline export` writes (docs/missions.md):
//   qgc -> mission.plan       QGroundControl plan (JSON, fileType "Plan")
//   wpl -> mission.waypoints  MAVLink waypoint text file, "QGC WPL 110" (Mission Planner)
//   kml -> mission.kml        Google Earth: the path, one placemark per guard, home and start
//   csv -> mission.csv        index,lat,lon,alt_m,heading_deg,gimbal_pitch_deg,photo
#include <string>
#include <vector>

#include "io/mission.hpp"

namespace sightline::io {

enum class MissionFormat { Qgc, Wpl, Kml, Csv };

// "qgc,kml" -> formats, in the order given, without repeats. Throws ParameterError(flag) for an
// unknown or empty name.
std::vector<MissionFormat> parse_mission_formats(const std::string& list, const std::string& flag);
const char* mission_file_name(MissionFormat f);  // "mission.plan", ...

std::string mission_to_qgc_plan(const Mission& m);  // io/mission_qgc.cpp
std::string mission_to_wpl(const Mission& m);       // io/mission_wpl.cpp
std::string mission_to_kml(const Mission& m);       // io/mission_kml.cpp
std::string mission_to_csv(const Mission& m);       // io/mission_csv.cpp
std::string mission_text(const Mission& m, MissionFormat f);

}  // namespace sightline::io
