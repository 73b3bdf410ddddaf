#pragma once
// The seam between the renderer and OpenGL. OffscreenRenderer (linked into every program) turns a
// scene into vertex arrays and matrices; a GlBackend draws them. The only backend is OSMesa's, in
// its own module (render/osmesa/, built as sightline_osmesa.so) that gl_module.cpp loads with
// dlopen on the first picture: OSMesa brings LLVM, z3 and ICU with it, which a run that draws
// nothing should neither load nor need installed.
//
// Plain data only across the seam (no core types), so the module links nothing but OSMesa.
#include <cstddef>
#include <cstdint>

namespace sightline::render::gl {

struct MeshVertex {
  float position[3];
  float normal[3];
  std::uint8_t rgba[4];
};
static_assert(sizeof(MeshVertex) == 28, "the mesh shader reads a packed 28-byte vertex");

// Same layout as render::OverlayVertex: x, y in pixels (top-left origin, y down), z in [-1, 1].
struct OverlayVertex {
  float x, y, z;
  std::uint8_t rgba[4];
};
static_assert(sizeof(OverlayVertex) == 16, "the overlay shader reads a packed 16-byte vertex");

template <class Vertex>
struct Span {
  const Vertex* data = nullptr;
  std::size_t count = 0;  // vertices; every 3 are one triangle
};

// One picture. Drawn back to front: mesh (depth-tested, pushed back slightly), the hidden path
// (over everything, depth untouched), the visible path (depth-tested), then on_top.
struct Frame {
  int width = 0;  // pixels, 1..max_image_size()
  int height = 0;
  int samples = 0;                  // multisampling, 0 or 2..max_samples()
  float background[3] = {1, 1, 1};  // RGB in [0, 1]
  float clip_from_model[16] = {};   // column-major, for the mesh's positions
  float to_viewer[3] = {}, key_light[3] = {}, fill_light[3] = {};  // unit vectors, model frame
  Span<MeshVertex> mesh;
  Span<OverlayVertex> path_hidden, path_visible, on_top;
};

class GlBackend {
 public:
  virtual ~GlBackend() = default;
  virtual int max_image_size() const = 0;
  virtual int max_samples() const = 0;
  // Writes width * height * 4 RGBA bytes into `rgba`, rows bottom-up (as GL reads them back).
  // Throws std::runtime_error with the driver's reason. Not thread-safe.
  virtual void draw(const Frame& frame, std::uint8_t* rgba) = 0;
};

// The module's one exported function: a new backend (the caller owns it), or null with the
// reason written into `error` (NUL-terminated, at most error_size bytes).
using CreateBackend = GlBackend* (*)(char* error, std::size_t error_size);
inline constexpr const char* kCreateBackendSymbol = "sightline_create_gl_backend";
// The module's file name; gl_module.cpp says where it is looked for.
inline constexpr const char* kModuleFileName = "sightline_osmesa.so";

}  // namespace sightline::render::gl
