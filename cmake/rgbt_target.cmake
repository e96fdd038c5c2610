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
  if(RGBT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
