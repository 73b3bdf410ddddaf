#include "io/path_export.hpp"

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

namespace sightline::io {
namespace {

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | ((i + 1 < bytes.size() ? bytes[i + 1] : 0) << 8) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

}  // namespace

std::string path_to_csv(const Plan& plan) {
  std::string out = "x,y,z,is_guard,guard_id\n";
  char line[160];
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    const Vec3& p = plan.path[i];
    const std::int64_t g = i < plan.path_guard.size() ? plan.path_guard[i] : -1;
    if (g >= 0) {
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,1,%lld\n", p.x(), p.y(), p.z(),
                    static_cast<long long>(g));
    } else {
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,0,\n", p.x(), p.y(), p.z());
    }
    out += line;
  }
  return out;
}

std::string path_to_ply(const Plan& plan) {
  const std::size_t n = plan.path.size();
  std::string out = "ply\nformat ascii 1.0\ncomment sightline inspection path, metres\n";
  out += "element vertex " + std::to_string(n) + "\nproperty double x\nproperty double y\n" +
         "property double z\nproperty int guard_id\n";
  out += "element edge " + std::to_string(n > 0 ? n - 1 : 0) +
         "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  char line[160];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = plan.path[i];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %lld\n", p.x(), p.y(), p.z(),
                  static_cast<long long>(i < plan.path_guard.size() ? plan.path_guard[i] : -1));
    out += line;
  }
  for (std::size_t i = 0; i + 1 < n; ++i) out += std::to_string(i) + " " + std::to_string(i + 1) + "\n";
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
  j["buffers"] = {{{"byteLength", bytes.size()},
                   {"uri", "data:application/octet-stream;base64," + base64(bytes)}}};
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
