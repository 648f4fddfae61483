# SPDX-License-Identifier: MIT
# airdock_opencv(<out_found> COMPONENTS core imgproc ...): defines the INTERFACE target
# airdock::opencv_<component> for each component found, and sets <out_found> TRUE when all are.
# Debian ships OpenCVConfig.cmake and opencv4.pc only in the libopencv-dev meta package (every
# module, contrib included); we install only the component -dev packages we use
# (libopencv-core-dev, -imgproc-, -calib3d-, -imgcodecs-, -videoio-), so the headers and
# libraries are found directly, with find_package(OpenCV) as the first choice where it exists.
include_guard(GLOBAL)

function(airdock_opencv out_found)
  cmake_parse_arguments(A "" "" "COMPONENTS" ${ARGN})
  find_package(OpenCV QUIET COMPONENTS ${A_COMPONENTS})
  find_path(AIRDOCK_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4)
  set(all TRUE)
  foreach(c IN LISTS A_COMPONENTS)
    if(TARGET airdock::opencv_${c})
      continue()
    endif()
    if(OpenCV_FOUND AND TARGET opencv_${c})
      add_library(airdock::opencv_${c} INTERFACE IMPORTED GLOBAL)
      target_include_directories(airdock::opencv_${c} SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
      target_link_libraries(airdock::opencv_${c} INTERFACE opencv_${c})
      continue()
    endif()
    find_library(AIRDOCK_OPENCV_LIB_${c} opencv_${c})
    if(AIRDOCK_OPENCV_INCLUDE AND AIRDOCK_OPENCV_LIB_${c})
      add_library(airdock::opencv_${c} INTERFACE IMPORTED GLOBAL)
      target_include_directories(airdock::opencv_${c} SYSTEM INTERFACE ${AIRDOCK_OPENCV_INCLUDE})
      target_link_libraries(airdock::opencv_${c} INTERFACE ${AIRDOCK_OPENCV_LIB_${c}})
    else()
      set(all FALSE)
    endif()
  endforeach()
  set(${out_found} ${all} PARENT_SCOPE)
endfunction()
