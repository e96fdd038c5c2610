# SGT, the rig's tracker: OpenCV's core and Eigen only, so it builds for the boards' core too.
add_library(rgbt_sgt
  graph_model.cpp
  kept_appearance.cpp
  modality_weights.cpp
  region_features.cpp
  scale_filter.cpp
  sgt_tracker.cpp
  structured_svm.cpp
)
target_include_directories(rgbt_sgt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_sgt PUBLIC opencv_core Eigen3::Eigen)
# Eigen's allocation guard: with it a test can forbid Eigen to allocate (asserts in Debug builds).
target_compile_definitions(rgbt_sgt PUBLIC EIGEN_RUNTIME_NO_MALLOC)
rgbt_target_defaults(rgbt_sgt)
# GCC fuses a * b + c into one rounding where the ISA has FMA (every aarch64, some x86-64), and
# then a board's boxes drift from the workstation's after a few dozen frames. Without fusion a
# session replayed here gives the rig's own boxes, bit for bit.
target_compile_options(rgbt_sgt PRIVATE -ffp-contract=off)
# Nothing here reads errno (set by sqrt, exp, pow and the like on a domain error), and a square
# root that may set it is a call the loops over a row's gradients cannot vectorise round. The
# results are the same IEEE ones.
target_compile_options(rgbt_sgt PRIVATE -fno-math-errno)
