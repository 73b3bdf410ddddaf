# sightline_render: off-screen OSMesa snapshots and HTML reports.
file(GLOB SIGHTLINE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The report's 3D view: three.js r111 from Debian's libjs-three, inlined into report.html (with
# our viewer script) so the page needs no network; read at build time into viewer_scripts.cpp.
find_path(SIGHTLINE_THREE_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          DOC "folder of three.min.js (Debian libjs-three)")
if(NOT SIGHTLINE_THREE_DIR OR NOT EXISTS ${SIGHTLINE_THREE_DIR}/examples/js/loaders/GLTFLoader.js)
  message(FATAL_ERROR "three.js not found: install Debian libjs-three (scripts/setup.sh does)")
endif()
set(SIGHTLINE_VIEWER_SCRIPTS
    three_js=${SIGHTLINE_THREE_DIR}/three.min.js
    gltf_loader_js=${SIGHTLINE_THREE_DIR}/examples/js/loaders/GLTFLoader.js
    orbit_controls_js=${SIGHTLINE_THREE_DIR}/examples/js/controls/OrbitControls.js
    report_viewer_js=${CMAKE_CURRENT_SOURCE_DIR}/report_viewer.js)
set(viewer_depends)
foreach(entry ${SIGHTLINE_VIEWER_SCRIPTS})
  string(REGEX REPLACE "^[^=]*=" "" file ${entry})
  list(APPEND viewer_depends ${file})
endforeach()
set(viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_scripts.cpp)
string(REPLACE ";" "\\;" viewer_names "${SIGHTLINE_VIEWER_SCRIPTS}")
add_custom_command(
  OUTPUT ${viewer_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${viewer_cpp} -DNAMESPACE=sightline::render::viewer_scripts
          "-DNAMES=${viewer_names}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${viewer_depends} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the report viewer's scripts")

# Display-only simplification of large meshes in the 3D view.
find_package(meshoptimizer REQUIRED)

add_library(sightline_render STATIC ${SIGHTLINE_RENDER_SOURCES} ${viewer_cpp})
# sightline_io: pictures and reports are written with io's atomic file output. ${CMAKE_DL_LIBS}:
# the OpenGL backend is a module loaded on the first picture (gl_module.cpp).
target_link_libraries(sightline_render
  PUBLIC sightline_core sightline_io nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG meshoptimizer::meshoptimizer ${CMAKE_DL_LIBS})
sightline_target_warnings(sightline_render)

# The OSMesa backend (osmesa/): its own module, so OSMesa and what it pulls in (LLVM, z3, ICU)
# load only in runs that draw. Put at the top of the build tree, beside `sightline`; the loader
# also knows this folder, for the Python module and the tests built elsewhere in the tree.
add_library(sightline_osmesa MODULE ${CMAKE_CURRENT_SOURCE_DIR}/osmesa/osmesa_backend.cpp)
target_include_directories(sightline_osmesa PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sightline_osmesa PRIVATE PkgConfig::OSMESA)
set_target_properties(sightline_osmesa PROPERTIES
  PREFIX "" OUTPUT_NAME sightline_osmesa
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
sightline_target_warnings(sightline_osmesa)
# Whatever links the renderer can draw: build the module with it.
add_dependencies(sightline_render sightline_osmesa)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/gl_module.cpp PROPERTIES
  COMPILE_DEFINITIONS "SIGHTLINE_GL_MODULE_BUILD_DIR=\"${PROJECT_BINARY_DIR}\"")
