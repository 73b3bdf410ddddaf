#include "core/camera/frustum.hpp"

namespace sightline {

Frustum::Frustum(const Pose& pose, double tan_half_h, double tan_half_v)
    : apex_(pose.position), frame_(camera_frame(pose.view)), tan_h_(tan_half_h), tan_v_(tan_half_v) {}

Frustum::Frustum(const Pose& pose, const CameraModel& camera)
    : Frustum(pose, camera.tan_half_h(), camera.tan_half_v()) {}

}  // namespace sightline
