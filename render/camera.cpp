#include "render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace sightline::render {

View parse_view(std::string_view name) {
  if (name == "iso") return View::Iso;
  if (name == "top") return View::Top;
  if (name == "front") return View::Front;
  if (name == "side") return View::Side;
  throw ParameterError("view", "'" + std::string(name) + "' is not one of iso, top, front, side");
}

std::string view_name(View view) {
  switch (view) {
    case View::Iso:
      return "iso";
    case View::Top:
      return "top";
    case View::Front:
      return "front";
    case View::Side:
      return "side";
  }
  return "iso";
}

ScreenPoint Camera::project(const Vec3& world) const {
  const Vec3 d = world - target;
  return {centre_x + pixels_per_metre * d.dot(right), centre_y - pixels_per_metre * d.dot(up),
          d.dot(forward) / depth_half_range};
}

Eigen::Matrix4d Camera::clip_from_relative(const Vec3& origin) const {
  // Same mapping as project(), followed by pixels -> normalised device coordinates:
  // ndc_x = 2 px / W - 1, ndc_y = 1 - 2 py / H (GL's y points up).
  const double w = image_width, h = image_height, s = pixels_per_metre;
  const Vec3 o = origin - target;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.block<1, 3>(0, 0) = (2.0 * s / w) * right.transpose();
  m(0, 3) = 2.0 * (centre_x + s * o.dot(right)) / w - 1.0;
  m.block<1, 3>(1, 0) = (2.0 * s / h) * up.transpose();
  m(1, 3) = 1.0 - 2.0 * (centre_y - s * o.dot(up)) / h;
  m.block<1, 3>(2, 0) = forward.transpose() / depth_half_range;
  m(2, 3) = o.dot(forward) / depth_half_range;
  m(3, 3) = 1.0;
  return m;
}

Camera fit_camera(View view, const Aabb& content, int width, int height, const PixelRect& frame,
                  double margin, const Vec3& iso_forward) {
  Camera cam;
  cam.view = view;
  cam.image_width = std::max(width, 1);
  cam.image_height = std::max(height, 1);
  Vec3 up_hint = Vec3::UnitZ();
  switch (view) {
    case View::Top:
      cam.forward = -Vec3::UnitZ();
      up_hint = Vec3::UnitY();
      break;
    case View::Front:
      cam.forward = Vec3::UnitY();
      break;
    case View::Side:
      cam.forward = -Vec3::UnitX();
      break;
    case View::Iso:
      cam.forward = iso_forward.normalized();
      break;
  }
  cam.right = cam.forward.cross(up_hint).normalized();
  cam.up = cam.right.cross(cam.forward).normalized();

  Aabb box = content;
  if (box.empty()) {
    box.add(Vec3::Zero());
    box.add(Vec3::Ones());
  }
  cam.target = box.centre();
  // Extents of the box's eight corners on the picture axes; symmetric about the centre, so the
  // target lands in the middle of the frame.
  double ext_x = 0.0, ext_y = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c((i & 1) ? box.max.x() : box.min.x(), (i & 2) ? box.max.y() : box.min.y(),
                 (i & 4) ? box.max.z() : box.min.z());
    const Vec3 d = c - cam.target;
    ext_x = std::max(ext_x, 2.0 * std::abs(d.dot(cam.right)));
    ext_y = std::max(ext_y, 2.0 * std::abs(d.dot(cam.up)));
  }
  const double free_px = std::clamp(margin, 0.0, 0.45) * std::min(frame.width, frame.height);
  const double avail_x = std::max(1.0, frame.width - 2.0 * free_px);
  const double avail_y = std::max(1.0, frame.height - 2.0 * free_px);
  // A zero extent would divide by zero; relative to the box's size it is "no constraint".
  const double tiny = 1e-12 * (1.0 + box.diagonal() + cam.target.cwiseAbs().maxCoeff());
  double s = kInf;
  if (ext_x > tiny) s = std::min(s, avail_x / ext_x);
  if (ext_y > tiny) s = std::min(s, avail_y / ext_y);
  if (!std::isfinite(s)) s = 1.0;  // a single point: any scale frames it
  cam.pixels_per_metre = s;
  cam.centre_x = frame.x + 0.5 * frame.width;
  cam.centre_y = frame.y + 0.5 * frame.height;
  // Depth range covers the whole box (its half diagonal) with slack, so nothing in it is clipped.
  cam.depth_half_range = std::max(0.5 * box.diagonal() * 1.05, 1e-9);
  return cam;
}

}  // namespace sightline::render
