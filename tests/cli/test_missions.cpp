// Missions (sightline export): every written file is parsed back and converted to the model
// frame with an independent WGS84 implementation written here, then compared with the plan.
#include <sys/stat.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <array>
#include <functional>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/geometry/convex_hull.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/planner.hpp"
#include "io/geodesy.hpp"
#include "io/plan_json.hpp"
#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/scenes.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using json = nlohmann::json;

namespace {

// ---- Independent WGS84 (not GeographicLib): geodetic -> ECEF -> ENU at an origin. ----
constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
constexpr double kE2 = kF * (2.0 - kF);

Vec3 ecef(double lat_deg, double lon_deg, double h) {
  const double p = deg_to_rad(lat_deg), l = deg_to_rad(lon_deg);
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(p) * std::sin(p));
  return {(n + h) * std::cos(p) * std::cos(l), (n + h) * std::cos(p) * std::sin(l),
          (n * (1.0 - kE2) + h) * std::sin(p)};
}

// Rows: east, north, up at (lat, lon).
Eigen::Matrix3d enu_axes(double lat_deg, double lon_deg) {
  const double p = deg_to_rad(lat_deg), l = deg_to_rad(lon_deg);
  Eigen::Matrix3d r;
  r << -std::sin(l), std::cos(l), 0.0,
       -std::sin(p) * std::cos(l), -std::sin(p) * std::sin(l), std::cos(p),
       std::cos(p) * std::cos(l), std::cos(p) * std::sin(l), std::sin(p);
  return r;
}

struct Origin {
  double lat, lon, alt;
};

Vec3 to_enu(const Origin& o, double lat, double lon, double alt) {
  return enu_axes(o.lat, o.lon) * (ecef(lat, lon, alt) - ecef(o.lat, o.lon, o.alt));
}

// Compass heading at (lat, lon) of a direction given in the origin's ENU axes.
double heading_at(const Origin& o, double lat, double lon, const Vec3& d) {
  const Vec3 local = enu_axes(lat, lon) * (enu_axes(o.lat, o.lon).transpose() * d);
  double h = rad_to_deg(std::atan2(local.x(), local.y()));
  return h < 0 ? h + 360.0 : h;
}
double elevation_at(const Origin& o, double lat, double lon, const Vec3& d) {
  const Vec3 local = enu_axes(lat, lon) * (enu_axes(o.lat, o.lon).transpose() * d);
  return rad_to_deg(std::atan2(local.z(), std::hypot(local.x(), local.y())));
}

