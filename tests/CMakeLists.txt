find_package(Catch2 2 REQUIRED)
# Mission tests parse the KML with a real XML parser and compare with GeographicLib itself.
find_package(pugixml REQUIRED)
include(Catch)
file(GLOB SIGHTLINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sightline_tests ${SIGHTLINE_TEST_SOURCES})
target_link_libraries(sightline_tests PRIVATE sightline_core sightline_io sightline_render
  Catch2::Catch2 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
  pugixml::pugixml PkgConfig::GEOGRAPHICLIB)
target_compile_definitions(sightline_tests PRIVATE
  SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIGHTLINE_CLI="$<TARGET_FILE:sightline>")
add_dependencies(sightline_tests sightline)
sightline_target_warnings(sightline_tests)
catch_discover_tests(sightline_tests PROPERTIES TIMEOUT 300)

# The batch recipes of docs/batch.md run as written (tests/recipes/): Slurm on a one-node
# localhost cluster (root + slurm-wlm + munge) and GNU parallel. Exit 77 = skipped (says why).
# Label `recipe`: scripts/test.sh leaves them out of the sanitizer pass (about 60 s of Slurm).
foreach(recipe slurm_batch parallel_batch)
  add_test(NAME recipe_${recipe}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recipes/${recipe}.sh $<TARGET_FILE:sightline>
                   ${PROJECT_SOURCE_DIR})
  # RUN_SERIAL: each runs several batches at once (and a CPU-bound input until its time limit);
  # beside other tests they made test_batch's time-limit case flaky on a 2-core machine.
  set_tests_properties(recipe_${recipe} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240
                       LABELS recipe RUN_SERIAL TRUE)
endforeach()

# catch_discover_tests hands the names to CMake as a list: a ';' splits a name, and a '[' or ']'
# (CMake's bracket grouping) makes ';' stop separating, so the cases after it merge into one
# ctest entry that runs nothing (this happened: about 60 cases went silently unrun). Fail loudly.
add_test(NAME test_names_are_cmake_list_safe
         COMMAND sh -c "! \"$1\" --list-test-names-only | grep -n '[][;]'" sh $<TARGET_FILE:sightline_tests>)
