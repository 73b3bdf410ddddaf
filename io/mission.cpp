#include "io/mission.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "core/geometry/convex_hull.hpp"

namespace sightline::io {
namespace {

using json = nlohmann::ordered_json;

double wrap180(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

std::optional<Vec3> vec_field(const json& j, const char* key) {
  if (!j.contains(key)) return std::nullopt;
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
    return std::nullopt;
  }
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

// A guard's view direction in the model frame: the camera's (camera plans: `direction`, or
// `yaw_deg`/`pitch_deg`; floor plans with sectors: `heading_deg`), else towards the centroid of the
// surface it first covered.
std::optional<Vec3> guard_view(const json& guard, const Vec3& position, ViewSource& source) {
  if (auto d = vec_field(guard, "direction"); d && d->norm() > 0.0) {
    source = ViewSource::Camera;
    return d->normalized();
  }
  if (guard.contains("yaw_deg") && guard.contains("pitch_deg") && guard["yaw_deg"].is_number() &&
      guard["pitch_deg"].is_number()) {
    const double y = deg_to_rad(guard["yaw_deg"].get<double>());
    const double p = deg_to_rad(guard["pitch_deg"].get<double>());
    source = ViewSource::Camera;
    return Vec3(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p));
  }
  if (guard.contains("heading_deg") && guard["heading_deg"].is_number()) {
    // A floor-plan sector guard: its heading in the plan's plane, level.
    const double h = deg_to_rad(guard["heading_deg"].get<double>());
    source = ViewSource::Camera;
    return Vec3(std::cos(h), std::sin(h), 0.0);
  }
  if (auto c = vec_field(guard, "new_area_centroid"); c && (*c - position).norm() > 0.0) {
    source = ViewSource::FirstCoveredCentroid;
    return (*c - position).normalized();
  }
  source = ViewSource::None;
  return std::nullopt;
}

MavItem item(std::uint16_t command, std::uint8_t frame, std::array<double, 7> params,
             std::int64_t waypoint = -1) {
  return MavItem{command, frame, params, waypoint};
}

}  // namespace

void MissionOptions::validate() const {
  validate_geo_point(origin, "origin");
  if (!home_local.allFinite())
    throw ParameterError("home", "must be three finite numbers X,Y,Z (metres)");
  limits.validate();
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw ParameterError("speed", "must be a positive number of m/s");
  if (!std::isfinite(takeoff_alt))
    throw ParameterError("takeoff_alt", "must be a finite number of metres");
  if (!(hold_s >= 0.0) || !std::isfinite(hold_s))
    throw ParameterError("hold", "must be a number of seconds >= 0");
  if (!std::isfinite(pitch_min_deg) || !std::isfinite(pitch_max_deg) || pitch_min_deg > pitch_max_deg ||
      pitch_min_deg < -180.0 || pitch_max_deg > 180.0) {
    throw ParameterError("gimbal_pitch", "must be MIN,MAX degrees with MIN <= MAX");
  }
}

std::string exact_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Mission build_mission(const StoredPlan& plan, const std::string& plan_file,
                      const MissionOptions& options) {
  options.validate();
  const std::string status = plan.json.value("status", std::string("unknown"));
  if (plan.guards.empty()) {
    throw InputError(plan_file, "the plan has no guards (status " + status + "): nothing to fly");
  }
  if (plan.path.empty() || plan.tour.empty()) {
    throw InputError(plan_file, "the plan has no path (status " + status +
                                    "): it was planned without connecting its guards, or none "
                                    "is reachable; nothing to fly");
  }
  Mission m;
  m.options = options;
  m.source = plan_file;
  const LocalFrame frame(options.origin);
  m.home = options.home_local == Vec3::Zero() ? options.origin : frame.to_geo(options.home_local);

  // Waypoints: the path's vertices, consecutive duplicates merged.
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    if (!m.waypoints.empty() &&
        (plan.path[i] - m.waypoints.back().local).norm() <= kWaypointMergeDistance)
      continue;
    MissionWaypoint w;
    w.local = plan.path[i];
    w.path_index = i;
    m.waypoints.push_back(w);
  }
  // Guards in tour order: the path passes exactly through each, in that order (a closed path
  // comes back to the first one, which is not photographed twice).
  {
    std::size_t t = 0, wp = 0;
    for (std::size_t i = 0; i < plan.path.size() && t < plan.tour.size(); ++i) {
      while (wp + 1 < m.waypoints.size() && m.waypoints[wp + 1].path_index <= i) ++wp;
      const std::size_t g = plan.tour[t];
      if ((plan.path[i] - plan.guards[g]).norm() <= kWaypointMergeDistance &&
          m.waypoints[wp].guard < 0) {
        m.waypoints[wp].guard = static_cast<std::int64_t>(g);
        ++t;
      }
    }
    if (t < plan.tour.size()) {
      throw InputError(plan_file, "field 'path': does not pass through guard " +
                                      std::to_string(plan.tour[t]) + " of the tour");
    }
  }

