# io: height-map file formats. Depends on physics (HeightMap) only; image
# formats (PNG/TIFF via OpenCV) and the Gwyddion subprocess live in app/.
file(GLOB TELENANO_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(telenano_io STATIC ${TELENANO_IO_SOURCES})
target_link_libraries(telenano_io PUBLIC telenano_physics PRIVATE telenano_warnings)
