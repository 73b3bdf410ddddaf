#include "render/offscreen_renderer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "render/gl_backend.hpp"
#include "render/gl_module.hpp"
#include "render/picture_composition.hpp"
#include "render/render_error.hpp"

namespace sightline::render {
namespace {

static_assert(sizeof(OverlayVertex) == sizeof(gl::OverlayVertex) &&
                  offsetof(OverlayVertex, rgba) == offsetof(gl::OverlayVertex, rgba),
              "overlay vertices cross the GL seam as they are");

gl::Span<gl::OverlayVertex> span(const OverlayTriangles& tris) {
  return {reinterpret_cast<const gl::OverlayVertex*>(tris.data()), tris.size()};
}

void to_floats(const Vec3& v, float (&out)[3]) {
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(v[i]);
}

// Float vertices relative to the camera target keep precision far from the world origin.
std::vector<gl::MeshVertex> mesh_vertices(const RenderScene& scene, const Vec3& origin) {
  const Mesh& mesh = *scene.mesh;
  std::vector<gl::MeshVertex> verts(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Rgb c = scene.triangle_colours.empty() ? kNeutralGrey : scene.triangle_colours[t];
    const Vec3& n = mesh.normals[t];
    for (int k = 0; k < 3; ++k) {
      gl::MeshVertex& v = verts[t * 3 + static_cast<std::size_t>(k)];
      const Vec3 p = mesh.corner(t, k) - origin;
      for (int i = 0; i < 3; ++i) {
        v.position[i] = static_cast<float>(p[i]);
        v.normal[i] = static_cast<float>(n[i]);
      }
      v.rgba[0] = c[0];
      v.rgba[1] = c[1];
      v.rgba[2] = c[2];
      v.rgba[3] = 255;
    }
  }
  return verts;
}

void require_finite(const Vec3& p, const char* what) {
  if (!p.allFinite()) throw ParameterError("scene", std::string(what) + " has a non-finite coordinate");
}

}  // namespace

struct OffscreenRenderer::Impl {
  std::unique_ptr<gl::GlBackend> backend;
};

Camera scene_camera(const RenderScene& scene, const RenderOptions& options) {
  const PictureLayout layout = picture_layout(scene, options.width, options.height);
  return fit_camera(options.view, scene_bounds(scene), options.width, options.height,
                    layout.model_frame, 0.05, options.iso_forward);
}

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {
  impl_->backend = create_gl_backend();
}

OffscreenRenderer::~OffscreenRenderer() = default;

int OffscreenRenderer::max_image_size() const {
  return impl_->backend->max_image_size();
}
int OffscreenRenderer::max_msaa_samples() const {
  return impl_->backend->max_samples();
}

RenderResult OffscreenRenderer::render(const RenderScene& scene, const RenderOptions& options) {
  const int w = options.width, h = options.height;
  const int max_size = impl_->backend->max_image_size();
  if (w < 1 || h < 1 || w > max_size || h > max_size) {
    throw ParameterError("size", std::to_string(w) + "x" + std::to_string(h) + " is outside 1.." +
                                     std::to_string(max_size) + " pixels per side");
  }
  if (scene.mesh && !scene.triangle_colours.empty() &&
      scene.triangle_colours.size() != scene.mesh->triangle_count()) {
    throw ParameterError("triangle_colours",
                         std::to_string(scene.triangle_colours.size()) +
                             " colours for a mesh of " +
                             std::to_string(scene.mesh->triangle_count()) + " triangles");
  }
  for (const auto& p : scene.path) require_finite(p, "the path");
  for (const auto& g : scene.guards) require_finite(g, "a guard");
  if (scene.start) require_finite(*scene.start, "the start");

  gl::GlBackend& backend = *impl_->backend;
  const PictureLayout layout = picture_layout(scene, w, h);
  RenderResult result;
  result.camera = scene_camera(scene, options);
  const SceneOverlays overlays = build_overlays(scene, result.camera, layout);

  gl::Frame frame;
  frame.width = w;
  frame.height = h;
  frame.samples =
      options.msaa_samples <= 1 ? 0 : std::min(options.msaa_samples, backend.max_samples());
  for (int i = 0; i < 3; ++i)
    frame.background[i] = kBackground[static_cast<std::size_t>(i)] / 255.0f;
  std::vector<gl::MeshVertex> verts;
  if (scene.mesh && !scene.mesh->triangles.empty()) {
    const Camera& camera = result.camera;
    const Vec3 origin = camera.target;
    verts = mesh_vertices(scene, origin);
    frame.mesh = {verts.data(), verts.size()};
    const Eigen::Matrix4f m = camera.clip_from_relative(origin).cast<float>();
    std::memcpy(frame.clip_from_model, m.data(), sizeof frame.clip_from_model);  // column-major
    // Lights fixed relative to the viewer (upper left, and a weaker fill from the lower right),
    // so every view is lit the same way whatever the model's orientation.
    const Vec3 to_viewer = -camera.forward;
    to_floats(to_viewer, frame.to_viewer);
    to_floats((to_viewer + 0.55 * camera.up - 0.40 * camera.right).normalized(), frame.key_light);
    to_floats((0.4 * to_viewer - 0.6 * camera.up + 0.7 * camera.right).normalized(),
              frame.fill_light);
  }
  frame.path_hidden = span(overlays.path_hidden);
  frame.path_visible = span(overlays.path_visible);
  frame.on_top = span(overlays.on_top);

  // GL rows run bottom-up; the Image is top-down.
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  try {
    backend.draw(frame, rgba.data());
  } catch (const std::runtime_error& e) {
    throw RenderError(e.what());
  }

  Image& img = result.image;
  img.width = w;
  img.height = h;
  img.pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = rgba.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = img.pixels.data() + static_cast<std::size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return result;
}

}  // namespace sightline::render
