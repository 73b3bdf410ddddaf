#pragma once
// Orthographic cameras for the standard views, fitted to a bounding box.
//
// Orthographic rather than perspective: inspection pictures are read for where things are, and a
// parallel projection keeps sizes comparable across the model and makes "top"/"front"/"side"
// true engineering views. The world is taken as z-up.
//
//   top   looks down -z (x to the right, y up the picture)
//   front looks along +y from -y (x right, z up)
//   side  looks along -x from +x (y right, z up)
//   iso   looks from the (+x, -y, +z) octant along (-1, 1, -1)/sqrt(3), z up the picture, so it
//         shows the front, the right side and the top at once (or along `iso_forward`, e.g.
//         render/iso_direction.hpp's choice for the model)
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "core/math.hpp"

namespace sightline::render {

enum class View { Iso, Top, Front, Side };

// "iso", "top", "front", "side" (exact, lower case). Anything else is a
// ParameterError("view", ...) listing the valid names.
View parse_view(std::string_view name);
std::string view_name(View view);

// A rectangle of pixels, top-left origin, y downwards.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

// A projected point: pixel coordinates (continuous; pixel (i, j) covers [i, i+1) x [j, j+1),
// y downwards from the top edge) and normalised depth in [-1, 1] for points inside the fitted
// box (smaller is nearer the viewer).
struct ScreenPoint {
  double x = 0;
  double y = 0;
  double depth = 0;
};

struct Camera {
  View view = View::Iso;
  int image_width = 1;
  int image_height = 1;
  Vec3 target = Vec3::Zero();        // world point drawn at (centre_x, centre_y)
  Vec3 forward = -Vec3::UnitZ();     // viewing direction (into the picture), unit
  Vec3 right = Vec3::UnitX();        // picture x axis in the world, unit
  Vec3 up = Vec3::UnitY();           // picture up axis in the world, unit
  double pixels_per_metre = 1.0;
  double centre_x = 0.5;
  double centre_y = 0.5;
  double depth_half_range = 1.0;     // world distance from target mapped to depth +-1

  ScreenPoint project(const Vec3& world) const;

  // The OpenGL clip-space matrix for vertices given relative to `origin` (world = v + origin).
  // Subtracting an origin near the model before converting to float keeps precision for models
  // far from the world origin (site coordinates).
  Eigen::Matrix4d clip_from_relative(const Vec3& origin) const;
};

// The camera for `view` that shows all of `content` inside `frame` of a width x height image,
// centred, with `margin` (a fraction of the frame's smaller side) left free on every side.
// An empty box is treated as the unit cube at the origin; a flat or point-like box is still
// framed (a zero extent places no constraint on the scale).
// `iso_forward`: the iso view's direction (unit, not vertical); ignored by the other views.
// Preconditions: width, height > 0; frame lies inside the image with positive size.
Camera fit_camera(View view, const Aabb& content, int width, int height, const PixelRect& frame,
                  double margin = 0.05,
                  const Vec3& iso_forward = Vec3(-1.0, 1.0, -1.0).normalized());

}  // namespace sightline::render
