#include "io/path_export.hpp"

#include "io/base64.hpp"

#include <cstdio>
#include <Eigen/Geometry>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

namespace sightline::io {
namespace {

// The view line's length: the pictures' frustum depth.
double view_line_length(const Plan& plan) {
  return frustum_marker_length(plan.sensor.max_range, plan.workspace.diagonal());
}

Vec3 gltf_frame(const Vec3& p) { return {p.x(), p.z(), -p.y()}; }

}  // namespace

std::string path_to_csv(const Plan& plan) {
  std::string out = plan.camera ? "x,y,z,is_guard,guard_id,yaw_deg,pitch_deg\n"
                                 : "x,y,z,is_guard,guard_id\n";
  char line[200];
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    const Vec3& p = plan.path[i];
    const std::int64_t g = i < plan.path_guard.size() ? plan.path_guard[i] : -1;
    if (g >= 0) {
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,1,%lld", p.x(), p.y(), p.z(),
                    static_cast<long long>(g));
      out += line;
      if (plan.camera) {
        const Orientation& v = plan.guards.guards[static_cast<std::size_t>(g)].view;
        std::snprintf(line, sizeof line, ",%.9g,%.9g", v.yaw_deg, v.pitch_deg);
        out += line;
      }
    } else {
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,0,", p.x(), p.y(), p.z());
      out += line;
      if (plan.camera) out += ",,";
    }
    out += "\n";
  }
  return out;
}

std::string path_to_ply(const Plan& plan) {
  const std::size_t n = plan.path.size();
  // With a camera, each guard vertex of the path gets a view line to an extra vertex.
  std::vector<std::size_t> guard_vertices;
  if (plan.camera) {
    for (std::size_t i = 0; i < n && i < plan.path_guard.size(); ++i)
      if (plan.path_guard[i] >= 0) guard_vertices.push_back(i);
  }
  const std::size_t edges = (n > 0 ? n - 1 : 0) + guard_vertices.size();
  std::string out = "ply\nformat ascii 1.0\ncomment sightline inspection path, metres\n";
  if (plan.camera) out += "comment guard_id -2: the end of a guard's view-direction line\n";
  out += "element vertex " + std::to_string(n + guard_vertices.size()) +
         "\nproperty double x\nproperty double y\n" + "property double z\nproperty int guard_id\n";
  out += "element edge " + std::to_string(edges) +
         "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  char line[160];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = plan.path[i];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %lld\n", p.x(), p.y(), p.z(),
                  static_cast<long long>(i < plan.path_guard.size() ? plan.path_guard[i] : -1));
    out += line;
  }
  const double length = view_line_length(plan);
  for (std::size_t i : guard_vertices) {
    const Orientation& v = plan.guards.guards[static_cast<std::size_t>(plan.path_guard[i])].view;
    const Vec3 q = plan.path[i] + length * camera_frame(v).forward;
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g -2\n", q.x(), q.y(), q.z());
    out += line;
  }
  for (std::size_t i = 0; i + 1 < n; ++i) out += std::to_string(i) + " " + std::to_string(i + 1) + "\n";
  for (std::size_t k = 0; k < guard_vertices.size(); ++k)
    out += std::to_string(guard_vertices[k]) + " " + std::to_string(n + k) + "\n";
  return out;
}

std::string path_to_gltf(const Plan& plan) {
  std::vector<unsigned char> bytes;
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max());
  Vec3f hi = Vec3f::Constant(std::numeric_limits<float>::lowest());
  for (const Vec3& p : plan.path) {
    const Vec3f q(static_cast<float>(p.x()), static_cast<float>(p.z()), static_cast<float>(-p.y()));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    const std::size_t at = bytes.size();
    bytes.resize(at + 12);
    std::memcpy(bytes.data() + at, q.data(), 12);
  }
  nlohmann::ordered_json j;
  j["asset"] = {{"version", "2.0"}, {"generator", "sightline"}};
  j["scene"] = 0;
  j["scenes"] = {{{"nodes", {0}}}};
  j["nodes"] = {{{"mesh", 0}, {"name", "inspection path"}}};
  if (plan.path.empty()) {
    j["meshes"] = nlohmann::json::array();
    j["nodes"][0].erase("mesh");
    return j.dump(2) + "\n";
  }
  j["meshes"] = {{{"name", "path"}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"mode", 3}}}}}};
  if (plan.camera && !plan.guards.guards.empty()) {
    // glTF cameras look along their local -z with +y up; their local axes map to the guard's
    // right, up and -forward, in glTF's y-up frame.
    const double aspect = plan.camera->tan_half_h() / plan.camera->tan_half_v();
    j["cameras"] = {{{"type", "perspective"},
                     {"perspective",
                      {{"yfov", deg_to_rad(plan.camera->fov_v_deg)},
                       {"aspectRatio", aspect},
                       {"znear", 0.01}}}}};
    for (std::size_t g = 0; g < plan.guards.guards.size(); ++g) {
      const Guard& guard = plan.guards.guards[g];
      const CameraFrame f = camera_frame(guard.view);
      Eigen::Matrix3d axes;
      axes.col(0) = gltf_frame(f.right);
      axes.col(1) = gltf_frame(f.up);
      axes.col(2) = -gltf_frame(f.forward);
      const Eigen::Quaterniond q(axes);
      const Vec3 t = gltf_frame(guard.position);
      j["nodes"].push_back({{"name", "guard " + std::to_string(g)},
                            {"camera", 0},
                            {"translation", {t.x(), t.y(), t.z()}},
                            {"rotation", {q.x(), q.y(), q.z(), q.w()}}});
      j["scenes"][0]["nodes"].push_back(g + 1);
    }
  }
  j["buffers"] = {{{"byteLength", bytes.size()},
                   {"uri", "data:application/octet-stream;base64," + base64_encode(bytes)}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", bytes.size()}, {"target", 34962}}};
  j["accessors"] = {{{"bufferView", 0},
                     {"componentType", 5126},
                     {"count", plan.path.size()},
                     {"type", "VEC3"},
                     {"min", {lo.x(), lo.y(), lo.z()}},
                     {"max", {hi.x(), hi.y(), hi.z()}}}};
  return j.dump(2) + "\n";
}

}  // namespace sightline::io
