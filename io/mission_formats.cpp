#include "io/mission_formats.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {

std::vector<MissionFormat> parse_mission_formats(const std::string& list, const std::string& flag) {
  std::vector<MissionFormat> out;
  std::stringstream s(list);
  std::string name;
  while (std::getline(s, name, ',')) {
    MissionFormat f;
    if (name == "qgc") f = MissionFormat::Qgc;
    else if (name == "wpl") f = MissionFormat::Wpl;
    else if (name == "kml") f = MissionFormat::Kml;
    else if (name == "csv") f = MissionFormat::Csv;
    else throw ParameterError(flag, "unknown format '" + name + "' (expected qgc, wpl, kml, csv)");
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  if (out.empty()) throw ParameterError(flag, "names no format (expected qgc, wpl, kml, csv)");
  return out;
}

const char* mission_file_name(MissionFormat f) {
  switch (f) {
    case MissionFormat::Qgc: return "mission.plan";
    case MissionFormat::Wpl: return "mission.waypoints";
    case MissionFormat::Kml: return "mission.kml";
    case MissionFormat::Csv: return "mission.csv";
  }
  return "mission";
}

std::string mission_text(const Mission& m, MissionFormat f) {
  switch (f) {
    case MissionFormat::Qgc: return mission_to_qgc_plan(m);
    case MissionFormat::Wpl: return mission_to_wpl(m);
    case MissionFormat::Kml: return mission_to_kml(m);
    case MissionFormat::Csv: return mission_to_csv(m);
  }
  return {};
}

}  // namespace sightline::io
