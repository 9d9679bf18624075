# Compiler settings every teamtune target shares (through teamtune_options).
#
# -ffp-contract=off is part of the determinism contract (docs/DETERMINISM.md):
# fused multiply-adds would make results depend on what the compiler chose to fuse.
# -ffast-math is never used for the same reason.
add_library(teamtune_options INTERFACE)
target_compile_options(teamtune_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -ffp-contract=off -fno-fast-math)
if(TEAMTUNE_WERROR)
  target_compile_options(teamtune_options INTERFACE -Werror)
endif()
# Under ASan Eigen assumes malloc is not 16-byte aligned and allocates its matrices by hand
# (an offset into a larger block), while Debian's pagmo, built without ASan, frees the
# matrices of its CMA-ES with plain free(): "attempting free on address which was not
# malloc()-ed". ASan's malloc is 16-byte aligned like glibc's, so sanitised builds tell
# Eigen so and allocate as the libraries do.
if(TEAMTUNE_SANITIZE OR TEAMTUNE_FUZZ)
  target_compile_definitions(teamtune_options INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(TEAMTUNE_SANITIZE)
  target_compile_options(teamtune_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(teamtune_options INTERFACE -fsanitize=address,undefined)
endif()
if(TEAMTUNE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TEAMTUNE_FUZZ needs clang (libFuzzer): cmake --preset fuzz")
  endif()
  target_compile_options(teamtune_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(teamtune_options INTERFACE -fsanitize=address,undefined)
endif()
