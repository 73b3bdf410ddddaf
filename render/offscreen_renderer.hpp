#pragma once
// Draws a RenderScene into an RGB image without a display: Mesa's OSMesa gives an OpenGL 4.5
// core-profile context in memory (llvmpipe on the CPU), the picture is drawn into a multisampled
// framebuffer object (antialiasing) and resolved before read-back. OSMesa lives in a module
// loaded on the first OffscreenRenderer (render/gl_module.hpp), so programs that never draw
// neither load it nor need it installed.
//
// What one picture contains, back to front:
//   - the mesh, flat-shaded per triangle (two-sided directional key + fill light), coloured by
//     RenderScene::triangle_colours;
//   - the path as a thick screen-space polyline with the path_colour() gradient; stretches hidden
//     behind the surface are drawn thinner and faded, so the whole tour stays readable;
//   - guard discs numbered 1..n in tour order and a square "S" start marker, always on top;
//   - a legend panel at the top left and a caption band across the bottom.
//
// Same scene and options give the same bytes: no clocks, no randomness, fixed draw order.
#include <memory>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/iso_direction.hpp"
#include "render/render_scene.hpp"

namespace sightline::render {

struct RenderOptions {
  int width = 1600;   // pixels, 1..max_image_size()
  int height = 1200;  // pixels, 1..max_image_size()
  View view = View::Iso;
  int msaa_samples = 8;  // lowered to what the driver supports; <= 1 disables multisampling
  Vec3 iso_forward = default_iso_forward();  // the iso view's direction (iso_direction.hpp)
};

struct RenderResult {
  Image image;
  Camera camera;  // the camera the picture was drawn with, for projecting world points onto it
};

// The camera render() uses for this scene and these options: the chosen view fitted to the mesh's
// bounding box, the path, the guards and the start, inside the area above the caption band.
Camera scene_camera(const RenderScene& scene, const RenderOptions& options);

class OffscreenRenderer {
 public:
  // Loads the OSMesa module (first time only), creates the context and compiles the shaders.
  // Throws RenderError with the reason when the module or libOSMesa is missing, no GL 4.5 core
  // context can be had or a shader fails to build.
  OffscreenRenderer();
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Draws one picture. Throws ParameterError ("size" when width or height is out of range,
  // "triangle_colours" when their count is neither 0 nor the mesh's triangle count, "scene" for a
  // non-finite point) and RenderError when the driver fails. Not thread-safe: one renderer per
  // thread (the context is made current on the calling thread).
  RenderResult render(const RenderScene& scene, const RenderOptions& options);

  // Largest width or height the driver accepts for one picture.
  int max_image_size() const;
  // Samples per pixel the driver allows at most (what msaa_samples is capped to).
  int max_msaa_samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::render
