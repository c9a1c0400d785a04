# physics: height maps, surface forces, contact mechanics, cantilever, stage,
# simulators, virtual samples. Depends on Eigen and the standard library only.
file(GLOB TELENANO_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(telenano_physics STATIC ${TELENANO_PHYSICS_SOURCES})
target_include_directories(telenano_physics PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(telenano_physics PUBLIC Eigen3::Eigen PRIVATE telenano_warnings)

# io: AFM file formats (gwy, gsf, text matrix, csv). No GUI, no GL, no OpenCV.
add_subdirectory(io)
