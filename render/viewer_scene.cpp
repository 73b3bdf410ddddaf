#include "render/viewer_scene.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "core/camera/camera_model.hpp"
#include "io/glb.hpp"
#include "render/iso_direction.hpp"
#include "render/palette.hpp"

namespace sightline::render {
namespace {

using json = nlohmann::ordered_json;
using io::GltfBuilder;

// One surface vertex: position relative to the origin and colour. Corners that agree in both
// are one vertex, so neighbouring pieces of one colour share vertices (and the simplifier sees
// them as one surface) while a colour boundary stays a seam it keeps.
struct SurfaceVertex {
  float position[3];
  std::uint8_t rgba[4];
};
static_assert(sizeof(SurfaceVertex) == 16);

struct IndexedSurface {
  std::vector<SurfaceVertex> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<std::uint32_t> triangle_patch;  // per triangle (see PlanPicture::triangle_patch)
  std::vector<std::uint32_t> vertex_patch;    // per vertex: the patch of its first corner
};

// The drawn triangles `tris` of the coloured surface as an indexed mesh.
IndexedSurface index_surface(const Mesh& surface, const std::vector<Rgb>& colours,
                             const std::vector<std::uint32_t>& patch_of,
                             const std::vector<std::uint32_t>& tris, const Vec3& origin) {
  IndexedSurface out;
  if (tris.empty()) return out;
  std::vector<SurfaceVertex> corners(tris.size() * 3);
  out.triangle_patch.resize(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const std::uint32_t t = tris[i];
    out.triangle_patch[i] = patch_of[t];
    for (int k = 0; k < 3; ++k) {
      SurfaceVertex& v = corners[3 * i + static_cast<std::size_t>(k)];
      const Vec3 p = surface.corner(t, k) - origin;
      for (int c = 0; c < 3; ++c) v.position[c] = static_cast<float>(p[c]);
      v.rgba[0] = colours[t][0];
      v.rgba[1] = colours[t][1];
      v.rgba[2] = colours[t][2];
      v.rgba[3] = 255;
    }
  }
  std::vector<std::uint32_t> remap(corners.size());
  const std::size_t unique = meshopt_generateVertexRemap(
      remap.data(), nullptr, corners.size(), corners.data(), corners.size(), sizeof(SurfaceVertex));
  out.vertices.resize(unique);
  meshopt_remapVertexBuffer(out.vertices.data(), corners.data(), corners.size(),
                            sizeof(SurfaceVertex), remap.data());
  out.vertex_patch.assign(unique, PlanPicture::kNoPatch);
  for (std::size_t i = corners.size(); i-- > 0;)
    out.vertex_patch[remap[i]] = out.triangle_patch[i / 3];
  out.indices = std::move(remap);  // corner i is vertex remap[i]
  return out;
}

// Simplifies to at most `target_triangles` (display only): edge collapses that keep colour
// boundaries (meshopt_simplify; a boundary is a seam, which only slides along itself), or,
// where the colour regions are too small for that to reach the budget, a vertex grid
// (meshopt_simplifySloppy), which may blur them. A triangle then shows the patch of its first
// vertex. Returns the relative error.
double simplify(IndexedSurface& s, std::size_t target_triangles) {
  const std::size_t target = target_triangles * 3;
  if (s.indices.size() <= target) return 0.0;
  std::vector<std::uint32_t> out(s.indices.size());
  float error = 0.0f;
  std::size_t n =
      meshopt_simplify(out.data(), s.indices.data(), s.indices.size(), s.vertices[0].position,
                       s.vertices.size(), sizeof(SurfaceVertex), target, 0.02f, 0, &error);
  if (n > target) {
    n = meshopt_simplifySloppy(out.data(), s.indices.data(), s.indices.size(),
                               s.vertices[0].position, s.vertices.size(), sizeof(SurfaceVertex),
                               target, 1.0f, &error);
  }
  out.resize(n);
  s.indices = std::move(out);
  s.triangle_patch.resize(n / 3);
  for (std::size_t i = 0; i < n / 3; ++i) s.triangle_patch[i] = s.vertex_patch[s.indices[3 * i]];
  return error;
}

// Orders the triangles by patch (so a guard's patches form few runs of triangles) and the
// vertices by first use, dropping unused ones.
void compact(IndexedSurface& s) {
  const std::size_t nt = s.indices.size() / 3;
  std::vector<std::uint32_t> order(nt);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return s.triangle_patch[a] < s.triangle_patch[b];
  });
  std::vector<std::uint32_t> sorted(s.indices.size()), patches(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    patches[i] = s.triangle_patch[order[i]];
    for (std::size_t k = 0; k < 3; ++k) sorted[3 * i + k] = s.indices[3 * order[i] + k];
  }
  std::vector<SurfaceVertex> vertices(s.vertices.size());
  const std::size_t used =
      meshopt_optimizeVertexFetch(vertices.data(), sorted.data(), sorted.size(), s.vertices.data(),
                                  s.vertices.size(), sizeof(SurfaceVertex));
  vertices.resize(used);
  s.vertices = std::move(vertices);
  s.indices = std::move(sorted);
  s.triangle_patch = std::move(patches);
  s.vertex_patch.clear();
}

