# OpenCV for a board's core build. Debian's per-module -dev packages (all that a multiarch build
# machine can hold beside its own OpenCV) carry the libraries and headers but not
# OpenCVConfig.cmake, so without that file the modules become imported targets by hand.
function(rgbt_find_opencv_modules)
  find_package(OpenCV 4 QUIET COMPONENTS ${ARGN})
  if(OpenCV_FOUND)
    return()
  endif()
  find_path(RGBT_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  find_path(RGBT_OPENCV_CONFIG_INCLUDE opencv2/cvconfig.h
            PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE}/opencv4 opencv4 REQUIRED)
  foreach(module ${ARGN})
    find_library(RGBT_OPENCV_${module} opencv_${module} REQUIRED)
    add_library(opencv_${module} SHARED IMPORTED GLOBAL)
    set_target_properties(opencv_${module} PROPERTIES
      IMPORTED_LOCATION ${RGBT_OPENCV_${module}}
      INTERFACE_INCLUDE_DIRECTORIES "${RGBT_OPENCV_INCLUDE};${RGBT_OPENCV_CONFIG_INCLUDE}")
  endforeach()
  message(STATUS "OpenCV modules without OpenCVConfig.cmake: ${ARGN}")
endfunction()
