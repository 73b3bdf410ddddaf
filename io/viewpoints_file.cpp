#include "io/viewpoints_file.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/geometry/coordinate_limit.hpp"

namespace sightline::io {
namespace {

std::string trim_field(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Whether the whole (trimmed) field reads as a number, into v.
bool read_number(const std::string& f, double& v) {
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return !f.empty() && r.ec == std::errc() && r.ptr == f.data() + f.size();
}

// Comma-separated finite numbers, or false (with the reason) when a field is not one.
bool parse_row(const std::string& line, std::vector<double>& out, std::string& why) {
  out.clear();
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const std::string f = trim_field(field);
    double v = 0;
    if (!read_number(f, v)) {
      why = "field " + std::to_string(out.size() + 1) + " ('" + f + "') is not a number";
      return false;
    }
    if (!std::isfinite(v)) {
      why = "field " + std::to_string(out.size() + 1) + " is not finite";
      return false;
    }
    out.push_back(v);
  }
  return true;
}

// A header row: no field reads as a number ("x,y,z", "X, Y, Z, yaw, pitch").
bool is_header(const std::string& line) {
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const std::string f = trim_field(field);
    double v = 0;
    if (read_number(f, v)) return false;
  }
  return true;
}

}  // namespace

std::vector<AuditViewpoint> read_viewpoints_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open the viewpoints file");
  std::vector<AuditViewpoint> out;
  std::string line, why;
  std::vector<double> v;
  bool first = true;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string t = trim_field(line);
    if (t.empty() || t[0] == '#') continue;
    const bool ok = parse_row(t, v, why);
    // A header names columns: no field of it is a number. A first row with a number in it is
    // data, and a bad one is refused like any other row.
    if (first && !ok && is_header(t)) {
      first = false;
      continue;
    }
    first = false;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (!ok) throw InputError(path.string(), where + why);
    if (v.size() != 3 && v.size() != 5)
      throw InputError(path.string(), where + "expected x,y,z or x,y,z,yaw_deg,pitch_deg (" +
                                          std::to_string(v.size()) + " fields)");
    AuditViewpoint p;
    p.position = Vec3(v[0], v[1], v[2]);
    if (!within_coordinate_limit(p.position))
      throw InputError(path.string(),
                       where + "the viewpoint has " + coordinate_limit_reason(p.position));
    if (v.size() == 5) {
      if (v[4] < -90 || v[4] > 90) throw InputError(path.string(), where + "pitch_deg must be in [-90, 90]");
      p.oriented = true, p.yaw_deg = v[3], p.pitch_deg = v[4];
    }
    out.push_back(p);
  }
  if (out.empty()) {
    throw InputError(path.string(),
                     "no viewpoints (expected rows x,y,z or x,y,z,yaw_deg,pitch_deg)");
  }
  return out;
}

std::vector<AuditViewpoint> plan_viewpoints(const StoredPlan& plan) {
  std::vector<AuditViewpoint> out;
  const auto& guards = plan.json.at("guards");
  for (std::size_t i = 0; i < plan.guards.size(); ++i) {
    AuditViewpoint p;
    p.position = plan.guards[i];
    if (i < guards.size() && guards[i].contains("yaw_deg") && guards[i].contains("pitch_deg") &&
        guards[i]["yaw_deg"].is_number() && guards[i]["pitch_deg"].is_number()) {
      p.oriented = true;
      p.yaw_deg = guards[i]["yaw_deg"].get<double>();
      p.pitch_deg = guards[i]["pitch_deg"].get<double>();
    }
    out.push_back(p);
  }
  return out;
}

std::vector<AuditViewpoint> read_viewpoints(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open the viewpoints file");
  char c = 0;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {}
  if (c == '{') return plan_viewpoints(read_plan(path));
  return read_viewpoints_csv(path);
}

}  // namespace sightline::io