std::vector<double> bounds(const std::vector<float>& xyz, bool upper) {
  std::array<double, 3> b{};
  b.fill(upper ? -1e300 : 1e300);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
    for (int c = 0; c < 3; ++c)
      b[c] = upper ? std::max<double>(b[c], xyz[i + static_cast<std::size_t>(c)])
                   : std::min<double>(b[c], xyz[i + static_cast<std::size_t>(c)]);
  return {b.begin(), b.end()};
}

std::size_t add_positions(GltfBuilder& g, const std::vector<float>& xyz) {
  const std::size_t view =
      g.add_view(xyz.data(), xyz.size() * sizeof(float), GltfBuilder::kArrayBuffer);
  return g.add_accessor(view, GltfBuilder::kFloat, xyz.size() / 3, "VEC3", false,
                        bounds(xyz, false), bounds(xyz, true));
}

std::size_t add_colours(GltfBuilder& g, const std::vector<std::uint8_t>& rgba) {
  const std::size_t view = g.add_view(rgba.data(), rgba.size(), GltfBuilder::kArrayBuffer);
  return g.add_accessor(view, GltfBuilder::kUnsignedByte, rgba.size() / 4, "VEC4", true);
}

// 16-bit indices when every vertex fits, else 32-bit.
std::size_t add_indices(GltfBuilder& g, const std::vector<std::uint32_t>& idx) {
  if (std::all_of(idx.begin(), idx.end(), [](std::uint32_t i) { return i < 65535; })) {
    const std::vector<std::uint16_t> shorts(idx.begin(), idx.end());
    const std::size_t view = g.add_view(shorts.data(), shorts.size() * sizeof(std::uint16_t),
                                        GltfBuilder::kElementArrayBuffer);
    return g.add_accessor(view, GltfBuilder::kUnsignedShort, idx.size(), "SCALAR");
  }
  const std::size_t view =
      g.add_view(idx.data(), idx.size() * sizeof(std::uint32_t), GltfBuilder::kElementArrayBuffer);
  return g.add_accessor(view, GltfBuilder::kUnsignedInt, idx.size(), "SCALAR");
}

json rgb_json(const Rgb& c) {
  return json::array({c[0], c[1], c[2]});
}

std::vector<double> vec_json(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// A material: vertex colours (the surface, the path) or one colour.
json material(const char* name, const Rgb& c, bool double_sided) {
  json m = {{"name", name},
            {"pbrMetallicRoughness",
             {{"baseColorFactor", {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0}},
              {"metallicFactor", 0.0},
              {"roughnessFactor", 1.0}}}};
  if (double_sided) m["doubleSided"] = true;
  return m;
}

}  // namespace

