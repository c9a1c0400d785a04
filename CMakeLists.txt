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

# Link hygiene: an executable records only the shared libraries it calls
# (Debian's linker keeps every -l otherwise), so a command loads what it uses.
add_link_options(LINKER:--as-needed)

# Components (docs/architecture.md). Each is one static library built from the
# .cpp files of its folders and may include and link only the components it
# USES (and what those use in turn): that list is the dependency rule, and the
# include check below holds every source file to it.
#   telenano_component(NAME DIRS folder... [USES component...] [EXCLUDE file...])
function(telenano_component name)
  cmake_parse_arguments(C "" "" "DIRS;USES;EXCLUDE" ${ARGN})
  set(_sources)
  foreach(dir ${C_DIRS})
    file(GLOB _found CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND _sources ${_found})
  endforeach()
  foreach(excluded ${C_EXCLUDE})
    list(REMOVE_ITEM _sources ${CMAKE_SOURCE_DIR}/${excluded})
  endforeach()
  add_library(telenano_${name} STATIC ${_sources})
  target_include_directories(telenano_${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(telenano_${name} PRIVATE telenano_warnings)
  foreach(used ${C_USES})
    target_link_libraries(telenano_${name} PUBLIC telenano_${used})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY TELENANO_COMPONENTS ${name})
  set_property(GLOBAL PROPERTY TELENANO_COMPONENT_${name}_DIRS "${C_DIRS}")
  set_property(GLOBAL PROPERTY TELENANO_COMPONENT_${name}_USES "${C_USES}")
endfunction()

add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(haptics)
add_subdirectory(app)

# The dependency rule as data (one line per component: name, folders, uses),
# checked against every #include now and again by ctest (tests/architecture).
set(TELENANO_RULES_FILE ${CMAKE_BINARY_DIR}/components.txt)
get_property(_components GLOBAL PROPERTY TELENANO_COMPONENTS)
set(_rules "")
foreach(c ${_components})
  get_property(_dirs GLOBAL PROPERTY TELENANO_COMPONENT_${c}_DIRS)
  get_property(_uses GLOBAL PROPERTY TELENANO_COMPONENT_${c}_USES)
  string(REPLACE ";" "," _dirs "${_dirs}")
  string(REPLACE ";" "," _uses "${_uses}")
  string(APPEND _rules "${c}|${_dirs}|${_uses}\n")
endforeach()
file(WRITE ${TELENANO_RULES_FILE} "${_rules}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -DRULES=${TELENANO_RULES_FILE} -DROOT=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_SOURCE_DIR}/tests/architecture/check_includes.cmake
  RESULT_VARIABLE _rule_check)
if(NOT _rule_check EQUAL 0)
  message(FATAL_ERROR "telenano: an #include crosses the dependency rule (above; docs/architecture.md)")
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
# libFuzzer targets for the file readers (make fuzz).
if(TELENANO_FUZZ)
  add_subdirectory(tests/fuzz ${CMAKE_BINARY_DIR}/fuzz)
endif()
