# What `cmake --install` puts under a prefix and what `cpack -G DEB` packages: the binary, the
# default configurations, the camera profiles, the systemd unit and the udev rules
# (scripts/package.sh builds the .deb).
include(GNUInstallDirs)

install(TARGETS rgbt-rig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Configured with CMAKE_INSTALL_SYSCONFDIR=/etc for a package; under the prefix otherwise.
install(FILES config/rig.yaml config/sim.yaml DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/rgbt-rig)
# The camera profiles are for copying from, not configurations in use: under share/, not /etc.
install(DIRECTORY config/cameras DESTINATION ${CMAKE_INSTALL_DATADIR}/rgbt-rig
        FILES_MATCHING PATTERN "*.yaml")
install(FILES config/rgbt-rig.service DESTINATION lib/systemd/system)
install(FILES config/60-rgbt-rig.rules DESTINATION lib/udev/rules.d)
install(FILES README.md docs/calibration.md docs/rig.md docs/sessions.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rgbt-rig)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "rgbt-rig maintainers <rgbt-rig@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "RGB-thermal tracking rig: V4L2 cameras, SGT tracker, GPIO turntable")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # rgbt-rig_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # the library packages from what the binary links
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
# The package's configuration files survive an upgrade when edited.
file(WRITE ${CMAKE_BINARY_DIR}/debian/conffiles "/etc/rgbt-rig/rig.yaml\n/etc/rgbt-rig/sim.yaml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/debian/conffiles ${PROJECT_SOURCE_DIR}/packaging/debian/postinst
    ${PROJECT_SOURCE_DIR}/packaging/debian/prerm ${PROJECT_SOURCE_DIR}/packaging/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# A board build packages for the board (rgbt_deb_arch comes from toolchains/). dpkg-shlibdeps then
# runs as for that architecture (its objdump, its multiarch folders), set at cpack time, and reads
# the sysroot's libraries, whose symbols and shlibs files scripts/board-sysroot.sh gathers in
# SYSROOT/DEBIAN, where dpkg-shlibdeps looks for those of libraries outside its dpkg database.
if(CMAKE_CROSSCOMPILING)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${rgbt_deb_arch})
  file(WRITE ${CMAKE_BINARY_DIR}/debian/cpack-board.cmake
       "set(ENV{DEB_HOST_ARCH} ${rgbt_deb_arch})\n")
  set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_BINARY_DIR}/debian/cpack-board.cmake)
  if(RGBT_SYSROOT)
    set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
        ${RGBT_SYSROOT}/lib/${CMAKE_LIBRARY_ARCHITECTURE}
        ${RGBT_SYSROOT}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})
  endif()
endif()
include(CPack)
