#pragma once
// A flyable mission built from a stored plan: the path's vertices placed on the globe, a
// heading and gimbal pitch for every guard, and the MAVLink items that fly it. The format
// writers (io/mission_qgc, mission_wpl, mission_kml, mission_csv) only lay this out; every
// decision (merging, headings, item order) is made here once. Formats: docs/missions.md.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/route/sorties.hpp"
#include "io/geodesy.hpp"
#include "io/plan_reader.hpp"

namespace sightline::io {

// Path vertices closer than this (metres) are one waypoint (the planner repeats a vertex where
// two shortest paths meet); far below any GPS accuracy.
inline constexpr double kWaypointMergeDistance = 1e-6;

enum class HeadingMode { Guard, Path };  // guards face their view, or every waypoint the path
enum class MissionEnd { ReturnToLaunch, Land };
enum class Firmware { Px4, ArduPilot };

struct MissionOptions {
  GeoPoint origin;               // where the model frame's (0, 0, 0) is; alt AMSL, metres
  double speed = 3.0;            // m/s, > 0
  double takeoff_alt = -1.0;     // metres above home; < 0: the path start's height (>= 2 m)
  double hold_s = 1.0;           // seconds held at each guard before the photo, >= 0
  HeadingMode heading = HeadingMode::Guard;
  MissionEnd end = MissionEnd::ReturnToLaunch;
  Firmware firmware = Firmware::Px4;
  double pitch_min_deg = -90.0;  // gimbal limits, used when the plan has no camera limits
  double pitch_max_deg = 30.0;
  Vec3 home_local = Vec3::Zero();  // home (takeoff, return) in the model frame, --home; default
                                   // the origin. Relative altitudes are above home.
  SortieLimits limits;  // battery limits: a tour that does not fit is split (io/mission_sorties)

  void validate() const;  // throws ParameterError naming the setting
};

// Where a guard's view direction came from.
enum class ViewSource { Camera, FirstCoveredCentroid, None };

struct MissionWaypoint {
  Vec3 local;                // model frame, metres
  GeoPoint geo;              // lat, lon, alt AMSL
  double rel_alt = 0.0;      // metres above home (the origin)
  double heading_deg = 0.0;  // vehicle compass heading at the waypoint
  std::size_t path_index = 0;  // first path vertex this waypoint stands for
  std::int64_t guard = -1;     // guard id photographed here, or -1
  double camera_heading_deg = 0.0;  // guards: where the camera looks (compass)
  double gimbal_pitch_deg = 0.0;    // guards: pitch after clamping to the limits
  double gimbal_yaw_deg = 0.0;      // guards: camera heading relative to the vehicle's
  ViewSource view = ViewSource::None;
};

// One MAVLink mission item (MISSION_ITEM_INT fields), as both .plan and .waypoints store it.
struct MavItem {
  std::uint16_t command = 0;
  std::uint8_t frame = 0;
  std::array<double, 7> params{};
  std::int64_t waypoint = -1;  // index into Mission::waypoints for positional items
};

// MAVLink numbers used (common.xml).
namespace mav {
constexpr std::uint8_t kFrameGlobal = 0, kFrameMission = 2, kFrameGlobalRelativeAlt = 3;
constexpr std::uint16_t kNavWaypoint = 16, kNavReturnToLaunch = 20, kNavLand = 21,
                        kNavTakeoff = 22, kDoChangeSpeed = 178, kDoMountControl = 205,
                        kImageStartCapture = 2000;
constexpr int kMountModeMavlinkTargeting = 2;
constexpr int kAutopilotArduPilot = 3, kAutopilotPx4 = 12, kTypeQuadrotor = 2;
}  // namespace mav

struct Mission {
  GeoPoint home;  // the origin, or --home placed on the globe
  double takeoff_alt = 0.0;
  MissionOptions options;
  std::vector<MissionWaypoint> waypoints;  // one per path vertex, consecutive duplicates merged
  std::vector<MavItem> items;              // takeoff ... end, without the home item
  std::size_t guards_without_view = 0;     // guards with no direction (faced along the path)
  std::string source;                      // the plan file, for names in the outputs
  std::vector<GeoPoint> footprint;         // KML only: the model's outline, empty unless added
};

// Throws InputError(plan file) when the plan has no guards or no path (planned without
// connecting, or a status with no guards), ParameterError for bad options.
Mission build_mission(const StoredPlan& plan, const std::string& plan_file,
                      const MissionOptions& options);

// The model's outline on the ground for the KML: the convex hull of the mesh's vertices in xy,
// at the mesh's lowest z.
void add_footprint(Mission& m, const Mesh& mesh);

// Shared number formatting: shortest text that reads back exactly ("%.17g" trimmed).
std::string exact_number(double v);

}  // namespace sightline::io
