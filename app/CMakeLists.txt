# app: the `telenano` command line and (later) the desktop app. It wires the
# modules; OpenCV and assimp are used here, at the edge, and nowhere below.
file(GLOB TELENANO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TELENANO_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(telenano_app STATIC ${TELENANO_APP_SOURCES})
target_link_libraries(telenano_app PUBLIC telenano_physics telenano_io PRIVATE telenano_warnings)
# OpenCV: 16-bit PNG/TIFF height maps (app/image_io), later the camera.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
target_include_directories(telenano_app SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(telenano_app PRIVATE ${OpenCV_LIBS})
# assimp: tip and cantilever meshes for the 3-D view (app/mesh_loader).
find_package(assimp REQUIRED)
target_link_libraries(telenano_app PRIVATE assimp::assimp)
target_compile_definitions(telenano_app PRIVATE TELENANO_VERSION="${PROJECT_VERSION}"
  TELENANO_ASSETS_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/assets"
  TELENANO_SHADERS_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/shaders")
foreach(optional_module telenano_haptics telenano_render)
  if(TARGET ${optional_module})
    target_link_libraries(telenano_app PUBLIC ${optional_module})
  endif()
endforeach()

# The desktop app (app/gui): GLFW + Dear ImGui 1.86 over the render module.
# Debian's ImGui backends are compiled from the source it ships, the OpenGL 3
# one against glad (BUILD-NOTES.md); they keep their own warning habits.
if(TARGET telenano_render)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  find_package(glfw3 3.3 REQUIRED)
  set(_imgui_backends ${CMAKE_CURRENT_SOURCE_DIR}/gui/imgui_backend_opengl3.cpp
                      ${CMAKE_CURRENT_SOURCE_DIR}/gui/imgui_backend_glfw.cpp)
  add_library(telenano_imgui_backends STATIC ${_imgui_backends})
  target_include_directories(telenano_imgui_backends SYSTEM PRIVATE /usr/include/imgui/backends)
  target_link_libraries(telenano_imgui_backends PUBLIC PkgConfig::IMGUI glfw telenano_glad)
  file(GLOB TELENANO_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)
  list(REMOVE_ITEM TELENANO_GUI_SOURCES ${_imgui_backends})
  target_sources(telenano_app PRIVATE ${TELENANO_GUI_SOURCES})
  target_include_directories(telenano_app SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
  target_link_libraries(telenano_app PUBLIC telenano_imgui_backends PkgConfig::IMGUI glfw)
  target_compile_definitions(telenano_app PUBLIC TELENANO_HAVE_GUI=1)
endif()

add_executable(telenano main.cpp)
target_link_libraries(telenano PRIVATE telenano_app telenano_warnings)
