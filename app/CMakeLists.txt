# sightline_app: the front end the `sightline` CLI (tools/) and the Python module (python/)
# share: the plan job (input kind, checks, plan, output folder), the flags and their checks,
# the visibility and audit queries, replaying a stored plan and mission export. tools/ and
# python/ only parse their arguments and print or bind the results.
file(GLOB SIGHTLINE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sightline_app STATIC ${SIGHTLINE_APP_SOURCES})
target_link_libraries(sightline_app PUBLIC sightline_core sightline_io sightline_render
  CLI11::CLI11 nlohmann_json::nlohmann_json)
sightline_target_warnings(sightline_app)
