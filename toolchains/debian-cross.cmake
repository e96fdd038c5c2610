# What both board toolchains share: Debian's cross compiler for `rgbt_triplet`, libraries and
# pkg-config from Debian multiarch (/usr/lib/TRIPLET, the :arm64 or :armhf -dev packages) or from
# a sysroot (RGBT_SYSROOT, e.g. made by scripts/board-sysroot.sh), and qemu-user to run what is
# built.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${rgbt_triplet}-gcc)
set(CMAKE_CXX_COMPILER ${rgbt_triplet}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${rgbt_triplet})

set(RGBT_SYSROOT "$ENV{RGBT_SYSROOT}" CACHE PATH "The board's root file system; empty: multiarch")
# try_compile's projects read this file again and need the same sysroot.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES RGBT_SYSROOT)
if(RGBT_SYSROOT)
  set(CMAKE_SYSROOT ${RGBT_SYSROOT})
  set(ENV{PKG_CONFIG_SYSROOT_DIR} ${RGBT_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH ${RGBT_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)  # the build machine's headers are not the board's
  # The board libraries' own dependencies (OpenCV's hundred or so) are looked up in the sysroot
  # when linking, not in the build machine's multiarch folders.
  set(rgbt_rpath_link
      "-Wl,-rpath-link,${RGBT_SYSROOT}/lib/${rgbt_triplet}:${RGBT_SYSROOT}/usr/lib/${rgbt_triplet}")
  set(CMAKE_EXE_LINKER_FLAGS_INIT ${rgbt_rpath_link})
  set(CMAKE_SHARED_LINKER_FLAGS_INIT ${rgbt_rpath_link})
else()
  set(CMAKE_FIND_ROOT_PATH /usr)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)    # multiarch shares /usr/include
endif()
# The board's .pc files only, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR}
    "${RGBT_SYSROOT}/usr/lib/${rgbt_triplet}/pkgconfig:${RGBT_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)  # build tools run here
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Tests and test discovery run under emulation. With multiarch the board's loader and libraries
# are where qemu looks already; with a sysroot, qemu is told where it is.
if(RGBT_SYSROOT)
  set(CMAKE_CROSSCOMPILING_EMULATOR qemu-${rgbt_qemu}-static -L ${RGBT_SYSROOT})
else()
  set(CMAKE_CROSSCOMPILING_EMULATOR qemu-${rgbt_qemu}-static)
endif()
