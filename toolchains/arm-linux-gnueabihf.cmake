# Cross-building for the rig's 32-bit ARM boards, hard-float (README: Building for the boards).
set(CMAKE_SYSTEM_PROCESSOR arm)
set(rgbt_triplet arm-linux-gnueabihf)
set(rgbt_qemu arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
