# Warnings as errors for the project's own targets only (third-party headers are SYSTEM).
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s string concatenation at -O3
# (GCC only; clang, used for the fuzzers, does not know the option).
function(sightline_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()
