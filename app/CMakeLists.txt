# app/: everything above the science and the devices, one folder a component.
#   vision  OM frame sources, particle detectors, overlay, synthetic OM (OpenCV)
#   edge    files and pictures at the boundary: images, PNGs, plots, meshes
#           (assimp), vendor files through the Gwyddion subprocess, assets
#   tasks   task-based pushing, thesis Sec. 7.5.2: rig, T1-T3, planner,
#           calibrations, assembly session, workbench, pictures
#   cli     the subcommands without GL, OpenCV or GLFW (the front's)
#   taskserve  the task rig across the link: task-serve, assemble's remote world
#   pictures  the commands that draw or see: snapshot, demo, assemble
#   training  the course: exercises, operator models, scores, records
#           (SQLite), and its command `train`
#   bench   the benchmarks;  gui  the desktop app
# main.cpp is the one `telenano` front that dispatches to them; it is built
# into three executables (telenano_executable below).
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
# Pictures and 16-bit height images: libpng and libtiff, not OpenCV's codec
# stack (GDAL, DICOM, HEIF ...: ~110 libraries at every start; issue 12).
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(assimp REQUIRED)

telenano_component(vision DIRS app/vision USES core)
target_include_directories(telenano_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(telenano_vision PRIVATE opencv_core opencv_imgproc opencv_videoio)
# Its multiply-add loops are vectorised at -O3 (GCC's -O2 cost model leaves them scalar).
set_source_files_properties(vision/blur_bin.cpp PROPERTIES COMPILE_OPTIONS -O3)

# No OpenCV: the plots are drawn by its own canvas and bitmap font (issue 12).
telenano_component(edge DIRS app/edge USES core io nanonis)
target_link_libraries(telenano_edge PRIVATE PNG::PNG TIFF::TIFF assimp::assimp)
target_compile_definitions(telenano_edge PRIVATE
  TELENANO_ASSETS_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/assets"
  TELENANO_SHADERS_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/shaders")

telenano_component(tasks DIRS app/tasks USES physics haptics vision edge)

telenano_component(cli DIRS app/cli USES core io physics haptics edge link nanonis rigsim calibration)
target_compile_definitions(telenano_cli PRIVATE TELENANO_VERSION="${PROJECT_VERSION}")

# The task rig across the link: task-serve's served rig and assemble's remote world.
telenano_component(taskserve DIRS app/taskserve USES cli tasks vision link)

telenano_component(pictures DIRS app/pictures USES cli render vision tasks edge taskserve)

# The training course (issue 15): exercises, operator models, scores, trainee
# records in SQLite (Debian's libsqlite3-dev), and `telenano train`. No GL, but
# the push exercises use the task rig (tasks, OpenCV): it lives in telenano-render.
find_package(SQLite3 REQUIRED)
telenano_component(training DIRS app/training USES cli physics haptics tasks edge)
target_link_libraries(telenano_training PRIVATE SQLite::SQLite3)

telenano_component(bench DIRS app/bench USES cli pictures render vision tasks)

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

telenano_component(gui DIRS app/gui USES cli render vision tasks haptics edge training EXCLUDE ${_imgui_backends})
target_include_directories(telenano_gui SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(telenano_gui PUBLIC telenano_imgui_backends PkgConfig::IMGUI glfw)

# The executables (docs/architecture.md, "Start-up"): one main.cpp, built
# three times. A command lives in the executable of the heaviest component
# it needs: gui (GLFW, ImGui) in telenano-gui; render, vision or tasks
# (OSMesa/LLVM, OpenCV) in telenano-render; everything else in the front,
# build/bin/telenano, which execs the sibling for the others. The front may
# not link a component that uses render, vision, tasks or gui (checked here
# over the USES closure) and loads none of their libraries (ctest
# architecture.front_libraries, on its ldd).
#   telenano_executable(NAME HOME front|render|gui LINKS component... [FORBIDS component...])
function(telenano_executable name)
  cmake_parse_arguments(E "" "HOME" "LINKS;FORBIDS" ${ARGN})
  set(_closure)
  set(_todo ${E_LINKS})
  while(_todo)
    list(POP_FRONT _todo _c)
    if(NOT _c IN_LIST _closure)
      list(APPEND _closure ${_c})
      get_property(_uses GLOBAL PROPERTY TELENANO_COMPONENT_${_c}_USES)
      list(APPEND _todo ${_uses})
    endif()
  endwhile()
  foreach(_forbidden ${E_FORBIDS})
    if(_forbidden IN_LIST _closure)
      message(FATAL_ERROR "telenano: the executable ${name} may not link component ${_forbidden} "
                          "(through ${E_LINKS}); put the command in telenano-render or telenano-gui "
                          "(app/CMakeLists.txt, docs/architecture.md)")
    endif()
  endforeach()
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  string(TOUPPER ${E_HOME} _home)
  target_compile_definitions(${name} PRIVATE TELENANO_IN_${_home}=1)
  list(TRANSFORM E_LINKS PREPEND telenano_)
  target_link_libraries(${name} PRIVATE ${E_LINKS} telenano_warnings)
endfunction()

telenano_executable(telenano-render HOME render LINKS pictures training bench FORBIDS gui)
telenano_executable(telenano-gui HOME gui LINKS gui training)
telenano_executable(telenano HOME front LINKS cli FORBIDS render vision tasks taskserve pictures training bench gui)
# Building (or testing) the front builds the siblings it starts.
add_dependencies(telenano telenano-render telenano-gui)
