# Tests mirror the modules: every tests/<module>/*.cpp goes into one GoogleTest
# program test_<module>, discovered by ctest. Test sources find the project and
# the shared reference folder through compile definitions.
find_package(GTest REQUIRED)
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

telenano_test_dir(physics telenano_physics)
telenano_test_dir(io telenano_io)
if(TARGET telenano_haptics)
  telenano_test_dir(haptics telenano_haptics)
endif()
if(TARGET telenano_render)
  telenano_test_dir(render telenano_render telenano_app)
endif()
telenano_test_dir(app telenano_app)