  double pitch_min = options.pitch_min_deg, pitch_max = options.pitch_max_deg;
  if (const auto& c = plan.json.at("constraints"); c.contains("pitch_range_deg") &&
                                                   c["pitch_range_deg"].is_array() &&
                                                   c["pitch_range_deg"].size() == 2) {
    pitch_min = c["pitch_range_deg"][0].get<double>();
    pitch_max = c["pitch_range_deg"][1].get<double>();
  }

  const std::size_t n = m.waypoints.size();
  double last_heading = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    MissionWaypoint& w = m.waypoints[k];
    w.geo = frame.to_geo(w.local);
    w.rel_alt = w.geo.alt - m.home.alt;
    // Along the path: towards the next waypoint (the last keeps the final leg's direction).
    Vec3 leg = Vec3::Zero();
    if (k + 1 < n) leg = m.waypoints[k + 1].local - w.local;
    else if (n > 1) leg = w.local - m.waypoints[k - 1].local;
    const double path_heading = compass_heading_deg(frame.direction_at(w.local, leg), last_heading);
    last_heading = path_heading;
    w.heading_deg = path_heading;
    if (w.guard < 0) continue;
    const json& gj = plan.json.at("guards").at(static_cast<std::size_t>(w.guard));
    const auto view = guard_view(gj, plan.guards[static_cast<std::size_t>(w.guard)], w.view);
    if (view) {
      const Vec3 d = frame.direction_at(w.local, *view);
      w.camera_heading_deg = compass_heading_deg(d, path_heading);
      w.gimbal_pitch_deg = std::clamp(elevation_deg(d), pitch_min, pitch_max);
    } else {
      ++m.guards_without_view;
      w.camera_heading_deg = path_heading;
      w.gimbal_pitch_deg = std::clamp(0.0, pitch_min, pitch_max);
    }
    if (options.heading == HeadingMode::Guard) w.heading_deg = w.camera_heading_deg;
    w.gimbal_yaw_deg = wrap180(w.camera_heading_deg - w.heading_deg);
  }

  m.takeoff_alt = options.takeoff_alt >= 0.0 ? options.takeoff_alt : std::max(2.0, m.waypoints[0].rel_alt);

  // MAVLink items. At a guard: the waypoint (heading in param 4, hold in param 1), then its
  // photo, as QGroundControl's camera section lays them out. Each guard's gimbal command is
  // sent early, right after the previous guard's photo, so the gimbal has settled on arrival.
  std::vector<std::size_t> guard_wps;
  for (std::size_t k = 0; k < n; ++k) {
    if (m.waypoints[k].guard >= 0) guard_wps.push_back(k);
  }
  auto mount = [&](std::size_t k) {
    const MissionWaypoint& w = m.waypoints[k];
    return item(mav::kDoMountControl, mav::kFrameMission,
                {w.gimbal_pitch_deg, 0.0, w.gimbal_yaw_deg, 0.0, 0.0, 0.0,
                 static_cast<double>(mav::kMountModeMavlinkTargeting)},
                static_cast<std::int64_t>(k));
  };
  const MissionWaypoint& first = m.waypoints.front();
  m.items.push_back(item(mav::kNavTakeoff, mav::kFrameGlobalRelativeAlt,
                         {0.0, 0.0, 0.0, first.heading_deg, m.home.lat, m.home.lon, m.takeoff_alt}));
  // Param 1 = 1: ground speed (multicopters), param 3 = -1: throttle unchanged.
  m.items.push_back(item(mav::kDoChangeSpeed, mav::kFrameMission, {1.0, options.speed, -1.0, 0, 0, 0, 0}));
  std::size_t next_guard = 0;
  if (!guard_wps.empty()) m.items.push_back(mount(guard_wps[0]));
  for (std::size_t k = 0; k < n; ++k) {
    const MissionWaypoint& w = m.waypoints[k];
    const bool guard = w.guard >= 0;
    m.items.push_back(item(mav::kNavWaypoint, mav::kFrameGlobalRelativeAlt,
                           {guard ? options.hold_s : 0.0, 0.0, 0.0, w.heading_deg, w.geo.lat,
                            w.geo.lon, w.rel_alt},
                           static_cast<std::int64_t>(k)));
    if (!guard) continue;
    // Param 3 = 1: one image; param 2 = 0: no interval.
    m.items.push_back(item(mav::kImageStartCapture, mav::kFrameMission, {0, 0, 1, 0, 0, 0, 0},
                           static_cast<std::int64_t>(k)));
    ++next_guard;
    if (next_guard < guard_wps.size()) m.items.push_back(mount(guard_wps[next_guard]));
  }
  if (options.end == MissionEnd::Land) {
    m.items.push_back(item(mav::kNavLand, mav::kFrameGlobalRelativeAlt,
                           {0, 0, 0, m.waypoints.back().heading_deg, m.home.lat, m.home.lon, 0}));
  } else {
    m.items.push_back(item(mav::kNavReturnToLaunch, mav::kFrameMission, {0, 0, 0, 0, 0, 0, 0}));
  }
  return m;
}

void add_footprint(Mission& m, const Mesh& mesh) {
  const LocalFrame frame(m.options.origin);
  m.footprint.clear();
  for (Vec3 p : convex_hull_xy(mesh.vertices)) {
    p.z() = mesh.bbox.min.z();
    m.footprint.push_back(frame.to_geo(p));
  }
}

}  // namespace sightline::io
