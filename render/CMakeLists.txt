# sightline_render: off-screen OSMesa snapshots and HTML reports.
file(GLOB SIGHTLINE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SIGHTLINE_RENDER_SOURCES)
  add_library(sightline_render STATIC ${SIGHTLINE_RENDER_SOURCES})
  # sightline_io: pictures and reports are written with io's atomic file output.
  target_link_libraries(sightline_render
    PUBLIC sightline_core sightline_io nlohmann_json::nlohmann_json
    PRIVATE PkgConfig::OSMESA PNG::PNG)
  sightline_target_warnings(sightline_render)
else()
  add_library(sightline_render INTERFACE)
  target_link_libraries(sightline_render INTERFACE sightline_core)
endif()
