# Warnings as errors for the project's own targets only (third-party headers are SYSTEM).
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s string concatenation at -O3
# (GCC only; clang, used for the fuzzers, does not know the option).
# -Wno-maybe-uninitialized under the sanitizers: GCC 12's ASan instrumentation makes it report
# false positives inside libstdc++ (std::function in <regex>, compiled into Catch2's main).
function(sightline_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  if(SIGHTLINE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()
