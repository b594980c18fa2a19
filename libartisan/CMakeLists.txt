# libartisan: core library (target artisan::artisan). Knows no SQLite and no assimp.
add_library(artisan
  src/core/units.cpp
  src/mesh/mesh.cpp
  src/mesh/clean_triangle_soup.cpp
  src/mesh/edge_length_stats.cpp
  src/mesh/compute_vertex_normals.cpp
  src/mesh/plane_fit.cpp
  src/mesh/mesh_io.cpp
  src/mesh/vertex_adjacency.cpp
  src/mesh/sample_surface.cpp
  src/mesh/thinnest_spread.cpp
  src/search/kd_tree.cpp
  src/search/kd_forest.cpp
  src/mesh/remesh_isotropic.cpp
  src/spin/spin_image_params.cpp
  src/spin/compute_spin_images.cpp
  src/spin/refit_normals.cpp
  src/spin/model_stack.cpp
  src/spin/spin_pca.cpp
)
if(ARTISAN_WITH_CGAL)
  # The only translation unit that includes CGAL.
  find_package(CGAL REQUIRED)
  target_sources(artisan PRIVATE src/mesh/remesh_isotropic_cgal.cpp)
  # CGAL's usage requirements (-frounding-math, its definitions) go on the CGAL translation unit
  # alone: linking CGAL::CGAL would put them on every source of the library, and -frounding-math
  # stopped the spin-image loop from vectorising. Only GMP and MPFR are needed at link time.
  target_link_libraries(artisan PRIVATE gmp mpfr)
  set_source_files_properties(src/mesh/remesh_isotropic_cgal.cpp PROPERTIES
    COMPILE_OPTIONS "$<TARGET_PROPERTY:CGAL::CGAL,INTERFACE_COMPILE_OPTIONS>"
    COMPILE_DEFINITIONS "$<TARGET_PROPERTY:CGAL::CGAL,INTERFACE_COMPILE_DEFINITIONS>")
  target_compile_definitions(artisan PUBLIC ARTISAN_WITH_CGAL=1)
else()
  target_sources(artisan PRIVATE src/mesh/remesh_isotropic_none.cpp)
endif()
# Module source lists kept in their own files (sensor: range images and readers; simulate: the
# simulated scanner; scene: scene processing).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/sensor.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/simulate.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/scene.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/recognition.cmake OPTIONAL)
add_library(artisan::artisan ALIAS artisan)
target_compile_features(artisan PUBLIC cxx_std_20)
set_target_properties(artisan PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME artisan)
target_include_directories(artisan PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(artisan PUBLIC Eigen3::Eigen OpenMeshCore PRIVATE TBB::tbb fmt::fmt ${LZ4_LIBRARY})
target_compile_definitions(artisan PUBLIC _USE_MATH_DEFINES)
# The spin-image inner loop needs sqrt without errno to vectorise; nothing here reads errno.
set_source_files_properties(src/spin/compute_spin_images.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
artisan_warnings(artisan)
install(TARGETS artisan EXPORT artisanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
