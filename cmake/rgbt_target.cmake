# One warning set and one include root for every target of the tree.
function(rgbt_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor
                                           # GCC 12 at -O3 reports `"x" + std::string` as an
                                           # overlapping memcpy (GCC bug 105651).
                                           -Wno-restrict
                                           # …and, inlining Eigen's GEMM kernels for matrices
                                           # of fixed capacity, a loop it thinks may overflow.
                                           -Wno-aggressive-loop-optimizations)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
    # 32-bit ARM: GCC notes that passing std::span changed ABI in GCC 7.1 (everything here is built
    # by one compiler), and at -O3 takes the unused tail of Eigen's fixed-capacity matrices for
    # uninitialized data (a false positive). The native builds keep both checks.
    target_compile_options(${target} PRIVATE -Wno-psabi -Wno-maybe-uninitialized)
  endif()
  if(RGBT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
