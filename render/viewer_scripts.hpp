#pragma once
// The scripts report.html inlines for its 3D view, read at build time (render/CMakeLists.txt):
// three.js r111 and its glTF loader and orbit controls from Debian's libjs-three (MIT licence,
// their notices kept), and render/report_viewer.js.
#include <string>

namespace sightline::render::viewer_scripts {

std::string three_js();
std::string gltf_loader_js();
std::string orbit_controls_js();
std::string report_viewer_js();

}  // namespace sightline::render::viewer_scripts
