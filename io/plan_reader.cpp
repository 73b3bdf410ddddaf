#include "io/plan_reader.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/geometry/coordinate_limit.hpp"

namespace sightline::io {
namespace {

using json = nlohmann::ordered_json;

Vec3 vec3_of(const json& j) {
  if (!j.is_array() || j.size() != 3) throw std::invalid_argument("expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// A member that must be an array: an object there would be iterated by value, and its
// members then indexed by number by the readers of the guards (plan_viewpoints).
const json& array_at(const json& j, const char* key) {
  const json& a = j.at(key);
  if (!a.is_array())
    throw std::invalid_argument(std::string("expected an array, got ") + a.type_name());
  return a;
}

Orientation view_of(const json& g) {
  return {g.at("yaw_deg").get<double>(), g.at("pitch_deg").get<double>()};
}

}  // namespace

StoredPlan read_plan(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open the plan");
  std::ostringstream text;
  text << in.rdbuf();
  StoredPlan p;
  try {
    p.json = json::parse(text.str());
  } catch (const json::exception& e) {
    throw InputError(path.string(), std::string("not valid JSON: ") + e.what());
  }
  const json& j = p.json;
  // Not value("schema", ""): it throws a JSON type error when the schema is not a string.
  if (!j.is_object() || !j.contains("schema") || j["schema"] != "sightline.plan/1") {
    throw InputError(path.string(), "not a sightline plan (schema sightline.plan/1)");
  }
  // Field by field, so a damaged plan names what is wrong.
  std::string field;
  try {
    field = "input";
    p.mesh = j.at("input").at("mesh").get<std::string>();
    p.scale = j.at("input").at("scale").get<double>();
    // Plans from before the plan frame was recorded took every file as z up.
    field = "input.up";
    if (j.at("input").contains("up"))
      p.up = parse_up_axis(j["input"]["up"].get<std::string>(), "input.up");
    field = "input";
    p.triangles = j.at("input").at("triangles").get<std::size_t>();
    field = "constraints";
    const json& c = j.at("constraints");
    p.sensor.max_range = c.at("max_range").is_null() ? kInf : c.at("max_range").get<double>();
    p.sensor.min_range = c.at("min_range").get<double>();
    p.sensor.max_incidence_deg = c.at("max_incidence_deg").get<double>();
    p.sensor.two_sided = c.at("two_sided").get<bool>();
    field = "constraints.clearance";
    if (c.contains("clearance")) p.clearance = c.at("clearance").get<double>();
    field = "constraints.views_per_point";
    if (c.contains("views_per_point")) {
      p.views_per_point = c.at("views_per_point").get<std::size_t>();
      field = "constraints.triangulation_angle_deg";
      const json& a = c.at("triangulation_angle_deg");
      if (!a.is_array() || a.size() != 2) throw std::invalid_argument("expected [lo, hi]");
      p.triangulation_angle_deg = {a[0].get<double>(), a[1].get<double>()};
    }
    field = "constraints";
    // A floor plan's `fov_h_deg` is a sector (its guards carry `heading_deg`), not a camera.
    const bool planar = j.contains("planar") && j.at("planar").is_boolean() && j.at("planar").get<bool>();
    if (c.contains("fov_h_deg") && !planar) {
      field = "constraints (camera)";
      CameraModel m;
      m.fov_h_deg = c.at("fov_h_deg").get<double>();
      m.fov_v_deg = c.at("fov_v_deg").get<double>();
      m.pitch_min_deg = c.at("pitch_range_deg").at(0).get<double>();
      m.pitch_max_deg = c.at("pitch_range_deg").at(1).get<double>();
      if (c.at("yaw").is_number()) m.fixed_yaw_deg = c.at("yaw").get<double>();
      if (!c.at("gsd_mm_per_px").is_null()) m.gsd_mm_per_px = c.at("gsd_mm_per_px").get<double>();
      if (!c.at("camera").is_null()) m.name = c.at("camera").get<std::string>();
      p.camera = m;
    }
    field = "patches";
    p.patch_size = j.at("patches").at("size").get<double>();
    p.patch_count = j.at("patches").at("count").get<std::size_t>();
    field = "guards";
    for (const auto& g : array_at(j, "guards")) {
      p.guards.push_back(vec3_of(g.at("position")));
      if (p.camera) p.views.push_back(view_of(g));
    }
    field = "unreachable_guards";
    for (const auto& g : array_at(j, "unreachable_guards")) {
      p.unreachable_guards.push_back(vec3_of(g.at("position")));
      if (p.camera) p.unreachable_views.push_back(view_of(g));
    }
    field = "coverage.unreachable_patch_runs";
    // Absent in plans written before it was added: then no surface is drawn as unreachable.
    if (const auto& cov = j.at("coverage"); cov.contains("unreachable_patch_runs")) {
      for (const auto& r : array_at(cov, "unreachable_patch_runs")) {
        p.unreachable_patch_runs.emplace_back(r.at(0).get<std::size_t>(), r.at(1).get<std::size_t>());
      }
    }
    field = "tour";
    p.tour = j.at("tour").get<std::vector<std::size_t>>();
    field = "path";
    for (const auto& q : array_at(j, "path")) p.path.push_back(vec3_of(q));
    field = "path_length";
    p.path_length = j.at("path_length").get<double>();
    field = "start";
    p.start = vec3_of(j.at("start"));
    field = "closed";
    p.closed = j.at("closed").get<bool>();
  } catch (const std::exception& e) {  // json::exception, or a malformed point from vec3_of()
    throw InputError(path.string(), "field '" + field + "': " + e.what());
  }
  // Every point before any reaches the ray caster (Embree aborts on huge coordinates).
  const auto check_points = [&](const std::vector<Vec3>& points, const std::string& name,
                                const std::string& member) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (within_coordinate_limit(points[i])) continue;
      throw InputError(path.string(), "field '" + name + "[" + std::to_string(i) + "]" + member +
                                          "': the point has " + coordinate_limit_reason(points[i]));
    }
  };
  check_points(p.guards, "guards", ".position");
  check_points(p.unreachable_guards, "unreachable_guards", ".position");
  check_points(p.path, "path", "");
  if (!within_coordinate_limit(p.start)) {
    throw InputError(path.string(),
                     "field 'start': the point has " + coordinate_limit_reason(p.start));
  }
  for (auto id : p.tour) {
    if (id >= p.guards.size()) throw InputError(path.string(), "field 'tour': guard id out of range");
  }
  for (const auto& [first, count] : p.unreachable_patch_runs) {
    if (first > p.patch_count || count > p.patch_count - first) {
      throw InputError(path.string(), "field 'coverage.unreachable_patch_runs': run out of range");
    }
  }
  return p;
}

LoadOptions load_options(const StoredPlan& plan) {
  LoadOptions o;
  o.scale = plan.scale;
  o.up = plan.up;
  return o;
}

}  // namespace sightline::io
