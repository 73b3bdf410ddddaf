# ThreadSanitizer tree only (-DSIGHTLINE_TSAN=ON): checks that core/parallel.cpp's
# happens-before annotations plus scripts/tsan.supp leave no report on correct code and still
# report a real race. TSAN_OPTIONS comes from the environment (docs/hardening.md).
# Only the wrapper is compiled in (not all of sightline_core), so the check builds in seconds.
add_executable(tsan_parallel_probe parallel_probe.cpp ${PROJECT_SOURCE_DIR}/core/parallel.cpp)
target_include_directories(tsan_parallel_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tsan_parallel_probe PRIVATE TBB::tbb)
sightline_target_warnings(tsan_parallel_probe)
enable_testing()
add_test(NAME tsan_parallel_clean COMMAND tsan_parallel_probe)
add_test(NAME tsan_parallel_race_reported COMMAND tsan_parallel_probe race)
# The race variant passes only if TSan reports a race whose innermost frame is in the probe
# itself (the deliberate one), not one in core/parallel.cpp or TBB.
set_tests_properties(tsan_parallel_race_reported PROPERTIES
  PASS_REGULAR_EXPRESSION "SUMMARY: ThreadSanitizer: data race [^\n]*parallel_probe.cpp")