double angle_diff(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

std::string exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Two boxes about 860 m from the origin, where a flat-earth conversion is off by ~6 cm in height.
Plan far_plan(Mesh& mesh, PlanOptions& o) {
  RawMesh raw = test::box_raw({700, 500, 0}, {704, 503, 3});
  test::append(raw, test::box_raw({708, 500, 0}, {710, 504, 5}));
  mesh = build_mesh(raw);
  o.sensor.max_incidence_deg = 75;
  o.sensor.max_range = 8;
  o.patches.patch_size = 1.0;
  o.free_space.margin = 3.0;
  o.threads = 1;
  o.guards.candidates = 20;
  return plan_inspection(mesh, o);
}

struct PlanFile {
  test::TempDir dir;
  std::filesystem::path path;
  json doc;
};

// plan.json of far_plan, optionally edited before it is written.
void write_plan(PlanFile& f, const std::function<void(json&)>& edit = {}) {
  Mesh mesh;
  PlanOptions o;
  const Plan plan = far_plan(mesh, o);
  f.doc = json::parse(io::json_text(io::plan_to_json(mesh, plan, o, {"boxes.obj", 1.0, 0.0})));
  if (edit) edit(f.doc);
  f.path = f.dir.write("plan.json", f.doc.dump(2));
}

// The plan's path with consecutive duplicates merged (what the waypoints stand for), and which
// merged vertex photographs which guard (tour order, each once).
struct Expected {
  std::vector<Vec3> vertices;
  std::vector<int> guard;  // per vertex, -1 or the guard id
};

Expected expected_waypoints(const json& plan) {
  Expected e;
  std::vector<Vec3> path;
  for (const auto& p : plan["path"]) path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  const auto tour = plan["tour"].get<std::vector<int>>();
  std::size_t t = 0;
  for (const auto& p : path) {
    const bool dup = !e.vertices.empty() && (p - e.vertices.back()).norm() <= 1e-6;
    if (!dup) {
      e.vertices.push_back(p);
      e.guard.push_back(-1);
    }
    if (t < tour.size()) {
      const auto& g = plan["guards"][static_cast<std::size_t>(tour[t])]["position"];
      if ((p - Vec3(g[0], g[1], g[2])).norm() <= 1e-6 && e.guard.back() < 0) e.guard.back() = tour[t++];
    }
  }
  return e;
}

// The expected camera direction of guard g: towards its first-covered centroid.
Vec3 expected_view(const json& plan, int g) {
  const auto& j = plan["guards"][static_cast<std::size_t>(g)];
  const Vec3 p(j["position"][0], j["position"][1], j["position"][2]);
  const Vec3 c(j["new_area_centroid"][0], j["new_area_centroid"][1], j["new_area_centroid"][2]);
  return c - p;
}

const Origin kOrigin{47.3977, 8.5456, 488.0};
const std::string kOriginFlag = "--origin=47.3977,8.5456,488";

// `sightline export PLAN -o OUT FLAGS --origin=...` (stderr captured).
test::CliResult run_export(const std::filesystem::path& plan, const std::filesystem::path& out,
                           const std::string& flags = "") {
  // These plans fly under their boxes' base (z < 0, the default workspace reaches below it);
  // the refusal such a mission gets by default is tested in test_up_axis_cli.cpp.
  return test::run_cli("export " + test::shell_quote(plan.string()) + " -o " +
                           test::shell_quote(out.string()) + " " + flags + " " + kOriginFlag +
                           " --allow-below-origin",
                       true);
}

// QGroundControl's required keys and types, as read from its loader (docs/missions.md):
// PlanMasterController::loadFromFile, JsonHelper::validateExternalQGCJsonFile,
// MissionController::_loadJsonMissionFileV2, MissionItem::load, GeoFenceController::load,
// RallyPointController::load.
void check_qgc_keys(const json& plan) {
  REQUIRE(plan.is_object());
  CHECK(plan.at("fileType") == "Plan");
  CHECK(plan.at("groundStation").is_string());
  CHECK(plan.at("version") == 1);
  const json& m = plan.at("mission");
  REQUIRE(m.is_object());
  CHECK(m.at("version") == 2);
  CHECK(m.at("firmwareType").is_number());
  for (const char* optional : {"vehicleType", "cruiseSpeed", "hoverSpeed", "globalPlanAltitudeMode"}) {
    if (m.contains(optional)) CHECK(m.at(optional).is_number());
  }
  REQUIRE(m.at("plannedHomePosition").is_array());
  CHECK(m.at("plannedHomePosition").size() == 3);
  REQUIRE(m.at("items").is_array());
  for (const json& it : m.at("items")) {
    CHECK(it.at("type") == "SimpleItem");
    CHECK(it.at("frame").is_number());
    CHECK(it.at("command").is_number());
    CHECK(it.at("autoContinue").is_boolean());
    if (it.contains("doJumpId")) CHECK(it.at("doJumpId").is_number());
    REQUIRE(it.at("params").is_array());
    REQUIRE(it.at("params").size() == 7);
    for (const json& p : it.at("params")) CHECK((p.is_number() || p.is_null()));
  }
  const json& fence = plan.at("geoFence");
  CHECK(fence.at("version") == 2);
  CHECK(fence.at("circles").is_array());
  CHECK(fence.at("polygons").is_array());
  const json& rally = plan.at("rallyPoints");
  CHECK(rally.at("version") == 2);
  CHECK(rally.at("points").is_array());
}

// One item as both the .plan and the .waypoints give it.
struct Item {
  int command, frame;
  std::array<double, 7> p;
};

void check_positions(const std::vector<Item>& items, const Expected& e, double home_alt) {
  std::size_t k = 0;
  for (const Item& it : items) {
    if (it.command != 16) continue;
    REQUIRE(k < e.vertices.size());
    CHECK(it.frame == 3);
    const Vec3 enu = to_enu(kOrigin, it.p[4], it.p[5], home_alt + it.p[6]);
    CHECK((enu - e.vertices[k]).norm() < 0.01);
    ++k;
  }
  CHECK(k == e.vertices.size());
}

// Guards: waypoint heading towards the first-covered centroid; its gimbal command (sent after
// the previous photo) pitches towards it; one photo right after the waypoint.
void check_guards(const std::vector<Item>& items, const Expected& e, const json& plan) {
  std::size_t k = 0, photos = 0;
  const Item* pending_mount = nullptr;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    if (it.command == 205) {
      CHECK(pending_mount == nullptr);
      pending_mount = &it;
    }
    if (it.command != 16) continue;
    const int g = e.guard[k++];
    if (g < 0) continue;
    const Vec3 view = expected_view(plan, g);
    CHECK(angle_diff(it.p[3], heading_at(kOrigin, it.p[4], it.p[5], view)) < 0.1);
    REQUIRE(pending_mount != nullptr);
    CHECK(pending_mount->p[0] == Approx(std::clamp(elevation_at(kOrigin, it.p[4], it.p[5], view), -90.0, 30.0)).margin(0.1));
    CHECK(pending_mount->p[2] == Approx(0.0).margin(1e-9));  // guard mode: the vehicle turns
    CHECK(pending_mount->p[6] == 2);                          // MAV_MOUNT_MODE_MAVLINK_TARGETING
    pending_mount = nullptr;
    REQUIRE(i + 1 < items.size());
    CHECK(items[i + 1].command == 2000);
    CHECK(items[i + 1].p[2] == 1);  // one image
    ++photos;
  }
  CHECK(photos == plan["tour"].size());
  CHECK(pending_mount == nullptr);
}

