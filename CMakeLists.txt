# telenano — top-level build. Each module is one library target; the
# dependency rule of DESIGN.md is expressed by target_link_libraries only.
cmake_minimum_required(VERSION 3.20)
project(telenano VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings: on for our own targets only (third-party backend sources compiled
# in-tree keep their own habits). Errors under CI=true.
set(_werror_default OFF)
if("$ENV{CI}" STREQUAL "true")
  set(_werror_default ON)
endif()
option(TELENANO_WERROR "Treat warnings as errors" ${_werror_default})
option(TELENANO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(TELENANO_BENCH "Build the Google Benchmark programs" ON)

add_library(telenano_warnings INTERFACE)
target_compile_options(telenano_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(TELENANO_WERROR)
  target_compile_options(telenano_warnings INTERFACE -Werror)
endif()

# Where the shared reference folder lives (samples, thesis): beside the repo.
set(TELENANO_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding the shared samples/ (tests skip when absent)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(physics)
foreach(module haptics render app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
# libFuzzer targets for the file readers (make fuzz).
if(TELENANO_FUZZ)
  add_subdirectory(tests/fuzz ${CMAKE_BINARY_DIR}/fuzz)
endif()
