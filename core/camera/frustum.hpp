#pragma once
// The view frustum of a camera pose (unbounded in depth; range is the sensor's business).
// A point q is in view from the apex v when, with d = q - v: d.f > 0, |d.r| <= tan(H/2) d.f
// and |d.u| <= tan(V/2) d.f.
#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"

namespace sightline {

class Frustum {
 public:
  Frustum(const Pose& pose, const CameraModel& camera);
  Frustum(const Pose& pose, double tan_half_h, double tan_half_v);

  const Vec3& apex() const { return apex_; }
  const CameraFrame& frame() const { return frame_; }
  // Is d (a point minus the apex) inside the frustum?
  bool contains_offset(const Vec3& d) const {
    const double depth = d.dot(frame_.forward);
    return depth > 0.0 && std::abs(d.dot(frame_.right)) <= tan_h_ * depth &&
           std::abs(d.dot(frame_.up)) <= tan_v_ * depth;
  }
  bool contains(const Vec3& q) const { return contains_offset(q - apex_); }
  double tan_half_h() const { return tan_h_; }
  double tan_half_v() const { return tan_v_; }

 private:
  Vec3 apex_;
  CameraFrame frame_;
  double tan_h_, tan_v_;
};

}  // namespace sightline
