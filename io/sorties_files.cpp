// The files only a split writes besides each sortie's own mission files: sorties.json, one KML
// with a folder per sortie, and the CSV with a `sortie` column (docs/missions.md, "Sorties").
#include <cstdio>
#include <nlohmann/json.hpp>

#include "io/batch_summary.hpp"
#include "io/mission_formats.hpp"
#include "io/mission_sorties.hpp"

namespace sightline::io {
namespace {

using json = nlohmann::ordered_json;

json point(const Vec3& p) {
  return json::array({p.x(), p.y(), p.z()});
}

std::string kml_coordinate(const GeoPoint& g) {
  return exact_number(g.lon) + "," + exact_number(g.lat) + "," + exact_number(g.alt);
}

std::string kml_one_decimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// KML colours (aabbggrr), distinct for neighbouring sorties.
constexpr const char* kSortieColours[] = {"ff00a5ff", "ffff0000", "ff00c000", "ff0000ff",
                                          "ffff00ff", "ffffff00", "ff008080", "ff800080"};

}  // namespace

std::string sorties_to_json(const SortieMissions& s) {
  json j;
  j["schema"] = "sightline.sorties/1";
  j["plan"] = s.sorties.empty() ? std::string() : s.sorties.front().mission.source;
  j["split"] = s.split;
  j["limits"] = {
      {"max_flight_time_min", s.limits.max_flight_time_s / 60.0},
      {"reserve", s.limits.reserve},
      {"budget_s", s.limits.max_flight_time_s > 0.0 ? json(s.limits.budget_s()) : json(nullptr)},
      {"max_waypoints", s.limits.max_waypoints > 0 ? json(s.limits.max_waypoints) : json(nullptr)}};
  j["model"] = {
      {"speed_m_s", s.model.speed},
      {"hold_s", s.model.hold_s},
      {"takeoff_alt_m", s.model.takeoff_alt >= 0.0 ? json(s.model.takeoff_alt) : json(nullptr)},
      {"home", point(s.home)}};
  j["transit"] = {{"straight_legs_checked", s.straight_legs_checked},
                  {"straight_legs", s.straight_legs}};
  j["total_flight_time_s"] = s.total_s;
  j["longest_flight_time_s"] = s.longest_s;
  json list = json::array();
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    const SortieMission& r = s.sorties[k];
    json wps = json::array();
    for (const Vec3& p : r.waypoints) wps.push_back(point(p));
    list.push_back({{"sortie", k + 1},
                    {"files", s.split ? sortie_file_stem(k) : std::string("mission")},
                    {"guards", r.guards},
                    {"photos", r.guards.size()},
                    {"waypoint_count", r.waypoints.size()},
                    {"waypoints", std::move(wps)},
                    {"length_m", r.length_m},
                    {"flight_time_s", r.flight_time_s}});
  }
  j["sorties"] = std::move(list);
  if (s.split) {
    j["naive_cut"] = {{"sorties", s.naive.sorties.size()},
                      {"total_flight_time_s", s.naive.total_s},
                      {"longest_flight_time_s", s.naive.longest_s}};
    j["reference"] = {{"single_tour_s", s.reference.single_s},
                      {"cut_extra_s", s.reference.cut_extra_s},
                      {"sorties", s.reference.sorties},
                      {"lower_s", s.reference.lower_s}};
  }
  return j.dump(2) + "\n";
}

std::string sorties_to_kml(const SortieMissions& s) {
  const Mission& first = s.sorties.front().mission;
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n"
      "    <name>" +
      html_escape("Sightline sorties: " + first.source) + "</name>\n";
  constexpr std::size_t kColours = sizeof kSortieColours / sizeof kSortieColours[0];
  for (std::size_t c = 0; c < kColours; ++c) {
    out += std::string("    <Style id=\"sortie") + std::to_string(c) + "\"><LineStyle><color>" +
           kSortieColours[c] + "</color><width>3</width></LineStyle><IconStyle><color>" +
           kSortieColours[c] + "</color></IconStyle></Style>\n";
  }
  out +=
      "    <Placemark>\n      <name>Home</name>\n      <Point>\n"
      "        <altitudeMode>absolute</altitudeMode>\n        <coordinates>" +
      kml_coordinate(first.home) + "</coordinates>\n      </Point>\n    </Placemark>\n";
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    const SortieMission& r = s.sorties[k];
    const std::string style = "#sortie" + std::to_string(k % kColours);
    out += "    <Folder>\n      <name>Sortie " + std::to_string(k + 1) +
           "</name>\n      <description>" +
           html_escape(std::to_string(r.guards.size()) + " photos, " +
                       std::to_string(r.waypoints.size()) + " waypoints, " +
                       kml_one_decimal(r.length_m) + " m, " + kml_one_decimal(r.flight_time_s) +
                       " s") +
           "</description>\n      <Placemark>\n        <name>Sortie " + std::to_string(k + 1) +
           " path</name>\n        <styleUrl>" + style +
           "</styleUrl>\n        <LineString>\n          <altitudeMode>absolute</altitudeMode>\n"
           "          <coordinates>\n";
    for (const MissionWaypoint& w : r.mission.waypoints)
      out += "            " + kml_coordinate(w.geo) + "\n";
    out += "          </coordinates>\n        </LineString>\n      </Placemark>\n";
    for (std::size_t i = 0; i < r.mission.waypoints.size(); ++i) {
      const MissionWaypoint& w = r.mission.waypoints[i];
      if (w.guard < 0) continue;
      out += "      <Placemark>\n        <name>" + html_escape("Guard " + std::to_string(w.guard)) +
             "</name>\n        <description>" +
             html_escape("sortie " + std::to_string(k + 1) + ", waypoint " + std::to_string(i) +
                         ", camera heading " + kml_one_decimal(w.camera_heading_deg) +
                         " deg, gimbal pitch " + kml_one_decimal(w.gimbal_pitch_deg) + " deg, " +
                         kml_one_decimal(w.rel_alt) + " m above home") +
             "</description>\n        <styleUrl>" + style +
             "</styleUrl>\n        <Point>\n          <altitudeMode>absolute</altitudeMode>\n"
             "          <coordinates>" +
             kml_coordinate(w.geo) + "</coordinates>\n        </Point>\n      </Placemark>\n";
    }
    out += "    </Folder>\n";
  }
  out += "  </Document>\n</kml>\n";
  return out;
}

std::string sorties_to_csv(const SortieMissions& s) {
  std::string out = "sortie,index,lat,lon,alt_m,heading_deg,gimbal_pitch_deg,photo\n";
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    const std::string rows = mission_to_csv(s.sorties[k].mission);
    const std::string prefix = std::to_string(k + 1) + ",";
    for (std::size_t p = rows.find('\n') + 1; p < rows.size();) {  // skip the header
      const std::size_t e = rows.find('\n', p);
      out += prefix + rows.substr(p, e - p + 1);
      p = e + 1;
    }
  }
  return out;
}

}  // namespace sightline::io
