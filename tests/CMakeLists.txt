find_package(Catch2 2 REQUIRED)
# Mission tests parse the KML with a real XML parser and compare with GeographicLib itself.
find_package(pugixml REQUIRED)
include(Catch)

# Three layers, one executable each, every test labelled with its layer:
#   unit/     calls into the libraries against known answers: analytic scenes, brute force on
#             small cases, properties (sightline_unit_tests);
#   cli/      runs the built `sightline` (tests/cli_run.hpp): flags, exit codes, files written,
#             batch process control (sightline_cli_tests);
#   regress/  sweeps: real-file collections, fuzzing crashers, agreement on real models
#             (sightline_regress_tests).
# Label `quick` = unit + cli: the edit-compile-test loop (`ctest --test-dir build -L quick -j2`,
# under 3 minutes on 2 cores), so a slow case (a sweep, a long plan) belongs in regress/.
# The shared helpers (tests/*.hpp) stay at the top and are included as "tests/NAME.hpp".
add_library(sightline_test_main OBJECT main.cpp)
target_link_libraries(sightline_test_main PRIVATE Catch2::Catch2)

# A test file left at the top (tests/test_*.cpp, as before the layers) is still built and run:
# into the unit layer, with a configure-time warning that says where it should go.
file(GLOB SIGHTLINE_STRAY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(stray ${SIGHTLINE_STRAY_TESTS})
  file(RELATIVE_PATH stray_name ${PROJECT_SOURCE_DIR} ${stray})
  message(WARNING "${stray_name} is outside the test layers: built into sightline_unit_tests "
                  "(labels unit, quick). Move it to tests/unit, tests/cli (spawns the CLI) or "
                  "tests/regress (sweeps, real-file collections).")
endforeach()

function(sightline_test_layer layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(layer STREQUAL "unit")
    list(APPEND sources ${SIGHTLINE_STRAY_TESTS})
  endif()
  set(target sightline_${layer}_tests)
  add_executable(${target} ${sources} $<TARGET_OBJECTS:sightline_test_main>)
  target_link_libraries(${target} PRIVATE sightline_app sightline_core sightline_io sightline_render
    Catch2::Catch2 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
    pugixml::pugixml PkgConfig::GEOGRAPHICLIB)
  target_compile_definitions(${target} PRIVATE
    SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SIGHTLINE_CLI="$<TARGET_FILE:sightline>")
  add_dependencies(${target} sightline)
  if(layer STREQUAL "cli")
    # The executable with the batch worker's fault hook (tools/CMakeLists.txt).
    target_compile_definitions(${target} PRIVATE
      SIGHTLINE_CLI_TEST_HOOKS="$<TARGET_FILE:sightline_test_hooks>")
    add_dependencies(${target} sightline_test_hooks)
  endif()
  sightline_target_warnings(${target})
  if(layer STREQUAL "regress")
    catch_discover_tests(${target} PROPERTIES TIMEOUT 300 LABELS regress)
  else()
    # PROPERTIES reaches set_tests_properties as a flat list, so a second label cannot be
    # passed there: a script of our own, which ctest reads after the discovered tests, adds it.
    catch_discover_tests(${target} PROPERTIES TIMEOUT 300 LABELS ${layer} TEST_LIST ${target}_all)
    set(label_script ${CMAKE_CURRENT_BINARY_DIR}/${target}_quick_label.cmake)
    # Cases named "browser: ..." drive headless Chromium: label `browser` instead of `quick`
    # (`ctest -L browser` runs them alone, `-LE browser` leaves them out). Each case is labelled
    # once: ctest adds a second LABELS setting to the first rather than replacing it.
    file(WRITE ${label_script}
         "foreach(name IN LISTS ${target}_all)\n"
         "  if(name MATCHES \"^browser: \")\n"
         "    set_tests_properties(\"\${name}\" PROPERTIES LABELS \"${layer};browser\")\n"
         "  else()\n"
         "    set_tests_properties(\"\${name}\" PROPERTIES LABELS \"${layer};quick\")\n"
         "  endif()\n"
         "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_script})
  endif()

  # catch_discover_tests hands the names to CMake as a list: a ';' splits a name, and a '[' or
  # ']' (CMake's bracket grouping) makes ';' stop separating, so the cases after it merge into
  # one ctest entry that runs nothing (this happened: about 60 cases went silently unrun).
  # Fail loudly.
  add_test(NAME test_names_are_cmake_list_safe_${layer}
           COMMAND sh -c "! \"$1\" --list-test-names-only | grep -n '[][;]'" sh $<TARGET_FILE:${target}>)
  set_tests_properties(test_names_are_cmake_list_safe_${layer} PROPERTIES LABELS "${layer};quick")
endfunction()

sightline_test_layer(unit)
sightline_test_layer(cli)
sightline_test_layer(regress)
# `cmake --build build --target sightline_tests` builds every layer.
add_custom_target(sightline_tests DEPENDS sightline_unit_tests sightline_cli_tests
                                          sightline_regress_tests)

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
                       LABELS "cli;recipe" RUN_SERIAL TRUE)
endforeach()