std::vector<Item> qgc_items(const json& plan) {
  std::vector<Item> out;
  for (const json& it : plan["mission"]["items"]) {
    Item x{it["command"], it["frame"], {}};
    for (int i = 0; i < 7; ++i) x.p[static_cast<std::size_t>(i)] = it["params"][static_cast<std::size_t>(i)].is_null() ? NAN : it["params"][static_cast<std::size_t>(i)].get<double>();
    out.push_back(x);
  }
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string f;
  while (std::getline(in, f, sep)) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("independent WGS84: the ECEF of (0 deg, 0 deg, 0 m) is (6378137, 0, 0)", "[missions]") {
  const Vec3 p = ecef(0, 0, 0);
  CHECK(p.x() == 6378137.0);
  CHECK(p.y() == 0.0);
  CHECK(p.z() == 0.0);
  double x, y, z;
  GeographicLib::Geocentric::WGS84().Forward(0, 0, 0, x, y, z);
  CHECK(x == Approx(6378137.0).margin(1e-6));
  // The pole: b = a (1 - f).
  CHECK(ecef(90, 0, 0).z() == Approx(kA * (1 - kF)).margin(1e-6));
}

TEST_CASE("1 km east of (47.3977, 8.5456) matches GeographicLib and the independent WGS84",
          "[missions]") {
  const io::LocalFrame frame({47.3977, 8.5456, 0.0});
  const io::GeoPoint g = frame.to_geo({1000, 0, 0});
  double lat, lon, h;
  GeographicLib::LocalCartesian(47.3977, 8.5456, 0.0).Reverse(1000, 0, 0, lat, lon, h);
  CHECK(g.lat == lat);
  CHECK(g.lon == lon);
  CHECK(g.alt == h);
  // Independently: back to (1000, 0, 0) within a millimetre.
  CHECK((to_enu({47.3977, 8.5456, 0.0}, g.lat, g.lon, g.alt) - Vec3(1000, 0, 0)).norm() < 1e-3);
  // The prime vertical (radius N) curves away under the tangent plane: h = 1000^2 / (2 N).
  const double s = std::sin(deg_to_rad(47.3977));
  const double n = kA / std::sqrt(1 - kE2 * s * s);
  CHECK(g.alt == Approx(1e6 / (2 * n)).margin(1e-4));
  // On the ellipsoid it is ~1000 m away, almost due east (the geodesic's azimuth).
  double dist, azi1, azi2;
  GeographicLib::Geodesic::WGS84().Inverse(47.3977, 8.5456, g.lat, g.lon, dist, azi1, azi2);
  CHECK(dist == Approx(1000.0).margin(1e-3));
  CHECK(azi1 == Approx(90.0).margin(0.01));
  // Round trip through the frame itself.
  CHECK((frame.to_local(g) - Vec3(1000, 0, 0)).norm() < 1e-9);
}

TEST_CASE("plan.json: each guard's first-covered centroid partitions the covered surface",
          "[missions]") {
  Mesh mesh;
  PlanOptions o;
  const Plan plan = far_plan(mesh, o);
  const auto j = io::plan_to_json(mesh, plan, o, {"boxes.obj", 1.0, 0.0});
  REQUIRE(plan.guards.guards.size() >= 2);
  // Brute force: the first moment of every covered patch equals the sum of new_area x centroid.
  Vec3 moment = Vec3::Zero();
  double area = 0;
  for (std::size_t i = 0; i < plan.patches.count(); ++i) {
    if (!plan.guards.covered[i]) continue;
    moment += plan.patches.patches[i].area * plan.patches.patches[i].centre;
    area += plan.patches.patches[i].area;
  }
  Vec3 sum = Vec3::Zero();
  for (std::size_t g = 0; g < plan.guards.guards.size(); ++g) {
    const auto& c = j["guards"][g]["new_area_centroid"];
    const double a = j["guards"][g]["new_area"].get<double>();
    if (a == 0.0) {
      CHECK(c.is_null());
      continue;
    }
    const Vec3 v(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
    // The centroid of a piece of surface lies in its hull.
    CHECK(((v - mesh.bbox.min).minCoeff() >= -1e-9 && (mesh.bbox.max - v).minCoeff() >= -1e-9));
    sum += a * v;
  }
  CHECK(area == Approx(plan.guards.covered_measure));
  CHECK((sum - moment).norm() < 1e-6 * moment.norm());
}

TEST_CASE("export round trip: .plan, .waypoints, .kml and .csv put every waypoint on its path "
          "vertex and aim every guard", "[missions]") {
  PlanFile f;
  write_plan(f);
  const Expected e = expected_waypoints(f.doc);
  REQUIRE(e.vertices.size() >= 3);
  const auto out = f.dir.path() / "out";
  const auto r = run_export(f.path, out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);

  SECTION("QGroundControl .plan") {
    const json plan = json::parse(test::read_text(out / "mission.plan"));
    check_qgc_keys(plan);
    const auto& home = plan["mission"]["plannedHomePosition"];
    CHECK(home[0] == kOrigin.lat);
    CHECK(home[1] == kOrigin.lon);
    CHECK(home[2] == kOrigin.alt);
    const auto items = qgc_items(plan);
    REQUIRE(items.size() >= 3);
    CHECK(items.front().command == 22);  // takeoff first
    CHECK(items.back().command == 20);   // return to launch last (the default)
    check_positions(items, e, kOrigin.alt);
    check_guards(items, e, f.doc);
  }
  SECTION("MAVLink .waypoints (QGC WPL 110)") {
    const auto lines = split(test::read_text(out / "mission.waypoints"), '\n');
    REQUIRE(lines.size() >= 2);
    CHECK(lines[0] == "QGC WPL 110");
    std::vector<Item> items;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto c = split(lines[i], '\t');
      REQUIRE(c.size() == 12);
      CHECK(std::stoul(c[0]) == i - 1);  // sequence numbers from 0 (home)
      Item x{std::stoi(c[3]), std::stoi(c[2]), {}};
      for (std::size_t p = 0; p < 7; ++p) x.p[p] = std::stod(c[4 + p]);
      CHECK(c[11] == "1");
      if (i == 1) {  // home: absolute altitude at the origin
        CHECK(c[1] == "1");
        CHECK(x.frame == 0);
        CHECK((to_enu(kOrigin, x.p[4], x.p[5], x.p[6])).norm() < 0.01);
        continue;
      }
      items.push_back(x);
    }
    // The same items as the .plan.
    const auto plan_items = qgc_items(json::parse(test::read_text(out / "mission.plan")));
    REQUIRE(items.size() == plan_items.size());
    for (std::size_t i = 0; i < items.size(); ++i) CHECK(items[i].command == plan_items[i].command);
    check_positions(items, e, kOrigin.alt);
    check_guards(items, e, f.doc);
  }
  SECTION("KML through a real XML parser") {
    pugi::xml_document doc;
    REQUIRE(doc.load_file((out / "mission.kml").c_str()));
    const auto document = doc.child("kml").child("Document");
    REQUIRE(document);
    std::size_t guards = 0, lines = 0;
    for (auto pm : document.children("Placemark")) {
      if (auto ls = pm.child("LineString")) {
        ++lines;
        CHECK(std::string(ls.child_value("altitudeMode")) == "absolute");
        std::stringstream coords(ls.child_value("coordinates"));
        std::string tuple;
        std::size_t k = 0;
        while (coords >> tuple) {
          const auto c = split(tuple, ',');
          REQUIRE(c.size() == 3);
          REQUIRE(k < e.vertices.size());
          // lon,lat,alt with alt above mean sea level (the origin's altitude basis).
          CHECK((to_enu(kOrigin, std::stod(c[1]), std::stod(c[0]), std::stod(c[2])) - e.vertices[k]).norm() < 0.01);
          ++k;
        }
        CHECK(k == e.vertices.size());
      } else if (std::string(pm.child_value("name")).rfind("Guard ", 0) == 0) {
        ++guards;
      }
    }
    CHECK(lines == 1);
    CHECK(guards == f.doc["tour"].size());
  }
  SECTION("CSV") {
    const auto lines = split(test::read_text(out / "mission.csv"), '\n');
    REQUIRE(lines.size() == e.vertices.size() + 1);
    CHECK(lines[0] == "index,lat,lon,alt_m,heading_deg,gimbal_pitch_deg,photo");
    std::size_t photos = 0;
    for (std::size_t k = 0; k < e.vertices.size(); ++k) {
      const auto c = split(lines[k + 1], ',');
      REQUIRE(c.size() == 7);
      const double lat = std::stod(c[1]), lon = std::stod(c[2]);
      CHECK((to_enu(kOrigin, lat, lon, kOrigin.alt + std::stod(c[3])) - e.vertices[k]).norm() < 0.01);
      CHECK(c[6] == (e.guard[k] >= 0 ? "1" : "0"));
      if (e.guard[k] >= 0) {
        ++photos;
        const Vec3 view = expected_view(f.doc, e.guard[k]);
        CHECK(angle_diff(std::stod(c[4]), heading_at(kOrigin, lat, lon, view)) < 0.1);
        CHECK(std::stod(c[5]) == Approx(std::clamp(elevation_at(kOrigin, lat, lon, view), -90.0, 30.0)).margin(0.1));
      }
    }
    CHECK(photos == f.doc["tour"].size());
  }
}

TEST_CASE("GDAL's ogrinfo reads the KML: the LineString has one point per path vertex", "[missions]") {
  if (std::system("command -v ogrinfo >/dev/null 2>&1") != 0) {
    WARN("ogrinfo (Debian gdal-bin) is not installed: skipping the GDAL check");
    return;
  }
  PlanFile f;
  write_plan(f);
  const Expected e = expected_waypoints(f.doc);
  const auto out = f.dir.path() / "out";
  REQUIRE(run_export(f.path, out, "--format kml").exit_code == 0);
  const std::string cmd = "ogrinfo -ro -al " + test::shell_quote((out / "mission.kml").string()) + " 2>&1";
  std::string text;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) text.append(buf, n);
  REQUIRE(::pclose(pipe) == 0);
  INFO(text);
  const auto at = text.find("LINESTRING Z (");
  REQUIRE(at != std::string::npos);
  const auto end = text.find(')', at);
  const std::string points = text.substr(at, end - at);
  CHECK(static_cast<std::size_t>(std::count(points.begin(), points.end(), ',')) + 1 == e.vertices.size());
  CHECK(std::count(text.begin(), text.end(), '\n') > 0);
  std::size_t point_features = 0;
  for (std::size_t p = text.find("POINT Z ("); p != std::string::npos; p = text.find("POINT Z (", p + 1)) ++point_features;
  CHECK(point_features == f.doc["tour"].size() + 2);  // guards, home and start
}

