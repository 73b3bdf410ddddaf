// Times one 1600 x 1200 picture of a ~100k-triangle mesh with a long path, guards and text.
// Context creation is timed separately from drawing plus read-back, since a caller rendering
// several views pays it once. Usage: bench_render [out.png] [--size WxH] [--view NAME]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "core/error.hpp"
#include "core/geometry/mesh.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/palette.hpp"
#include "render/png_writer.hpp"
#include "render/render_scene.hpp"

using namespace sightline;
using namespace sightline::render;

namespace {

// A 10 m x 10 m height field with rolling hills: n x n quads, 2 n^2 triangles.
RawMesh hills(int n) {
  RawMesh raw;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = 10.0 * i / n - 5.0, y = 10.0 * j / n - 5.0;
      raw.vertices.push_back({x, y, 0.6 * std::sin(1.3 * x) * std::cos(0.9 * y) + 0.05 * x});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (n + 1) + i);
      const auto b = a + 1, c = a + static_cast<std::uint32_t>(n + 1), d = c + 1;
      raw.triangles.push_back({a, b, d});
      raw.triangles.push_back({a, d, c});
    }
  }
  return raw;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string out;
    RenderOptions opt;  // 1600 x 1200, iso
    for (int a = 1; a < argc; ++a) {
      if (!std::strcmp(argv[a], "--size") && a + 1 < argc) {
        if (std::sscanf(argv[++a], "%dx%d", &opt.width, &opt.height) != 2) {
          std::fprintf(stderr, "bench_render: --size wants WxH\n");
          return 2;
        }
      } else if (!std::strcmp(argv[a], "--view") && a + 1 < argc) {
        opt.view = parse_view(argv[++a]);
      } else {
        out = argv[a];
      }
    }
    const Mesh mesh = build_mesh(hills(224));  // 100,352 triangles
    RenderScene scene;
    scene.mesh = &mesh;
    scene.triangle_colours.resize(mesh.triangle_count());
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      // Deterministic pattern of the three states.
      const Vec3 c = (mesh.corner(t, 0) + mesh.corner(t, 1) + mesh.corner(t, 2)) / 3.0;
      const double v = std::sin(2.1 * c.x()) + std::cos(1.7 * c.y());
      scene.triangle_colours[t] = coverage_colour(v > 1.2    ? CoverageState::NotSeen
                                                  : v < -1.5 ? CoverageState::Unreachable
                                                             : CoverageState::Seen);
    }
    // A lawn-mower sweep at 1.5 m above the hills: 10,000 points.
    for (int k = 0; k < 10000; ++k) {
      const double s = k / 10000.0;
      const int lane = static_cast<int>(s * 20);
      const double f = s * 20 - lane;
      const double x = -4.5 + 9.0 * ((lane % 2) ? 1.0 - f : f);
      const double y = -4.5 + 9.0 * lane / 19.0;
      scene.path.push_back({x, y, 1.5});
      if (k % 250 == 0) scene.guards.push_back({x, y, 1.5});
    }
    scene.start = scene.path.front();
    scene.caption = {"hills (generated, " + std::to_string(mesh.triangle_count()) + " triangles)",
                     "coverage 91.3 %   guards " + std::to_string(scene.guards.size()) +
                         "   path 204.5 m"};
    scene.legend = coverage_legend();

    auto t0 = std::chrono::steady_clock::now();
    OffscreenRenderer renderer;
    const double context_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    const RenderResult first = renderer.render(scene, opt);
    const double first_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    const RenderResult again = renderer.render(scene, opt);
    const double again_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    const std::string png = encode_png(again.image);
    const double png_ms = ms_since(t0);
    std::printf("bench_render: %zu triangles, %zu path points, %zu guards, %dx%d %s, msaa max %d\n",
                mesh.triangle_count(), scene.path.size(), scene.guards.size(), opt.width,
                opt.height, view_name(opt.view).c_str(), renderer.max_msaa_samples());
    std::printf("context creation: %.1f ms\n", context_ms);
    std::printf("draw + read-back (first, allocates framebuffers): %.1f ms\n", first_ms);
    std::printf("draw + read-back (again): %.1f ms\n", again_ms);
    std::printf("PNG encode: %.1f ms (%zu bytes)\n", png_ms, png.size());
    std::printf("identical bytes on re-render: %s\n",
                first.image.pixels == again.image.pixels ? "yes" : "NO");
    if (!out.empty()) write_png(out, again.image);
    return first.image.pixels == again.image.pixels ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
}
