#include "render/offscreen_renderer.hpp"

// OSMesa exports the whole GL API from libOSMesa, so prototypes can be used directly instead of
// loading function pointers.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "render/picture_composition.hpp"
#include "render/render_error.hpp"

namespace sightline::render {
namespace {

const char* kMeshVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 colour;
uniform mat4 clip_from_model;
uniform vec3 to_viewer;
uniform vec3 key_light;
uniform vec3 fill_light;
flat out vec3 shaded;
void main() {
  gl_Position = clip_from_model * vec4(position, 1.0);
  // Two-sided: meshes may be open or inconsistently wound, so light the side facing the viewer.
  vec3 n = normalize(normal);
  if (dot(n, to_viewer) < 0.0) n = -n;
  float k = 0.30 + 0.60 * max(dot(n, key_light), 0.0) + 0.18 * max(dot(n, fill_light), 0.0);
  shaded = min(colour.rgb * k, vec3(1.0));
}
)";

const char* kMeshFragmentShader = R"(#version 330 core
flat in vec3 shaded;
out vec4 frag;
void main() { frag = vec4(shaded, 1.0); }
)";

const char* kOverlayVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 colour;
uniform vec2 image_size;
out vec4 v_colour;
void main() {
  gl_Position = vec4(2.0 * position.x / image_size.x - 1.0, 1.0 - 2.0 * position.y / image_size.y,
                     position.z, 1.0);
  v_colour = colour;
}
)";

const char* kOverlayFragmentShader = R"(#version 330 core
in vec4 v_colour;
out vec4 frag;
void main() { frag = v_colour; }
)";

struct MeshVertex {
  float position[3];
  float normal[3];
  std::uint8_t rgba[4];
};
static_assert(sizeof(MeshVertex) == 28, "the mesh shader reads a packed 28-byte vertex");

void check_gl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    throw RenderError(std::string("OpenGL error during ") + what + " (code 0x" +
                      [&] {
                        char buf[16];
                        std::snprintf(buf, sizeof buf, "%x", e);
                        return std::string(buf);
                      }() +
                      ")");
  }
}

GLuint compile(GLenum type, const char* source, const char* name) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw RenderError(std::string("shader '") + name + "' does not compile: " + log);
  }
  return s;
}

GLuint link_program(const char* vs, const char* fs, const char* name) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, name);
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs, name);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw RenderError(std::string("shader program '") + name + "' does not link: " + log);
  }
  return p;
}

// Interleaved attributes of one vertex buffer, bound to the currently bound VAO.
void overlay_attributes() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(OverlayVertex),
                        reinterpret_cast<const void*>(offsetof(OverlayVertex, rgba)));
}

void mesh_attributes() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                        reinterpret_cast<const void*>(offsetof(MeshVertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(MeshVertex),
                        reinterpret_cast<const void*>(offsetof(MeshVertex, rgba)));
}

void set_vec3(GLuint program, const char* name, const Vec3& v) {
  glUniform3f(glGetUniformLocation(program, name), static_cast<float>(v.x()),
              static_cast<float>(v.y()), static_cast<float>(v.z()));
}

void require_finite(const Vec3& p, const char* what) {
  if (!p.allFinite()) throw ParameterError("scene", std::string(what) + " has a non-finite coordinate");
}

}  // namespace

struct OffscreenRenderer::Impl {
  OSMesaContext context = nullptr;
  // OSMesa needs a client buffer to make a context current; the pictures go to FBOs, so a tiny
  // one suffices.
  std::vector<std::uint8_t> dummy = std::vector<std::uint8_t>(4 * 4 * 4, 0);
  GLuint mesh_program = 0, overlay_program = 0;
  GLuint vao = 0, vbo = 0;
  GLint max_samples = 1, max_size = 0;
  // Framebuffers are kept between renders of the same size and sample count.
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0, resolve_fbo = 0, resolve_colour = 0;
  int fb_width = 0, fb_height = 0, fb_samples = -1;

