# physics/: the Nano Simulator's science, and below it the shared basics.
#   core     error, JSON, seeded random numbers, HeightMap and its operations,
#            the plain data types that cross components (scene, image, mesh),
#            SI formatting, safe file access (capped reads of regular files,
#            atomic writes, clean-up on signals), UTF-8. Standard library,
#            POSIX and Eigen only.
#   io       the native height-map file formats (.gwy .gsf text matrix CSV).
#   physics  the science, one folder per subject; no GL, no OpenCV, no threads.
telenano_component(core DIRS physics/core)
target_link_libraries(telenano_core PUBLIC Eigen3::Eigen)

telenano_component(io DIRS physics/io USES core)

telenano_component(physics
  DIRS physics/params physics/forces physics/contact physics/numerics physics/probe
       physics/stage physics/imaging physics/pushing physics/tribology
  USES core)
