# Cross-building for the rig's 64-bit ARM boards (docs/boards.md).
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(rgbt_triplet aarch64-linux-gnu)
set(rgbt_qemu aarch64)
set(rgbt_deb_arch arm64)  # the .deb's Architecture (cmake/packaging.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
