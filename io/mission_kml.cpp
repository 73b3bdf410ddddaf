// KML 2.2 for Google Earth: a LineString through every waypoint (altitudeMode absolute: metres
// above mean sea level, the origin's altitude plus the height above it), one placemark per guard
// (number, heading, gimbal pitch), and placemarks for home and the path start.
#include <cstdio>

#include "io/batch_summary.hpp"
#include "io/mission_formats.hpp"

namespace sightline::io {
namespace {

// Names and descriptions go through html_escape (io/batch_summary): its entities are XML too.

std::string one_decimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string coordinate(const GeoPoint& g) {
  return exact_number(g.lon) + "," + exact_number(g.lat) + "," + exact_number(g.alt);
}

std::string point_placemark(const std::string& name, const std::string& description,
                            const std::string& style, const GeoPoint& g) {
  return "    <Placemark>\n      <name>" + html_escape(name) + "</name>\n      <description>" +
         html_escape(description) + "</description>\n      <styleUrl>#" + style +
         "</styleUrl>\n      <Point>\n        <altitudeMode>absolute</altitudeMode>\n"
         "        <coordinates>" + coordinate(g) + "</coordinates>\n      </Point>\n    </Placemark>\n";
}

}  // namespace

std::string mission_to_kml(const Mission& m) {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n"
      "    <name>" + html_escape("Sightline mission: " + m.source) + "</name>\n"
      "    <Style id=\"path\"><LineStyle><color>ff00a5ff</color><width>3</width></LineStyle></Style>\n"
      "    <Style id=\"guard\"><IconStyle><color>ff0000ff</color></IconStyle></Style>\n"
      "    <Style id=\"footprint\"><LineStyle><color>ff808080</color></LineStyle>"
      "<PolyStyle><color>40808080</color></PolyStyle></Style>\n"
      "    <Style id=\"marker\"><IconStyle><color>ff00ff00</color></IconStyle></Style>\n"
      "    <Placemark>\n      <name>Inspection path</name>\n      <styleUrl>#path</styleUrl>\n"
      "      <LineString>\n        <altitudeMode>absolute</altitudeMode>\n        <coordinates>\n";
  for (const MissionWaypoint& w : m.waypoints) out += "          " + coordinate(w.geo) + "\n";
  out += "        </coordinates>\n      </LineString>\n    </Placemark>\n";
  if (m.footprint.size() >= 3) {
    out += "    <Placemark>\n      <name>Model footprint (convex hull)</name>\n"
           "      <styleUrl>#footprint</styleUrl>\n      <Polygon>\n"
           "        <altitudeMode>absolute</altitudeMode>\n        <outerBoundaryIs><LinearRing>"
           "<coordinates>\n";
    for (const GeoPoint& g : m.footprint) out += "          " + coordinate(g) + "\n";
    out += "          " + coordinate(m.footprint.front()) + "\n";  // a ring closes on itself
    out += "        </coordinates></LinearRing></outerBoundaryIs>\n      </Polygon>\n    </Placemark>\n";
  }
  out += point_placemark("Home", "planned home (origin), takeoff and " +
                                     std::string(m.options.end == MissionEnd::Land ? "landing" : "return"),
                         "marker", m.home);
  out += point_placemark("Start", "path start, waypoint 0", "marker", m.waypoints.front().geo);
  for (std::size_t k = 0; k < m.waypoints.size(); ++k) {
    const MissionWaypoint& w = m.waypoints[k];
    if (w.guard < 0) continue;
    out += point_placemark("Guard " + std::to_string(w.guard),
                           "waypoint " + std::to_string(k) + ", camera heading " +
                               one_decimal(w.camera_heading_deg) + " deg, gimbal pitch " +
                               one_decimal(w.gimbal_pitch_deg) + " deg, " +
                               one_decimal(w.rel_alt) + " m above home",
                           "guard", w.geo);
  }
  out += "  </Document>\n</kml>\n";
  return out;
}

}  // namespace sightline::io
