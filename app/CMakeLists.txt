# app/: everything above the science and the devices, one folder a component.
#   vision  OM frame sources, particle detectors, overlay, synthetic OM (OpenCV)
#   edge    files and pictures at the boundary: images, PNGs, plots, meshes
#           (assimp), vendor files through the Gwyddion subprocess, assets
#   tasks   task-based pushing, thesis Sec. 7.5.2: rig, T1-T3, planner,
#           calibrations, assembly session, workbench, pictures
#   cli     the subcommands;  bench  the benchmarks;  gui  the desktop app
# main.cpp is the one `telenano` front that dispatches to them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(assimp REQUIRED)

telenano_component(vision DIRS app/vision USES core)
target_include_directories(telenano_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(telenano_vision PRIVATE opencv_core opencv_imgproc opencv_videoio)

telenano_component(edge DIRS app/edge USES core io)
target_include_directories(telenano_edge SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Images on libpng and libtiff themselves (no OpenCV codec stack: issue 12).
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
target_link_libraries(telenano_edge PRIVATE opencv_core opencv_imgproc PNG::PNG TIFF::TIFF assimp::assimp)
target_compile_definitions(telenano_edge PRIVATE
  TELENANO_ASSETS_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/assets"
  TELENANO_SHADERS_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/shaders")

telenano_component(tasks DIRS app/tasks USES physics haptics vision edge)

telenano_component(cli DIRS app/cli USES core io physics render haptics vision tasks edge)
target_compile_definitions(telenano_cli PRIVATE TELENANO_VERSION="${PROJECT_VERSION}")

telenano_component(bench DIRS app/bench USES cli)

# The desktop app (app/gui): GLFW + Dear ImGui 1.86 over the render module.
# Debian's ImGui backends are compiled from the source it ships, the OpenGL 3
# one against glad (BUILD-NOTES.md); they keep their own warning habits.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 3.3 REQUIRED)
set(_imgui_backends app/gui/imgui_backend_opengl3.cpp app/gui/imgui_backend_glfw.cpp)
list(TRANSFORM _imgui_backends PREPEND ${CMAKE_SOURCE_DIR}/ OUTPUT_VARIABLE _imgui_backend_paths)
add_library(telenano_imgui_backends STATIC ${_imgui_backend_paths})
target_include_directories(telenano_imgui_backends SYSTEM PRIVATE /usr/include/imgui/backends)
target_link_libraries(telenano_imgui_backends PUBLIC PkgConfig::IMGUI glfw telenano_glad)

telenano_component(gui DIRS app/gui USES cli EXCLUDE ${_imgui_backends})
target_include_directories(telenano_gui SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(telenano_gui PUBLIC telenano_imgui_backends PkgConfig::IMGUI glfw)

add_executable(telenano main.cpp)
target_link_libraries(telenano PRIVATE telenano_cli telenano_bench telenano_gui telenano_warnings)
