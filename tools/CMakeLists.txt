# The `sightline` command: one file per sub-command over sightline_app (app/), plus the batch
# runner's process control.
file(GLOB SIGHTLINE_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sightline ${SIGHTLINE_TOOL_SOURCES})
target_compile_definitions(sightline PRIVATE SIGHTLINE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(sightline PRIVATE sightline_app sightline_core sightline_io
  sightline_render CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json embree TBB::tbb)
sightline_target_warnings(sightline)
# Put the executable at the top of the build tree so the README's commands are short.
set_target_properties(sightline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
