#pragma once
// A length as messages print it: four significant digits and the unit ("0.2500 m" is "0.25 m").
#include <cstdio>
#include <string>

namespace sightline {

inline std::string metres_text(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g m", metres);
  return buf;
}

}  // namespace sightline
