#include "core/geometry/up_axis.hpp"

#include "core/error.hpp"

namespace sightline {

UpAxis parse_up_axis(std::string_view text, const std::string& flag) {
  std::string_view t = text;
  int sign = 1;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    sign = t.front() == '-' ? -1 : 1;
    t.remove_prefix(1);
  }
  if (t.size() == 1 &&
      (t[0] == 'x' || t[0] == 'y' || t[0] == 'z' || t[0] == 'X' || t[0] == 'Y' || t[0] == 'Z')) {
    const char c = static_cast<char>(t[0] | 0x20);  // lower case
    return {c - 'x', sign};
  }
  throw ParameterError(
      flag, "'" + std::string(text) + "' is not an axis (expected auto, +x, -x, +y, -y, +z or -z)");
}

std::string to_string(UpAxis up) {
  return std::string(up.sign < 0 ? "-" : "+") + static_cast<char>('x' + up.axis);
}

Mat3 to_plan_frame(UpAxis up) {
  Mat3 r;
  switch (up.axis * up.sign) {
    case 2:  // +z
      r << 1, 0, 0, 0, 1, 0, 0, 0, 1;
      break;
    case -2:  // -z: half turn about x
      r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
      break;
    case 1:  // +y: quarter turn about x
      r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
      break;
    case -1:  // -y
      r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
      break;
    default:  // x: axis 0, told apart by the sign
      if (up.sign > 0) {
        r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
      } else {
        r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
      }
  }
  return r;
}

}  // namespace sightline
