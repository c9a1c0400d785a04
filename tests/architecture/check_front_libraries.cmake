# Start-up (docs/architecture.md): the front executable loads none of the
# heavy libraries: no GL (OSMesa and its LLVM, EGL), no GLFW or ImGui,
# no assimp, no OpenCV at all (the pictures and 16-bit images go through
# libpng/libtiff, app/edge/png_codec; the plots are drawn by app/edge/canvas),
# so none of what OpenCV brings (OpenBLAS, gfortran, TBB; its codecs' GDAL,
# DICOM, HEIF). Reads `ldd` of the binary (every library
# the loader maps, through all dependencies) and fails naming each offender.
#   cmake -DBINARY=build/bin/telenano -P check_front_libraries.cmake
cmake_minimum_required(VERSION 3.20)
if(NOT BINARY)
  message(FATAL_ERROR "usage: cmake -DBINARY=FILE -P check_front_libraries.cmake")
endif()
set(_forbidden "libOSMesa|libLLVM|libEGL|libglfw|libimgui|libassimp|libopencv|libopenblas|libgfortran|libtbb|libgdal|libgdcm|libheif|libavcodec|libgst")
execute_process(COMMAND ldd ${BINARY} OUTPUT_VARIABLE _ldd RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "ldd ${BINARY} failed (${_rc})")
endif()
string(REPLACE "\n" ";" _lines "${_ldd}")
list(LENGTH _lines _count)
set(_bad)
foreach(line ${_lines})
  if(line MATCHES "(${_forbidden})")
    string(STRIP "${line}" line)
    list(APPEND _bad "${line}")
  endif()
endforeach()
if(_bad)
  string(REPLACE ";" "\n  " _bad "${_bad}")
  message(FATAL_ERROR "${BINARY} loads libraries the front must not (move the command to telenano-render "
                      "or telenano-gui, app/CMakeLists.txt):\n  ${_bad}")
endif()
message(STATUS "${BINARY}: ${_count} shared libraries, none of the heavy ones")
