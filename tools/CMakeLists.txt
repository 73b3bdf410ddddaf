# The flags of `plan`, `visibility` and `export` (definitions, parsing, checks), the visibility
# and audit computations, the floor-plan job and the mission export: a library of their own so the Python module (python/)
# takes its keywords from the same definitions and gives the same errors and numbers.
set(SIGHTLINE_FLAG_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_flags.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/camera_flags.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cli_util.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/visibility_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/audit_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/planar_plan_job.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/planar_views.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mission_flags.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sortie_flags.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/locate_mesh.cpp)
add_library(sightline_flags STATIC ${SIGHTLINE_FLAG_SOURCES})
target_link_libraries(sightline_flags PUBLIC sightline_core sightline_io sightline_render
  CLI11::CLI11)
sightline_target_warnings(sightline_flags)

file(GLOB SIGHTLINE_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SIGHTLINE_TOOL_SOURCES ${SIGHTLINE_FLAG_SOURCES})
add_executable(sightline ${SIGHTLINE_TOOL_SOURCES})
target_compile_definitions(sightline PRIVATE SIGHTLINE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(sightline PRIVATE sightline_flags sightline_core sightline_io
  sightline_render CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json embree TBB::tbb)
sightline_target_warnings(sightline)
# Put the executable at the top of the build tree so the README's commands are short.
set_target_properties(sightline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
