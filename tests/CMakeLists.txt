# Tests mirror the modules: every tests/<module>/*.cpp goes into one GoogleTest
# program test_<module>, discovered by ctest. Test sources find the project and
# the shared reference folder through compile definitions.
find_package(GTest REQUIRED)
find_package(SQLite3 REQUIRED)  # test_training opens databases as another application would
include(GoogleTest)

function(telenano_test_dir module)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT _sources)
    return()
  endif()
  add_executable(test_${module} ${_sources})
  target_link_libraries(test_${module} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main telenano_warnings)
  target_include_directories(test_${module} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    TELENANO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TELENANO_SHARED_DIR="${TELENANO_SHARED_DIR}"
    TELENANO_BINARY="$<TARGET_FILE:telenano>")
  gtest_discover_tests(test_${module} DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

telenano_test_dir(core telenano_core)
telenano_test_dir(io telenano_io)
telenano_test_dir(physics telenano_physics)
telenano_test_dir(render telenano_render telenano_vision telenano_edge)
telenano_test_dir(haptics telenano_haptics)
telenano_test_dir(link telenano_link)
telenano_test_dir(vision telenano_vision)
telenano_test_dir(edge telenano_edge telenano_render)
telenano_test_dir(tasks telenano_tasks)
telenano_test_dir(cli telenano_cli)
telenano_test_dir(training telenano_training SQLite::SQLite3)
telenano_test_dir(gui telenano_gui)

# The dependency rule (tests/architecture): the tree as it is now, and a
# fixture whose one include crosses the rule, which the check must refuse.
add_test(NAME architecture.includes_follow_the_rule
  COMMAND ${CMAKE_COMMAND} -DRULES=${TELENANO_RULES_FILE} -DROOT=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_SOURCE_DIR}/tests/architecture/check_includes.cmake)
add_test(NAME architecture.forbidden_include_fails
  COMMAND ${CMAKE_COMMAND} -DRULES=${CMAKE_SOURCE_DIR}/tests/architecture/fixture/components.txt
          -DROOT=${CMAKE_SOURCE_DIR}/tests/architecture/fixture
          -P ${CMAKE_SOURCE_DIR}/tests/architecture/check_includes.cmake)
# Start-up: the front loads none of the heavy libraries (docs/architecture.md).
add_test(NAME architecture.front_libraries
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:telenano> -P ${CMAKE_SOURCE_DIR}/tests/architecture/check_front_libraries.cmake)
set_tests_properties(architecture.forbidden_include_fails PROPERTIES
  PASS_REGULAR_EXPRESSION "physics/model.hpp: includes \"render/draw.hpp\" of component render")
