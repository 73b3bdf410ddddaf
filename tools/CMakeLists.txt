# The `sightline` command: one file per sub-command over sightline_app (app/), plus the batch
# runner's process control.
file(GLOB SIGHTLINE_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The worker's test fault (tools/worker_fault.hpp) is compiled into each executable on its own:
# empty in `sightline`, live only in the test build below.
list(REMOVE_ITEM SIGHTLINE_TOOL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/worker_fault.cpp)
add_library(sightline_tool_objects OBJECT ${SIGHTLINE_TOOL_SOURCES})
# The global operator new (huge pages for large blocks) stands alone: no unity batch, no
# precompiled header.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/huge_page_allocation.cpp PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON)
target_compile_definitions(sightline_tool_objects PUBLIC
  SIGHTLINE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(sightline_tool_objects PUBLIC sightline_app sightline_core sightline_io
  sightline_render CLI11::CLI11 nlohmann_json::nlohmann_json embree TBB::tbb)
sightline_target_warnings(sightline_tool_objects)

add_executable(sightline worker_fault.cpp)
target_link_libraries(sightline PRIVATE sightline_tool_objects)
sightline_target_warnings(sightline)
# Put the executable at the top of the build tree so the README's commands are short.
set_target_properties(sightline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `sightline` with the batch worker's fault hook (SIGHTLINE_TEST_WORKER_FAULT) for the CLI
# tests; never installed. Beside `sightline`, so it finds the render module the same way.
add_executable(sightline_test_hooks worker_fault.cpp)
target_link_libraries(sightline_test_hooks PRIVATE sightline_tool_objects)
target_compile_definitions(sightline_test_hooks PRIVATE SIGHTLINE_WORKER_TEST_HOOKS=1)
sightline_target_warnings(sightline_test_hooks)
set_target_properties(sightline_test_hooks PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${PROJECT_BINARY_DIR})
