#pragma once
// The 2D composition of a picture: where the model, the legend and the caption band go, and the
// screen-space triangles of everything drawn over the shaded mesh (path, markers, text panels).
// Pure CPU geometry; the GL renderer only uploads and draws it.
#include "core/math.hpp"
#include "render/camera.hpp"
#include "render/overlay_geometry.hpp"
#include "render/render_scene.hpp"

namespace sightline::render {

struct PictureLayout {
  // Pixel size of one font unit and base size of markers and lines, grown with the picture so a
  // 1600 x 1200 image and a 320 x 240 thumbnail look alike.
  double ui_scale = 1.0;
  PixelRect model_frame;      // area the camera fits the scene into (all above the caption)
  double caption_top = 0.0;   // y of the caption band's top edge (== height when no caption)
};

PictureLayout picture_layout(const RenderScene& scene, int width, int height);

// Bounding box of what must be in frame: mesh bbox, path, guards and start.
Aabb scene_bounds(const RenderScene& scene);

struct SceneOverlays {
  OverlayTriangles path_hidden;   // faded, thinner copy drawn without depth test
  OverlayTriangles path_visible;  // full path, depth-tested against the mesh
  OverlayTriangles on_top;        // markers, numbers, legend, caption: no depth test
};

// Builds the overlay triangles for `scene` seen through `camera` with `layout`.
SceneOverlays build_overlays(const RenderScene& scene, const Camera& camera,
                             const PictureLayout& layout);

}  // namespace sightline::render
