# Warnings as errors for the project's own targets only (third-party headers are SYSTEM).
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s string concatenation at -O3.
function(sightline_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror -Wno-restrict)
endfunction()
