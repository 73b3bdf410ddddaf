// The OSMesa backend of the renderer (render/gl_backend.hpp), built as its own module so that
// only runs that draw load libOSMesa: Mesa's OSMesa gives an OpenGL 4.5 core-profile context in
// memory (llvmpipe on the CPU); a picture is drawn into a multisampled framebuffer object
// (antialiasing) and resolved before read-back.

// OSMesa exports the whole GL API from libOSMesa, so prototypes can be used directly instead of
// loading function pointers.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// After osmesa.h, which brings gl.h and the types glext.h needs.
#include <GL/glext.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "render/gl_backend.hpp"

namespace sightline::render::gl {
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

void check_gl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "%x", e);
    throw std::runtime_error(std::string("OpenGL error during ") + what + " (code 0x" + code + ")");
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
    throw std::runtime_error(std::string("shader '") + name + "' does not compile: " + log);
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
    throw std::runtime_error(std::string("shader program '") + name + "' does not link: " + log);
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

void set_vec3(GLuint program, const char* name, const float (&v)[3]) {
  glUniform3f(glGetUniformLocation(program, name), v[0], v[1], v[2]);
}

class OsmesaBackend final : public GlBackend {
 public:
  OsmesaBackend() {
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
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_) {
      throw std::runtime_error(
          "OSMesa context creation failed (OpenGL 4.5 core profile unavailable)");
    }
    try {
      make_current();
      mesh_program_ = link_program(kMeshVertexShader, kMeshFragmentShader, "mesh");
      overlay_program_ = link_program(kOverlayVertexShader, kOverlayFragmentShader, "overlay");
      glGenVertexArrays(1, &vao_);
      glGenBuffers(1, &vbo_);
      glGetIntegerv(GL_MAX_SAMPLES, &max_samples_);
      GLint rb = 0, vp[2] = {0, 0};
      glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
      glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
      max_size_ = std::min({rb, vp[0], vp[1]});
      check_gl("initialisation");
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }

  ~OsmesaBackend() override {
    // Deleting GL objects needs the context current; if that fails the context's destruction
    // frees them anyway.
    if (OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      release_framebuffers();
      glDeleteBuffers(1, &vbo_);
      glDeleteVertexArrays(1, &vao_);
      glDeleteProgram(mesh_program_);
      glDeleteProgram(overlay_program_);
    }
    OSMesaDestroyContext(context_);
  }

  int max_image_size() const override { return max_size_; }
  int max_samples() const override { return max_samples_; }

  void draw(const Frame& f, std::uint8_t* rgba) override {
    const int w = f.width, h = f.height;
    make_current();
    ensure_framebuffers(w, h, f.samples);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glViewport(0, 0, w, h);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glClearColor(f.background[0], f.background[1], f.background[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao_);

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    if (f.mesh.count > 0) draw_mesh(f);

    // Hidden stretches: a faded copy drawn over everything without touching depth, then the
    // full path depth-tested so it covers the faded copy wherever it is actually visible.
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    draw_overlay(f.path_hidden, w, h);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    draw_overlay(f.path_visible, w, h);
    glDisable(GL_DEPTH_TEST);
    draw_overlay(f.on_top, w, h);
    check_gl("drawing");

    // Resolve the samples, then read back.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    check_gl("read-back");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

 private:
  void make_current() {
    if (!OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

  void release_framebuffers() {
    if (msaa_fbo_) glDeleteFramebuffers(1, &msaa_fbo_);
    if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
    GLuint rbs[3] = {msaa_colour_, msaa_depth_, resolve_colour_};
    glDeleteRenderbuffers(3, rbs);
    msaa_fbo_ = msaa_colour_ = msaa_depth_ = resolve_fbo_ = resolve_colour_ = 0;
    fb_width_ = fb_height_ = 0;
    fb_samples_ = -1;
  }

  // Framebuffers are kept between pictures of the same size and sample count.
  void ensure_framebuffers(int w, int h, int samples) {
    if (w == fb_width_ && h == fb_height_ && samples == fb_samples_) return;
    release_framebuffers();
    glGenFramebuffers(1, &msaa_fbo_);
    glGenRenderbuffers(1, &msaa_colour_);
    glGenRenderbuffers(1, &msaa_depth_);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      release_framebuffers();
      throw std::runtime_error("the multisampled framebuffer (" + std::to_string(w) + "x" +
                               std::to_string(h) + ", " + std::to_string(samples) +
                               " samples) is incomplete");
    }
    glGenFramebuffers(1, &resolve_fbo_);
    glGenRenderbuffers(1, &resolve_colour_);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_colour_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      release_framebuffers();
      throw std::runtime_error("the resolve framebuffer is incomplete");
    }
    check_gl("framebuffer creation");
    fb_width_ = w;
    fb_height_ = h;
    fb_samples_ = samples;
  }

  void draw_overlay(Span<OverlayVertex> tris, int w, int h) {
    if (tris.count == 0) return;
    glUseProgram(overlay_program_);
    glUniform2f(glGetUniformLocation(overlay_program_, "image_size"), static_cast<float>(w),
                static_cast<float>(h));
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(tris.count * sizeof(OverlayVertex)),
                 tris.data, GL_STREAM_DRAW);
    overlay_attributes();
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tris.count));
  }

  void draw_mesh(const Frame& f) {
    glUseProgram(mesh_program_);
    glUniformMatrix4fv(glGetUniformLocation(mesh_program_, "clip_from_model"), 1, GL_FALSE,
                       f.clip_from_model);
    set_vec3(mesh_program_, "to_viewer", f.to_viewer);
    set_vec3(mesh_program_, "key_light", f.key_light);
    set_vec3(mesh_program_, "fill_light", f.fill_light);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(f.mesh.count * sizeof(MeshVertex)),
                 f.mesh.data, GL_STREAM_DRAW);
    mesh_attributes();
    // Mesh pushed back a little in depth so a path lying on the surface wins the depth test.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 2.0f);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(f.mesh.count));
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisableVertexAttribArray(2);
  }

  OSMesaContext context_ = nullptr;
  // OSMesa needs a client buffer to make a context current; the pictures go to FBOs, so a tiny
  // one suffices.
  std::vector<std::uint8_t> dummy_ = std::vector<std::uint8_t>(4 * 4 * 4, 0);
  GLuint mesh_program_ = 0, overlay_program_ = 0;
  GLuint vao_ = 0, vbo_ = 0;
  GLint max_samples_ = 1, max_size_ = 0;
  GLuint msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0, resolve_fbo_ = 0, resolve_colour_ = 0;
  int fb_width_ = 0, fb_height_ = 0, fb_samples_ = -1;
};

}  // namespace
}  // namespace sightline::render::gl

// No exception crosses the module's C entry point.
extern "C" __attribute__((visibility("default"))) sightline::render::gl::GlBackend*
sightline_create_gl_backend(char* error, std::size_t error_size) {
  try {
    return new sightline::render::gl::OsmesaBackend();
  } catch (const std::exception& e) {
    if (error_size > 0) std::snprintf(error, error_size, "%s", e.what());
  } catch (...) {
    if (error_size > 0) std::snprintf(error, error_size, "unknown error");
  }
  return nullptr;
}
static_assert(
    std::is_same_v<decltype(&sightline_create_gl_backend), sightline::render::gl::CreateBackend>,
    "the entry point has the type gl_module.cpp looks up");
