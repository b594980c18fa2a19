# scene: region of interest, grid mesh, incidence and small-patch removal, Taubin smoothing.
target_sources(artisan PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/scene_surface.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/grid_mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/remove_by_incidence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/remove_small_components.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/taubin_smooth.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/process_scene.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/estimate_range_noise.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/choose_subsample.cpp)