TEST_CASE("export: camera view directions and gimbal limits from the plan are used", "[missions]") {
  PlanFile f;
  write_plan(f, [](json& j) {
    // Guard 0 looks due north along the model's y axis, guard 1 down-east at -45 degrees, with
    // camera limits that clamp it to -30.
    j["guards"][0]["direction"] = {0.0, 1.0, 0.0};
    j["guards"][1]["yaw_deg"] = 0.0;
    j["guards"][1]["pitch_deg"] = -45.0;
    j["constraints"]["pitch_range_deg"] = {-30.0, 10.0};
  });
  const Expected e = expected_waypoints(f.doc);
  const auto out = f.dir.path() / "out";
  REQUIRE(run_export(f.path, out, "--format qgc").exit_code == 0);
  const auto items = qgc_items(json::parse(test::read_text(out / "mission.plan")));
  std::size_t k = 0, seen = 0;
  double mount_pitch = NAN;
  for (const Item& it : items) {
    if (it.command == 205) mount_pitch = it.p[0];
    if (it.command != 16) continue;
    const int g = e.guard[k++];
    if (g == 0) {
      // North of the origin's axes, seen from ~0.9 km away: the meridian convergence is ~0.01 deg.
      CHECK(angle_diff(it.p[3], heading_at(kOrigin, it.p[4], it.p[5], {0, 1, 0})) < 0.1);
      CHECK(angle_diff(it.p[3], 0.0) < 0.1);
      CHECK(mount_pitch == Approx(0.0).margin(0.1));
      ++seen;
    } else if (g == 1) {
      CHECK(angle_diff(it.p[3], 90.0) < 0.1);
      CHECK(mount_pitch == Approx(-30.0).margin(1e-9));
      ++seen;
    }
  }
  CHECK(seen == 2);
}