ViewerScene viewer_scene(const Mesh& mesh, const Plan& plan, const ViewerSceneOptions& options) {
  ViewerScene out;
  out.source_triangles = mesh.triangle_count();
  // The PNGs' colouring, split at patch colour boundaries (up to twice the display budget).
  const PlanPicture picture(mesh, plan, "", options.colour_by, "3d",
                            std::max(mesh.triangle_count(), 2 * options.max_triangles));
  const Mesh& surface = *picture.scene.mesh;
  out.coloured_triangles = surface.triangle_count();
  const auto& covered = plan.guards.covered;
  const auto& unreachable = plan.guards.unreachable;
  std::vector<std::uint32_t> seen_tris, unreachable_tris;
  for (std::uint32_t t = 0; t < surface.triangle_count(); ++t) {
    const std::uint32_t p = picture.triangle_patch[t];
    const bool unreach = p != PlanPicture::kNoPatch && p < unreachable.size() && unreachable[p] &&
                         !(p < covered.size() && covered[p]);
    (unreach ? unreachable_tris : seen_tris).push_back(t);
  }

  // Everything relative to the centre of what is shown.
  Aabb box = mesh.bbox;
  for (const auto& g : plan.guards.guards) box.add(g.position);
  for (const auto& p : plan.path) box.add(p);
  if (box.empty()) box.add(Vec3::Zero());
  const Vec3 origin = box.centre();
  const double diagonal = std::max(box.diagonal(), 1e-9);

  IndexedSurface parts[2] = {index_surface(surface, picture.scene.triangle_colours,
                                           picture.triangle_patch, seen_tris, origin),
                             index_surface(surface, picture.scene.triangle_colours,
                                           picture.triangle_patch, unreachable_tris, origin)};
  const std::size_t coloured = out.coloured_triangles;
  for (IndexedSurface& s : parts) {
    if (coloured > options.max_triangles && !s.indices.empty()) {
      const std::size_t share =
          std::max<std::size_t>(1, (s.indices.size() / 3) * options.max_triangles / coloured);
      out.simplify_error = std::max(out.simplify_error, simplify(s, share));
      out.simplified = true;
    }
    compact(s);
    out.display_triangles += s.indices.size() / 3;
  }

  GltfBuilder g;
  json& j = g.json;
  j["materials"] = json::array(
      {material("surface", {255, 255, 255}, true), material("path", {255, 255, 255}, false),
       material("frustum", kFrustumColour, false), material("guard", kGuardColour, false),
       material("start", kStartColour, false)});
  j["meshes"] = json::array();
  j["nodes"] = json::array();
  // Node 0: the plan frame (z up) turned to glTF's y up: -90 degrees about x.
  const double h = std::sqrt(0.5);
  j["nodes"].push_back({{"name", "plan frame (z up)"},
                        {"rotation", {-h, 0.0, 0.0, h}},
                        {"children", json::array()}});
  const auto add_node = [&](json node) {
    j["nodes"].push_back(std::move(node));
    const std::size_t id = j["nodes"].size() - 1;
    j["nodes"][0]["children"].push_back(id);
    return id;
  };
  const auto add_mesh = [&](const char* name, json primitive) {
    j["meshes"].push_back({{"name", name}, {"primitives", json::array({std::move(primitive)})}});
    return j["meshes"].size() - 1;
  };

  // The surface parts; the first one's vertex patches give the guards' seen runs.
  const char* part_names[2] = {"surface", "unreachable surface"};
  for (int k = 0; k < 2; ++k) {
    const IndexedSurface& s = parts[k];
    if (s.indices.empty()) continue;
    std::vector<float> xyz;
    std::vector<std::uint8_t> rgba;
    xyz.reserve(3 * s.vertices.size());
    rgba.reserve(4 * s.vertices.size());
    for (const SurfaceVertex& v : s.vertices) {
      xyz.insert(xyz.end(), v.position, v.position + 3);
      rgba.insert(rgba.end(), v.rgba, v.rgba + 4);
    }
    const std::size_t pos = add_positions(g, xyz), col = add_colours(g, rgba),
                      idx = add_indices(g, s.indices);
    const std::size_t m =
        add_mesh(part_names[k], {{"attributes", {{"POSITION", pos}, {"COLOR_0", col}}},
                                 {"indices", idx},
                                 {"material", 0},
                                 {"mode", 4}});
    add_node({{"name", part_names[k]}, {"mesh", m}});
  }

  // The path, coloured by arc length as in the PNGs.
  if (plan.path.size() >= 2) {
    std::vector<double> along(plan.path.size(), 0.0);
    for (std::size_t i = 1; i < plan.path.size(); ++i)
      along[i] = along[i - 1] + (plan.path[i] - plan.path[i - 1]).norm();
    std::vector<float> xyz;
    std::vector<std::uint8_t> rgba;
    for (std::size_t i = 0; i < plan.path.size(); ++i) {
      const Vec3 p = plan.path[i] - origin;
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(p[c]));
      const double t = along.back() > 0
                           ? along[i] / along.back()
                           : static_cast<double>(i) / static_cast<double>(plan.path.size() - 1);
      const Rgb c = path_colour(t);
      rgba.insert(rgba.end(), {c[0], c[1], c[2], 255});
    }
    const std::size_t m = add_mesh(
        "path",
        {{"attributes", {{"POSITION", add_positions(g, xyz)}, {"COLOR_0", add_colours(g, rgba)}}},
         {"material", 1},
         {"mode", 3}});
    add_node({{"name", "path"}, {"mesh", m}});
  }

  // Guards in tour order (the PNGs' numbers), or in guard order without a path.
  const auto& guards = plan.guards.guards;
  std::vector<std::size_t> order;
  if (plan.tour.size() == guards.size()) {
    order.assign(plan.tour.begin(), plan.tour.end());
  } else {
    order.resize(guards.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
  }

  // Frusta: apex and four far corners per guard, eight edges.
  const double depth = frustum_marker_length(plan.sensor.max_range, mesh.bbox.diagonal());
  std::vector<std::array<Vec3, 4>> frustum_corners(guards.size());
  if (plan.camera && !guards.empty()) {
    std::vector<float> xyz;
    std::vector<std::uint32_t> idx;
    for (std::size_t n = 0; n < order.size(); ++n) {
      const Guard& gd = guards[order[n]];
      const CameraFrame f = camera_frame(gd.view);
      const double hh = depth * plan.camera->tan_half_h(), vv = depth * plan.camera->tan_half_v();
      const Vec3 c = gd.position + depth * f.forward;
      frustum_corners[order[n]] = {c - hh * f.right - vv * f.up, c + hh * f.right - vv * f.up,
                                   c + hh * f.right + vv * f.up, c - hh * f.right + vv * f.up};
      const auto base = static_cast<std::uint32_t>(xyz.size() / 3);
      const Vec3 a = gd.position - origin;
      xyz.insert(xyz.end(),
                 {static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z())});
      for (const Vec3& q : frustum_corners[order[n]]) {
        const Vec3 r = q - origin;
        xyz.insert(xyz.end(), {static_cast<float>(r.x()), static_cast<float>(r.y()),
                               static_cast<float>(r.z())});
      }
      for (std::uint32_t k = 0; k < 4; ++k) {
        idx.insert(idx.end(), {base, base + 1 + k});                    // apex to corner
        idx.insert(idx.end(), {base + 1 + k, base + 1 + (k + 1) % 4});  // far rectangle
      }
    }
    const std::size_t m = add_mesh("frusta", {{"attributes", {{"POSITION", add_positions(g, xyz)}}},
                                              {"indices", add_indices(g, idx)},
                                              {"material", 2},
                                              {"mode", 1}});
    add_node({{"name", "frusta"}, {"mesh", m}});
  }

  // Markers: an octahedron sized to the scene, shared by the guards and the start.
  std::size_t guard_mesh = 0, start_mesh = 0;
  {
    const float r = static_cast<float>(0.008 * diagonal);
    const std::vector<float> xyz = {r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r};
    const std::vector<std::uint32_t> idx = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                            2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    const std::size_t pos = add_positions(g, xyz), ind = add_indices(g, idx);
    guard_mesh = add_mesh(
        "guard marker",
        {{"attributes", {{"POSITION", pos}}}, {"indices", ind}, {"material", 3}, {"mode", 4}});
    start_mesh = add_mesh(
        "start marker",
        {{"attributes", {{"POSITION", pos}}}, {"indices", ind}, {"material", 4}, {"mode", 4}});
  }

  // Seen runs: per guard, [first triangle, count] pairs of surface triangles whose patch it sees.
  std::vector<std::uint32_t> runs;
  const std::vector<std::uint32_t>& tp = parts[0].triangle_patch;
  std::vector<std::uint8_t> seen(plan.patches.patches.size(), 0);
  json guard_nodes = json::array();
  for (std::size_t n = 0; n < order.size(); ++n) {
    const Guard& gd = guards[order[n]];
    for (auto id : gd.seen) seen[id] = 1;
    const std::size_t first_run = runs.size() / 2;
    for (std::size_t v = 0; v < tp.size();) {
      const auto sees = [&](std::size_t i) { return tp[i] < seen.size() && seen[tp[i]]; };
      if (!sees(v)) {
        ++v;
        continue;
      }
      std::size_t end = v;
      while (end < tp.size() && sees(end)) ++end;
      runs.insert(runs.end(), {static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(end - v)});
      v = end;
    }
    for (auto id : gd.seen) seen[id] = 0;
    const Vec3 t = gd.position - origin;
    json extras = {{"number", n + 1},
                   {"id", order[n]},
                   {"position", vec_json(gd.position)},
                   {"seen_area", gd.seen_area},
                   {"seen_patches", gd.seen.size()},
                   {"seen_runs", {first_run, runs.size() / 2 - first_run}}};
    if (plan.camera) {
      extras["yaw_deg"] = gd.view.yaw_deg;
      extras["pitch_deg"] = gd.view.pitch_deg;
      json corners = json::array();
      for (const Vec3& q : frustum_corners[order[n]]) corners.push_back(vec_json(q - origin));
      extras["frustum"] = std::move(corners);
    }
    add_node({{"name", "guard " + std::to_string(n + 1)},
              {"mesh", guard_mesh},
              {"translation", vec_json(t)},
              {"extras", std::move(extras)}});
  }
  std::size_t runs_view = 0;
  if (!runs.empty()) runs_view = g.add_view(runs.data(), runs.size() * sizeof(std::uint32_t));
  if (!plan.path.empty()) {
    add_node({{"name", "start"},
              {"mesh", start_mesh},
              {"translation", vec_json(plan.start - origin)},
              {"extras", {{"position", vec_json(plan.start)}}}});
  }

  json legend = json::array();
  for (const auto& e : picture.scene.legend)
    legend.push_back({{"colour", rgb_json(e.colour)}, {"label", e.label}});
  j["nodes"][0]["extras"] = {
      {"sightline",
       {{"origin", vec_json(origin)},
        {"diagonal", diagonal},
        {"source_triangles", out.source_triangles},
        {"coloured_triangles", out.coloured_triangles},
        {"display_triangles", out.display_triangles},
        {"simplified", out.simplified},
        {"guards", guards.size()},
        {"path_points", plan.path.size()},
        {"camera", plan.camera.has_value()},
        {"colour_by", options.colour_by == ColourBy::Count ? "count" : "coverage"},
        {"view_from", vec_json(-widest_iso_forward(mesh))},  // the iso picture's direction
        {"legend", std::move(legend)},
        {"seen_runs_view", runs.empty() ? json(nullptr) : json(runs_view)}}}};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", {0}}}});
  out.glb = g.glb();
  return out;
}

}  // namespace sightline::render
