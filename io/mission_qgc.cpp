// QGroundControl plan file. Keys and versions follow QGroundControl's loader (see
// docs/missions.md): top level fileType "Plan", groundStation, version 1, objects mission,
// geoFence, rallyPoints; mission version 2 with plannedHomePosition [lat, lon, alt AMSL], items,
// firmwareType (required), vehicleType, cruiseSpeed, hoverSpeed; every item a "SimpleItem" with
// frame, command, params (7), autoContinue and doJumpId; geoFence and rallyPoints version 2.
#include <nlohmann/json.hpp>

#include "io/mission_formats.hpp"

namespace sightline::io {

std::string mission_to_qgc_plan(const Mission& m) {
  using json = nlohmann::ordered_json;
  json items = json::array();
  int seq = 1;  // 0 is the planned home
  for (const MavItem& it : m.items) {
    json params = json::array();
    for (double p : it.params) params.push_back(p);
    items.push_back({{"type", "SimpleItem"},
                     {"autoContinue", true},
                     {"command", it.command},
                     {"doJumpId", seq++},
                     {"frame", it.frame},
                     {"params", std::move(params)}});
  }
  const int autopilot =
      m.options.firmware == Firmware::ArduPilot ? mav::kAutopilotArduPilot : mav::kAutopilotPx4;
  json plan;
  plan["fileType"] = "Plan";
  plan["groundStation"] = "QGroundControl";
  plan["version"] = 1;
  plan["mission"] = {{"version", 2},
                     {"firmwareType", autopilot},
                     {"vehicleType", mav::kTypeQuadrotor},
                     {"cruiseSpeed", m.options.speed},
                     {"hoverSpeed", m.options.speed},
                     {"plannedHomePosition", json::array({m.home.lat, m.home.lon, m.home.alt})},
                     {"items", std::move(items)}};
  plan["geoFence"] = {{"version", 2}, {"circles", json::array()}, {"polygons", json::array()}};
  plan["rallyPoints"] = {{"version", 2}, {"points", json::array()}};
  return plan.dump(4) + "\n";
}

}  // namespace sightline::io