TEST_CASE("export --heading-mode path: the vehicle faces along the path, the gimbal yaws",
          "[missions]") {
  PlanFile f;
  write_plan(f);
  const Expected e = expected_waypoints(f.doc);
  const auto out = f.dir.path() / "out";
  REQUIRE(run_export(f.path, out, "--format qgc --heading-mode path --end land").exit_code == 0);
  const auto items = qgc_items(json::parse(test::read_text(out / "mission.plan")));
  CHECK(items.back().command == 21);  // land
  std::vector<const Item*> wps;
  for (const Item& it : items) {
    if (it.command == 16) wps.push_back(&it);
  }
  REQUIRE(wps.size() == e.vertices.size());
  std::size_t k = 0;
  double mount_yaw = NAN;
  for (const Item& it : items) {
    if (it.command == 205) mount_yaw = it.p[2];
    if (it.command != 16) continue;
    if (k + 1 < e.vertices.size()) {
      const Vec3 leg = e.vertices[k + 1] - e.vertices[k];
      if (std::hypot(leg.x(), leg.y()) > 1e-3) CHECK(angle_diff(it.p[3], heading_at(kOrigin, it.p[4], it.p[5], leg)) < 0.1);
    }
    if (e.guard[k] >= 0) {
      const Vec3 view = expected_view(f.doc, e.guard[k]);
      CHECK(angle_diff(it.p[3] + mount_yaw, heading_at(kOrigin, it.p[4], it.p[5], view)) < 0.1);
    }
    ++k;
  }
}

TEST_CASE("export: bad input is refused with the flag or the reason", "[missions]") {
  PlanFile f;
  write_plan(f);
  const std::string base = "export " + test::shell_quote(f.path.string()) + " -o " +
                           test::shell_quote((f.dir.path() / "out").string());
  SECTION("missing --origin names the flag") {
    const auto r = test::run_cli(base, true);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--origin") != std::string::npos);
  }
  SECTION("latitude, longitude out of range and non-numbers are usage errors") {
    for (const char* bad : {"--origin=-90.5,8,500", "--origin=47,180.01,500", "--origin=abc,8,500",
                            "--origin=47,8"}) {
      const auto r = test::run_cli(base + " " + bad, true);
      INFO(bad << ": " << r.output);
      CHECK(r.exit_code == 2);
      CHECK(r.output.find("--origin") != std::string::npos);
    }
    const auto r = test::run_cli(base + " " + kOriginFlag + " --format qgc,gpx", true);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--format") != std::string::npos);
  }
  SECTION("a plan with no path or no guards is refused with a clear message") {
    PlanFile no_path;
    write_plan(no_path, [](json& j) {
      j["path"] = json::array();
      j["tour"] = json::array();
    });
    auto r = run_export(no_path.path, no_path.dir.path() / "out");
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("no path") != std::string::npos);
    CHECK(!std::filesystem::exists(no_path.dir.path() / "out" / "mission.plan"));
    PlanFile no_guards;
    write_plan(no_guards, [](json& j) {
      j["guards"] = json::array();
      j["path"] = json::array();
      j["tour"] = json::array();
      j["status"] = "time_limit";
    });
    r = run_export(no_guards.path, no_guards.dir.path() / "out");
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("no guards") != std::string::npos);
    CHECK(r.output.find("time_limit") != std::string::npos);
  }
  SECTION("existing files are replaced atomically (a new file renamed over the old)") {
    const auto out = f.dir.path() / "out";
    std::filesystem::create_directories(out);
    const auto target = out / "mission.plan";
    std::ofstream(target) << "old";
    struct stat before{}, after{};
    REQUIRE(::stat(target.c_str(), &before) == 0);
    REQUIRE(test::run_cli(base + " " + kOriginFlag + " --allow-below-origin", true).exit_code == 0);
    REQUIRE(::stat(target.c_str(), &after) == 0);
    CHECK(before.st_ino != after.st_ino);
    CHECK(test::read_text(target).rfind("{", 0) == 0);
    for (const auto& entry : std::filesystem::directory_iterator(out)) {
      CHECK(entry.path().filename().string().find(".tmp") == std::string::npos);
    }
  }
}

TEST_CASE("plan --export writes the chosen mission files beside plan.json", "[missions]") {
  test::TempDir dir;
  // A 2 m cube as OBJ, planned coarsely.
  std::string obj;
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string(i & 1 ? 2 : 0) + " " + std::to_string(i & 2 ? 2 : 0) + " " +
           std::to_string(i & 4 ? 2 : 0) + "\n";
  }
  const auto raw = test::box_raw({0, 0, 0}, {2, 2, 2});
  for (const auto& t : raw.triangles) obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  const auto mesh = dir.write("cube.obj", obj);
  const auto out = dir.path() / "out";
  const std::string base = "plan " + test::shell_quote(mesh.string()) + " -o " +
                           test::shell_quote(out.string()) +
                           " --no-render --threads 1 --patch-size 0.7 --margin 2 --max-range 4";
  SECTION("--export without --origin fails before planning") {
    const auto r = test::run_cli(base + " --export qgc,kml", true);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--origin") != std::string::npos);
    CHECK(!std::filesystem::exists(out / "plan.json"));
  }
  SECTION("qgc,kml") {
    const auto r =
        test::run_cli(base + " --export qgc,kml --allow-below-origin " + kOriginFlag, true);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(std::filesystem::exists(out / "plan.json"));
    check_qgc_keys(json::parse(test::read_text(out / "mission.plan")));
    pugi::xml_document doc;
    CHECK(doc.load_file((out / "mission.kml").c_str()));
    CHECK(!std::filesystem::exists(out / "mission.waypoints"));
    CHECK(!std::filesystem::exists(out / "mission.csv"));
  }
}

