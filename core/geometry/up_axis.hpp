#pragma once
// A model file's up axis, and the proper rotation that turns the file's frame into the plan
// frame: right-handed, z up, metres. Every stage downstream of loading (free space, camera yaw
// and pitch, flight bands, pictures, missions) takes +z as up.
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace sightline {

using Mat3 = Eigen::Matrix3d;

struct UpAxis {
  int axis = 2;  // 0 = x, 1 = y, 2 = z
  int sign = 1;  // +1 or -1
  bool operator==(const UpAxis&) const = default;
};

// "+x", "-x", "+y", "-y", "+z" or "-z" ("x" means "+x"). Throws ParameterError(flag: the setting's
// key) otherwise.
UpAxis parse_up_axis(std::string_view text, const std::string& flag = "up");

// "+x" .. "-z".
std::string to_string(UpAxis up);

// The rotation R (det +1, never a mirror) with R * up = +z, as the smallest turn about a
// horizontal axis of the file: +z: identity; -z: a half turn about x; +y: (x,y,z) -> (x,-z,y)
// and -y: (x,y,z) -> (x,z,-y), quarter turns about x; +x: (x,y,z) -> (-z,y,x) and
// -x: (x,y,z) -> (z,y,-x), quarter turns about y. The +y turn is glTF's convention (its
// inverse maps the plan frame back to glTF's y-up frame). Every entry is 0 or +-1, so applying
// it is exact in floating point.
Mat3 to_plan_frame(UpAxis up);

}  // namespace sightline
