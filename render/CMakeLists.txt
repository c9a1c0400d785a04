# render: the Nano Visulator (3-D view), the 2-D view, the OM panel, text and
# overlays, drawn with OpenGL 3.3 core into framebuffer objects; the offscreen
# contexts (OSMesa, EGL surfaceless) behind one interface. Uses core (HeightMap,
# the scene, image and mesh data) and GL only: it computes no physics. The GL
# loader is glad, generated at build time from Debian's python3-glad (offline
# thanks to --reproducible).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_program(GLAD_EXECUTABLE glad REQUIRED)

set(TELENANO_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${TELENANO_GLAD_DIR}/src/gl.c ${TELENANO_GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --quiet --reproducible --api gl:core=3.3 --extensions=GL_KHR_debug
          --out-path ${TELENANO_GLAD_DIR} c
  COMMENT "Generating the glad GL 3.3 core loader"
  VERBATIM)
add_library(telenano_glad STATIC ${TELENANO_GLAD_DIR}/src/gl.c)
target_include_directories(telenano_glad SYSTEM PUBLIC ${TELENANO_GLAD_DIR}/include)
set_target_properties(telenano_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(NOT EGL_FOUND)
  set(_egl_excluded render/egl_context.cpp)
endif()
telenano_component(render DIRS render USES core EXCLUDE ${_egl_excluded})
target_link_libraries(telenano_render PUBLIC telenano_glad PRIVATE PkgConfig::OSMESA PkgConfig::STB)
if(EGL_FOUND)
  target_link_libraries(telenano_render PRIVATE PkgConfig::EGL)
  target_compile_definitions(telenano_render PRIVATE TELENANO_HAVE_EGL=1)
endif()