TEST_CASE("planar plans aim guards at the wall pieces they covered first", "[missions]") {
  test::TempDir dir;
  const auto out = dir.path() / "h2";
  REQUIRE(test::run_cli("plan " + test::shell_quote(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/hilbert2.geojson") +
                            " -o " + test::shell_quote(out.string()) + " --no-render --export csv " + kOriginFlag,
                        true).exit_code == 0);
  const json plan = json::parse(test::read_text(out / "plan.json"));
  REQUIRE(plan["guards"].size() >= 2);
  double length = 0.0;
  for (const auto& g : plan["guards"]) {
    if (g["new_area"].get<double>() == 0.0) continue;
    REQUIRE(g["new_area_centroid"].is_array());
    CHECK(g["new_area_centroid"][2] == 0.0);  // in the floor plan's plane
    length += g["new_area"].get<double>();
  }
  CHECK(length == Approx(plan["coverage"]["covered_area"].get<double>()));
  // Level view: every photo row has a gimbal pitch of ~0 (the walls are at the guards' height).
  const auto lines = split(test::read_text(out / "mission.csv"), '\n');
  std::size_t photos = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto c = split(lines[i], ',');
    if (c[6] != "1") continue;
    ++photos;
    CHECK(std::abs(std::stod(c[5])) < 0.01);
  }
  CHECK(photos == plan["tour"].size());
}

TEST_CASE("floor-plan sector guards look along their heading", "[missions]") {
  test::TempDir dir;
  const auto out = dir.path() / "h2";
  // Heading 30 degrees from +x (east) towards +y (north) is compass 60 degrees.
  REQUIRE(test::run_cli("plan " + test::shell_quote(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/hilbert2.geojson") +
                            " -o " + test::shell_quote(out.string()) +
                            " --no-render --fov 120 --yaw fixed:30 --export csv " + kOriginFlag,
                        true).exit_code == 0);
  const json plan = json::parse(test::read_text(out / "plan.json"));
  REQUIRE(!plan["guards"].empty());
  const auto lines = split(test::read_text(out / "mission.csv"), '\n');
  std::size_t photos = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto c = split(lines[i], ',');
    if (c.size() < 7 || c[6] != "1") continue;
    ++photos;
    CHECK(std::stod(c[4]) == Approx(60.0).margin(0.01));
    CHECK(std::abs(std::stod(c[5])) < 0.01);
  }
  CHECK(photos == plan["tour"].size());
}

TEST_CASE("origin validation: latitude within -90..90, longitude within -180..180, finite numbers",
          "[missions]") {
  for (const io::GeoPoint ok : {io::GeoPoint{90, 180, 0}, io::GeoPoint{-90, -180, -400}, io::GeoPoint{0, 0, 9000}}) {
    CHECK_NOTHROW(io::validate_geo_point(ok, "--origin"));
  }
  for (const io::GeoPoint bad : {io::GeoPoint{90.000001, 0, 0}, io::GeoPoint{0, -180.000001, 0},
                                 io::GeoPoint{NAN, 0, 0}, io::GeoPoint{0, 0, INFINITY}}) {
    CHECK_THROWS_WITH(io::validate_geo_point(bad, "--origin"), Catch::Contains("--origin"));
  }
}

TEST_CASE("convex_hull_xy: corners only, counter-clockwise, interior and collinear points dropped",
          "[missions]") {
  std::vector<Vec3> pts = {{0, 0, 5}, {2, 0, 1}, {1, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 3}, {0, 1, 0}, {2, 2, 9}};
  const auto hull = convex_hull_xy(pts);
  REQUIRE(hull.size() == 4);
  CHECK(hull[0] == Vec3(0, 0, 0));
  CHECK(hull[1] == Vec3(2, 0, 0));
  CHECK(hull[2] == Vec3(2, 2, 0));
  CHECK(hull[3] == Vec3(0, 2, 0));
  CHECK(convex_hull_xy({{1, 1, 0}, {1, 1, 2}}).size() == 1);
}

TEST_CASE("export --footprint outlines the model in the KML", "[missions]") {
  PlanFile f;
  // The far_plan boxes as an OBJ the plan points at.
  RawMesh raw = test::box_raw({700, 500, 0}, {704, 503, 3});
  test::append(raw, test::box_raw({708, 500, 0}, {710, 504, 5}));
  std::string obj;
  for (const auto& v : raw.vertices) obj += "v " + exact(v.x()) + " " + exact(v.y()) + " " + exact(v.z()) + "\n";
  for (const auto& t : raw.triangles) obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  const auto mesh_file = f.dir.write("boxes.obj", obj);
  write_plan(f, [&](json& j) { j["input"]["mesh"] = mesh_file.string(); });
  const auto out = f.dir.path() / "out";
  const auto r = run_export(f.path, out, "--format kml --footprint");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  pugi::xml_document doc;
  REQUIRE(doc.load_file((out / "mission.kml").c_str()));
  const auto ring = doc.select_node("//Polygon/outerBoundaryIs/LinearRing/coordinates");
  REQUIRE(ring);
  std::stringstream coords(ring.node().child_value());
  std::vector<Vec3> points;
  std::string tuple;
  while (coords >> tuple) {
    const auto c = split(tuple, ',');
    REQUIRE(c.size() == 3);
    points.push_back(to_enu(kOrigin, std::stod(c[1]), std::stod(c[0]), std::stod(c[2])));
  }
  // The hull of the two boxes' footprints, on the ground (z = 0), as a closed ring.
  const std::vector<Vec3> expected = {{700, 500, 0}, {710, 500, 0}, {710, 504, 0}, {708, 504, 0}, {700, 503, 0}};
  REQUIRE(points.size() == expected.size() + 1);
  CHECK((points.front() - points.back()).norm() < 1e-6);
  for (const auto& e : expected) {
    CHECK(std::any_of(points.begin(), points.end(), [&](const Vec3& p) { return (p - e).norm() < 0.01; }));
  }
}

