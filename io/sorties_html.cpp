// sorties.html: the sorties listed (photos, waypoints, length, time, files) and drawn from
// above, one colour per sortie, as a self-contained page (inline SVG) beside the mission files.
#include <algorithm>
#include <cstdio>

#include "io/batch_summary.hpp"
#include "io/mission_sorties.hpp"

namespace sightline::io {
namespace {

std::string num(double v, int decimals = 1) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Distinct on white, the same order as the KML's folders.
constexpr const char* kColours[] = {"#ff8c00", "#1f4fff", "#00a000", "#e00000",
                                    "#c000c0", "#00a0a0", "#806000", "#600080"};

}  // namespace

std::string sorties_to_html(const SortieMissions& s) {
  constexpr std::size_t kN = sizeof kColours / sizeof kColours[0];
  Aabb box;
  box.add(s.home);
  for (const SortieMission& r : s.sorties) {
    for (const Vec3& p : r.waypoints) box.add(p);
  }
  const double W = 800, H = 600, pad = 20;
  const double span =
      std::max({box.extent().x() / (W - 2 * pad), box.extent().y() / (H - 2 * pad), 1e-9});
  auto sx = [&](const Vec3& p) { return num(pad + (p.x() - box.min.x()) / span, 2); };
  auto sy = [&](const Vec3& p) {
    return num(H - pad - (p.y() - box.min.y()) / span, 2);
  };  // north up

  const std::string title =
      "Sorties: " + (s.sorties.empty() ? std::string() : s.sorties.front().mission.source);
  std::string out =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(title) +
      "</title>\n<style>body{font-family:sans-serif}table{border-collapse:collapse}"
      "td,th{border:1px solid #999;padding:2px 8px;text-align:right}</style></head><body>\n<h1>" +
      html_escape(title) + "</h1>\n<p>Budget per sortie: " +
      (s.limits.max_flight_time_s > 0.0
           ? num(s.limits.budget_s()) + " s (" + num(s.limits.max_flight_time_s / 60.0, 2) +
                 " min less a reserve of " + num(s.limits.reserve, 2) + ")"
           : std::string("no time limit")) +
      (s.limits.max_waypoints > 0
           ? ", at most " + std::to_string(s.limits.max_waypoints) + " waypoints"
           : "") +
      ". Speed " + num(s.model.speed, 2) + " m/s, hold " + num(s.model.hold_s, 2) +
      " s per photo. Total " + num(s.total_s) + " s, longest sortie " + num(s.longest_s) + " s.";
  if (s.split) {
    out += " Naive cut of the tour: " + std::to_string(s.naive.sorties.size()) + " sorties, " +
           num(s.naive.total_s) +
           " s. Reference (tour as one sortie plus the cheapest forced cuts): " +
           num(s.reference.lower_s) + " s.";
  }
  out +=
      "</p>\n<table><tr><th>sortie</th><th>files</th><th>photos</th><th>waypoints</th><th>length "
      "(m)</th>"
      "<th>flight time (s)</th></tr>\n";
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    const SortieMission& r = s.sorties[k];
    out += "<tr><td style=\"color:" + std::string(kColours[k % kN]) + "\">&#9632; " +
           std::to_string(k + 1) + "</td><td>" +
           (s.split ? sortie_file_stem(k) : std::string("mission")) + ".*</td><td>" +
           std::to_string(r.guards.size()) + "</td><td>" + std::to_string(r.waypoints.size()) +
           "</td><td>" + num(r.length_m) + "</td><td>" + num(r.flight_time_s) + "</td></tr>\n";
  }
  out +=
      "</table>\n<h2>From above (x east, y north)</h2>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"" +
      num(W, 0) + "\" height=\"" + num(H, 0) + "\" style=\"border:1px solid #ccc\">\n";
  for (std::size_t k = 0; k < s.sorties.size(); ++k) {
    const SortieMission& r = s.sorties[k];
    const std::string colour = kColours[k % kN];
    out += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"2\" points=\"";
    for (const Vec3& p : r.waypoints) out += sx(p) + "," + sy(p) + " ";
    out += "\"/>\n";
    for (const MissionWaypoint& w : r.mission.waypoints) {
      if (w.guard < 0) continue;
      out += "<circle cx=\"" + sx(w.local) + "\" cy=\"" + sy(w.local) + "\" r=\"3\" fill=\"" +
             colour + "\"><title>guard " + std::to_string(w.guard) + ", sortie " +
             std::to_string(k + 1) + "</title></circle>\n";
    }
  }
  out += "<rect x=\"" + num(std::stod(sx(s.home)) - 5, 2) + "\" y=\"" +
         num(std::stod(sy(s.home)) - 5, 2) +
         "\" width=\"10\" height=\"10\" "
         "fill=\"black\"><title>home</title></rect>\n</svg>\n</body></html>\n";
  return out;
}

}  // namespace sightline::io
