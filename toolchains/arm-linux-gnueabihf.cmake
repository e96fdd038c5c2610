# Cross-building for the rig's 32-bit ARM boards, hard-float (docs/boards.md).
set(CMAKE_SYSTEM_PROCESSOR arm)
set(rgbt_triplet arm-linux-gnueabihf)
set(rgbt_qemu arm)
set(rgbt_deb_arch armhf)  # the .deb's Architecture (cmake/packaging.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