// ---- Sorties (issue 27): a tour split to fit a battery. ----
namespace {

// plan.json of two boxes a few metres from the origin, so sorties from home are short.
Mesh write_near_plan(PlanFile& f) {
  RawMesh raw = test::box_raw({4, 4, 0}, {8, 7, 3});
  test::append(raw, test::box_raw({12, 4, 0}, {14, 8, 5}));
  test::append(raw, test::box_raw({6, 11, 0}, {10, 13, 4}));
  const Mesh mesh = build_mesh(raw);
  PlanOptions o;
  o.sensor.max_incidence_deg = 75;
  o.sensor.max_range = 4;
  o.patches.patch_size = 1.0;
  o.free_space.margin = 3.0;
  o.threads = 1;
  o.guards.candidates = 20;
  const Plan plan = plan_inspection(mesh, o);
  f.doc = json::parse(io::json_text(io::plan_to_json(mesh, plan, o, {"boxes.obj", 1.0, 0.0})));
  f.path = f.dir.write("plan.json", f.doc.dump(2));
  // The mesh beside the plan, so export can prove straight transit legs clear.
  std::string obj;
  for (const auto& v : raw.vertices)
    obj += "v " + exact(v[0]) + " " + exact(v[1]) + " " + exact(v[2]) + "\n";
  for (const auto& t : raw.triangles) {
    obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  }
  f.dir.write("boxes.obj", obj);
  return mesh;
}

Vec3 json_vec(const json& p) {
  return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
}

struct SortieFile {
  std::vector<Vec3> waypoints;  // model frame (independent WGS84)
  std::vector<Vec3> photos;     // where each photo is taken
  std::size_t nav_waypoints = 0;
  double time_s = 0.0;  // recomputed under the documented model
};

// One mission_NN.plan: QGroundControl's loader keys, takeoff first and RTL last, and its flight
// time recomputed from the items alone (climb to the takeoff altitude, straight to the first
// waypoint, legs, a hold per photo, straight back home).
SortieFile read_sortie(const std::filesystem::path& file) {
  const json plan = json::parse(test::read_text(file));
  check_qgc_keys(plan);
  const auto items = qgc_items(plan);
  REQUIRE(items.size() >= 4);
  CHECK(items.front().command == 22);
  CHECK(items.back().command == 20);
  const auto& h = plan["mission"]["plannedHomePosition"];
  const Vec3 home = to_enu(kOrigin, h[0], h[1], h[2]);
  SortieFile s;
  double speed = 0.0, holds = 0.0, climb = items.front().p[6];
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    if (it.command == 178) speed = it.p[1];
    if (it.command == 16) {
      s.waypoints.push_back(to_enu(kOrigin, it.p[4], it.p[5], h[2].get<double>() + it.p[6]));
      ++s.nav_waypoints;
    }
    if (it.command == 2000) {
      REQUIRE(items[i - 1].command == 16);
      s.photos.push_back(s.waypoints.back());
      holds += items[i - 1].p[0];
    }
  }
  REQUIRE(speed > 0.0);
  REQUIRE(!s.waypoints.empty());
  double length = climb + (home + Vec3(0, 0, climb) - s.waypoints.front()).norm();
  for (std::size_t i = 0; i + 1 < s.waypoints.size(); ++i)
    length += (s.waypoints[i + 1] - s.waypoints[i]).norm();
  length += (s.waypoints.back() - home).norm();
  s.time_s = length / speed + holds;
  return s;
}

// Every leg of a sortie is a segment of the planned path (either direction) or a straight leg
// checked here independently: inside the workspace, crossing no triangle, at least the
// clearance from the surface at samples every clearance / 4 (every 5 cm without one).
void check_on_path(const SortieFile& s, const json& plan, const RayCaster& rc) {
  const Vec3 wmin = json_vec(plan["workspace"]["min"]), wmax = json_vec(plan["workspace"]["max"]);
  const double clearance = plan["constraints"]["clearance"].get<double>();
  auto clear = [&](const Vec3& a, const Vec3& b) {
    if (rc.occluded(a, b)) return false;
    const double step = clearance > 0 ? clearance / 4 : 0.05;
    const int steps = std::max(1, static_cast<int>((b - a).norm() / step));
    for (int k = 0; k <= steps; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / steps);
      if ((p.array() < wmin.array() - 1e-9).any() || (p.array() > wmax.array() + 1e-9).any())
        return false;
      if (rc.distance_to_surface(p) < clearance * (1 - 1e-6)) return false;
    }
    return true;
  };
  std::vector<Vec3> path;
  for (const auto& p : plan["path"]) path.push_back(json_vec(p));
  auto is_segment = [&](const Vec3& a, const Vec3& b) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      if (((path[i] - a).norm() < 0.01 && (path[i + 1] - b).norm() < 0.01) ||
          ((path[i] - b).norm() < 0.01 && (path[i + 1] - a).norm() < 0.01)) {
        return true;
      }
    }
    return false;
  };
  for (std::size_t i = 0; i + 1 < s.waypoints.size(); ++i) {
    INFO("leg " << i);
    CHECK((is_segment(s.waypoints[i], s.waypoints[i + 1]) ||
           clear(s.waypoints[i], s.waypoints[i + 1])));
  }
  CHECK((s.waypoints.front() - path.front()).norm() < 0.01);  // out through the path's start
  CHECK((s.waypoints.back() - path.front()).norm() < 0.01);   // and back through it
}

}  // namespace

