# haptics: master devices, position/force scaling, teleoperation controllers,
# safety, and the fixed-rate loop thread. Depends on telenano_physics only
# (plus the C library's threads and, when installed, comedilib for the rig).
file(GLOB TELENANO_HAPTICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The Comedi backend (the real master through A/D and D/A) is compiled only
# when libcomedi-dev is present; otherwise a stub says it is not built.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COMEDI QUIET IMPORTED_TARGET comedilib)
endif()
if(COMEDI_FOUND)
  list(REMOVE_ITEM TELENANO_HAPTICS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/comedi_stub.cpp)
else()
  list(REMOVE_ITEM TELENANO_HAPTICS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/comedi_device.cpp)
endif()

find_package(Threads REQUIRED)
add_library(telenano_haptics STATIC ${TELENANO_HAPTICS_SOURCES})
target_link_libraries(telenano_haptics PUBLIC telenano_physics Threads::Threads PRIVATE telenano_warnings)
if(COMEDI_FOUND)
  target_link_libraries(telenano_haptics PRIVATE PkgConfig::COMEDI)
  target_compile_definitions(telenano_haptics PUBLIC TELENANO_HAVE_COMEDI=1)
  message(STATUS "telenano: Comedi backend for the master device: on (comedilib ${COMEDI_VERSION})")
else()
  message(STATUS "telenano: Comedi backend for the master device: off (libcomedi-dev not found)")
endif()
