#pragma once
// The camera's frame, z up, roll 0 (gimbals keep the horizon level). Yaw y is measured from +x
// towards +y; pitch p from the horizontal, -90 = straight down:
//   forward f = (cos p cos y, cos p sin y, sin p), right r = (sin y, -cos y, 0), up u = r x f.
#include "core/math.hpp"

namespace sightline {

struct Orientation {
  double yaw_deg = 0.0;    // from +x towards +y
  double pitch_deg = 0.0;  // from the horizontal, in [-90, 90]
};

// A guard with a camera: where it stands and where it looks.
struct Pose {
  Vec3 position = Vec3::Zero();
  Orientation view;
};

struct CameraFrame {
  Vec3 forward, right, up;  // unit, orthogonal
};

CameraFrame camera_frame(const Orientation& o);

// The orientation whose forward axis points along d (non-zero); yaw 0 when d is vertical.
Orientation orientation_towards(const Vec3& d);

// Yaw wrapped into (-180, 180].
double wrap_yaw_deg(double yaw_deg);

}  // namespace sightline