  void make_current() {
    if (!OSMesaMakeCurrent(context, dummy.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      throw RenderError("OSMesaMakeCurrent failed");
    }
  }

  void release_framebuffers() {
    if (msaa_fbo) glDeleteFramebuffers(1, &msaa_fbo);
    if (resolve_fbo) glDeleteFramebuffers(1, &resolve_fbo);
    GLuint rbs[3] = {msaa_colour, msaa_depth, resolve_colour};
    glDeleteRenderbuffers(3, rbs);
    msaa_fbo = msaa_colour = msaa_depth = resolve_fbo = resolve_colour = 0;
    fb_width = fb_height = 0;
    fb_samples = -1;
  }

  void ensure_framebuffers(int w, int h, int samples) {
    if (w == fb_width && h == fb_height && samples == fb_samples) return;
    release_framebuffers();
    glGenFramebuffers(1, &msaa_fbo);
    glGenRenderbuffers(1, &msaa_colour);
    glGenRenderbuffers(1, &msaa_depth);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      release_framebuffers();
      throw RenderError("the multisampled framebuffer (" + std::to_string(w) + "x" +
                        std::to_string(h) + ", " + std::to_string(samples) +
                        " samples) is incomplete");
    }
    glGenFramebuffers(1, &resolve_fbo);
    glGenRenderbuffers(1, &resolve_colour);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_colour);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      release_framebuffers();
      throw RenderError("the resolve framebuffer is incomplete");
    }
    check_gl("framebuffer creation");
    fb_width = w;
    fb_height = h;
    fb_samples = samples;
  }

  void draw_overlay(const OverlayTriangles& tris, int w, int h) {
    if (tris.empty()) return;
    glUseProgram(overlay_program);
    glUniform2f(glGetUniformLocation(overlay_program, "image_size"), static_cast<float>(w),
                static_cast<float>(h));
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(tris.size() * sizeof(OverlayVertex)),
                 tris.data(), GL_STREAM_DRAW);
    overlay_attributes();
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tris.size()));
  }

  void draw_mesh(const RenderScene& scene, const Camera& camera) {
    const Mesh& mesh = *scene.mesh;
    // Float vertices relative to the camera target keep precision far from the world origin.
    const Vec3 origin = camera.target;
    std::vector<MeshVertex> verts(mesh.triangles.size() * 3);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Rgb c = scene.triangle_colours.empty() ? kNeutralGrey : scene.triangle_colours[t];
      const Vec3& n = mesh.normals[t];
      for (int k = 0; k < 3; ++k) {
        MeshVertex& v = verts[t * 3 + static_cast<std::size_t>(k)];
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
    glUseProgram(mesh_program);
    const Eigen::Matrix4f m = camera.clip_from_relative(origin).cast<float>();
    glUniformMatrix4fv(glGetUniformLocation(mesh_program, "clip_from_model"), 1, GL_FALSE,
                       m.data());  // Eigen is column-major, as GL expects
    // Lights fixed relative to the viewer (upper left, and a weaker fill from the lower right), so
    // every view is lit the same way whatever the model's orientation.
    const Vec3 to_viewer = -camera.forward;
    set_vec3(mesh_program, "to_viewer", to_viewer);
    set_vec3(mesh_program, "key_light",
             (to_viewer + 0.55 * camera.up - 0.40 * camera.right).normalized());
    set_vec3(mesh_program, "fill_light",
             (0.4 * to_viewer - 0.6 * camera.up + 0.7 * camera.right).normalized());
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(MeshVertex)),
                 verts.data(), GL_STREAM_DRAW);
    mesh_attributes();
    // Mesh pushed back a little in depth so a path lying on the surface wins the depth test.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 2.0f);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(verts.size()));
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisableVertexAttribArray(2);
  }
};

Camera scene_camera(const RenderScene& scene, const RenderOptions& options) {
  const PictureLayout layout = picture_layout(scene, options.width, options.height);
  return fit_camera(options.view, scene_bounds(scene), options.width, options.height,
                    layout.model_frame, 0.05, options.iso_forward);
}

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) {
    throw RenderError("OSMesa context creation failed (OpenGL 4.5 core profile unavailable)");
  }
  try {
    impl_->make_current();
    impl_->mesh_program = link_program(kMeshVertexShader, kMeshFragmentShader, "mesh");
    impl_->overlay_program = link_program(kOverlayVertexShader, kOverlayFragmentShader, "overlay");
    glGenVertexArrays(1, &impl_->vao);
    glGenBuffers(1, &impl_->vbo);
    glGetIntegerv(GL_MAX_SAMPLES, &impl_->max_samples);
    GLint rb = 0, vp[2] = {0, 0};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
    impl_->max_size = std::min({rb, vp[0], vp[1]});
    check_gl("initialisation");
  } catch (...) {
    OSMesaDestroyContext(impl_->context);
    throw;
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  if (!impl_ || !impl_->context) return;
  // Deleting GL objects needs the context current; if that fails the context's destruction
  // frees them anyway.
  if (OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    impl_->release_framebuffers();
    glDeleteBuffers(1, &impl_->vbo);
    glDeleteVertexArrays(1, &impl_->vao);
    glDeleteProgram(impl_->mesh_program);
    glDeleteProgram(impl_->overlay_program);
  }
  OSMesaDestroyContext(impl_->context);
}

int OffscreenRenderer::max_image_size() const { return impl_->max_size; }
int OffscreenRenderer::max_msaa_samples() const { return impl_->max_samples; }

RenderResult OffscreenRenderer::render(const RenderScene& scene, const RenderOptions& options) {
  const int w = options.width, h = options.height;
  if (w < 1 || h < 1 || w > impl_->max_size || h > impl_->max_size) {
    throw ParameterError("size", std::to_string(w) + "x" + std::to_string(h) +
                                     " is outside 1.." + std::to_string(impl_->max_size) +
                                     " pixels per side");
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

  Impl& gl = *impl_;
  gl.make_current();
  const PictureLayout layout = picture_layout(scene, w, h);
  RenderResult result;
  result.camera = scene_camera(scene, options);
  const SceneOverlays overlays = build_overlays(scene, result.camera, layout);

  const int samples = options.msaa_samples <= 1 ? 0 : std::min(options.msaa_samples, gl.max_samples);
  gl.ensure_framebuffers(w, h, samples);
  glBindFramebuffer(GL_FRAMEBUFFER, gl.msaa_fbo);
  glViewport(0, 0, w, h);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glClearColor(kBackground[0] / 255.0f, kBackground[1] / 255.0f, kBackground[2] / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glBindVertexArray(gl.vao);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  if (scene.mesh && !scene.mesh->triangles.empty()) gl.draw_mesh(scene, result.camera);

  // Hidden stretches: a faded copy drawn over everything without touching depth, then the full
  // path depth-tested so it covers the faded copy wherever it is actually visible.
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  gl.draw_overlay(overlays.path_hidden, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  gl.draw_overlay(overlays.path_visible, w, h);
  glDisable(GL_DEPTH_TEST);
  gl.draw_overlay(overlays.on_top, w, h);
  check_gl("drawing");

  // Resolve the samples, then read back. GL rows run bottom-up; the Image is top-down.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl.resolve_fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.resolve_fbo);
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  check_gl("read-back");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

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