TEST_CASE("export --max-flight-time: sorties that each fit, every photo once, on the path",
          "[missions][sorties]") {
  PlanFile f;
  const Mesh mesh = write_near_plan(f);
  const RayCaster rc(mesh);
  std::vector<Vec3> guards;
  for (const auto& g : f.doc["guards"]) guards.push_back(json_vec(g["position"]));
  REQUIRE(guards.size() >= 6);
  const double single_s =
      f.doc["path_length"].get<double>() / 3.0 + static_cast<double>(guards.size());
  const auto out = f.dir.path() / "out";
  // The smallest limit (in steps) that every guard alone fits; it must split the tour.
  test::CliResult r;
  double minutes = 0.0;
  for (double frac = 0.3; frac < 1.0; frac += 0.1) {
    minutes = single_s * frac / 0.8 / 60.0;
    r = run_export(f.path, out, "--max-flight-time " + exact(minutes));
    if (r.exit_code == 0) break;
  }
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const json sorties = json::parse(test::read_text(out / "sorties.json"));
  REQUIRE(sorties["split"] == true);
  const std::size_t n = sorties["sorties"].size();
  REQUIRE(n >= 2);
  const double budget = minutes * 60.0 * 0.8;
  CHECK(sorties["limits"]["budget_s"].get<double>() == Approx(budget));
  CHECK(!std::filesystem::exists(out / "mission.plan"));
  CHECK(!std::filesystem::exists(out / "mission.waypoints"));
  std::vector<int> photographed(guards.size(), 0);
  std::size_t total_waypoints = 0;
  for (std::size_t k = 0; k < n; ++k) {
    char stem[64];
    std::snprintf(stem, sizeof stem, "mission_%02zu", k + 1);
    INFO(stem);
    const SortieFile s = read_sortie(out / (std::string(stem) + ".plan"));
    CHECK(std::filesystem::exists(out / (std::string(stem) + ".waypoints")));
    CHECK(s.time_s <= budget + 1e-6);
    CHECK(s.time_s == Approx(sorties["sorties"][k]["flight_time_s"].get<double>()).epsilon(1e-6));
    CHECK(s.nav_waypoints == sorties["sorties"][k]["waypoint_count"].get<std::size_t>());
    check_on_path(s, f.doc, rc);
    for (const Vec3& p : s.photos) {
      std::size_t hits = 0;
      for (std::size_t g = 0; g < guards.size(); ++g) {
        if ((guards[g] - p).norm() < 0.01) ++photographed[g], ++hits;
      }
      CHECK(hits == 1);
    }
    total_waypoints += s.nav_waypoints;
  }
  for (int c : photographed) CHECK(c == 1);
  // Less total time than the naive cut, never below the reference.
  CHECK(sorties["total_flight_time_s"].get<double>() <=
        sorties["naive_cut"]["total_flight_time_s"].get<double>() + 1e-9);
  CHECK(sorties["total_flight_time_s"].get<double>() >=
        sorties["reference"]["lower_s"].get<double>() - 1e-6);
  // One KML with a folder per sortie; the CSV with a sortie column.
  pugi::xml_document doc;
  REQUIRE(doc.load_file((out / "mission.kml").c_str()));
  std::size_t folders = 0;
  for (auto fo : doc.child("kml").child("Document").children("Folder")) {
    ++folders;
    CHECK(fo.child("Placemark").child("LineString"));
  }
  CHECK(folders == n);
  const auto lines = split(test::read_text(out / "mission.csv"), '\n');
  CHECK(lines[0] == "sortie,index,lat,lon,alt_m,heading_deg,gimbal_pitch_deg,photo");
  CHECK(lines.size() == total_waypoints + 1);
  CHECK(lines.back().rfind(std::to_string(n) + ",", 0) == 0);

  SECTION("--max-waypoints caps every sortie") {
    const auto capped = f.dir.path() / "capped";
    const auto rcap = run_export(f.path, capped, "--format qgc --max-waypoints 12");
    INFO(rcap.output);
    REQUIRE(rcap.exit_code == 0);
    const json sc = json::parse(test::read_text(capped / "sorties.json"));
    std::size_t photos = 0;
    for (std::size_t k = 0; k < sc["sorties"].size(); ++k) {
      char name[64];
      std::snprintf(name, sizeof name, "mission_%02zu.plan", k + 1);
      const SortieFile s = read_sortie(capped / name);
      CHECK(s.nav_waypoints <= 12);
      photos += s.photos.size();
    }
    CHECK(photos == guards.size());
  }
  SECTION("a limit the whole tour fits keeps the single mission's names") {
    const auto one = f.dir.path() / "one";
    const auto r1 = run_export(f.path, one, "--max-flight-time 60");
    INFO(r1.output);
    REQUIRE(r1.exit_code == 0);
    CHECK(std::filesystem::exists(one / "mission.plan"));
    CHECK(!std::filesystem::exists(one / "mission_01.plan"));
    const json s1 = json::parse(test::read_text(one / "sorties.json"));
    CHECK(s1["split"] == false);
    CHECK(s1["sorties"].size() == 1);
    // The same folder split again: the single mission's files are removed, not left to fly.
    const auto r2 = run_export(f.path, one, "--max-flight-time " + exact(minutes));
    REQUIRE(r2.exit_code == 0);
    CHECK(!std::filesystem::exists(one / "mission.plan"));
    CHECK(std::filesystem::exists(one / "mission_01.plan"));
  }
}

TEST_CASE("export --max-flight-time: a guard out of reach is an error naming it and its time",
          "[missions][sorties]") {
  PlanFile f;
  write_plan(f);  // about 860 m from home: no guard is 40 s of flight away
  const auto out = f.dir.path() / "out";
  const auto r = run_export(f.path, out, "--max-flight-time 1");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("cannot be reached and flown back") != std::string::npos);
  CHECK(r.output.find("guard ") != std::string::npos);
  CHECK(r.output.find("needs") != std::string::npos);
  CHECK(!std::filesystem::exists(out / "mission_01.plan"));
  const auto bad = run_export(f.path, out, "--max-flight-time 5 --reserve 1");
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("--reserve") != std::string::npos);
}
