# Benchmarks (STYLE.md section 3, habit 10): built only with -DARTISAN_BUILD_BENCHMARKS=ON, never
# run by ctest. Fixed inputs: the samples of samples/models/models.json, one of them remeshed to
# ~50k vertices, and the Stanford bunny when it is present.
#
#   spin_images_bench  Google Benchmark: spin images/s and neighbour visits/s on 1 and 2 threads,
#                      seconds per sample model (import + remesh + normals + spin stack), and,
#                      with PCL, pcl::SpinImageEstimation on the same points on one core.
#   spin_vs_pcl        plain-text table of the same comparison, for the README.
#
# PCL is optional: with PCL 1.13 found the comparison is built in, otherwise both programs say
# that it is missing and time artisan alone.
find_package(benchmark REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# pcl_features pulls in pcl_2d, whose optional VTK dependency makes Debian's VTK 9.1 config fail
# (its VTK::mpi target needs MPI::MPI_C). Spin images need no VTK: skip looking for it, in this
# directory only.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 QUIET COMPONENTS common features search kdtree)

set(ARTISAN_BENCH_BUNNY_PLY "${PROJECT_SOURCE_DIR}/../shared/data/bunny/bun_zipper.ply"
    CACHE FILEPATH "Stanford bunny bun_zipper.ply for the PCL reference configuration")

add_library(artisan_bench_inputs STATIC bench_inputs.cpp spin_configs.cpp)
target_include_directories(artisan_bench_inputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(artisan_bench_inputs PUBLIC artisan::artisan artisan::import
                      PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(artisan_bench_inputs PRIVATE
  ARTISAN_BENCH_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples/models"
  ARTISAN_BENCH_BUNNY_PLY="${ARTISAN_BENCH_BUNNY_PLY}")
artisan_warnings(artisan_bench_inputs)

set(_bench_libs artisan_bench_inputs)
if(PCL_FOUND)
  message(STATUS "benchmarks: PCL ${PCL_VERSION} found, building the SpinImageEstimation comparison")
  # PCL's types stay in pcl_spin.cpp.
  add_library(artisan_bench_pcl STATIC pcl_spin.cpp)
  target_include_directories(artisan_bench_pcl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                             PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(artisan_bench_pcl PRIVATE ${PCL_DEFINITIONS}
                             PUBLIC ARTISAN_BENCH_WITH_PCL=1)
  target_link_libraries(artisan_bench_pcl PUBLIC artisan::artisan PRIVATE ${PCL_LIBRARIES})
  list(APPEND _bench_libs artisan_bench_pcl)
else()
  message(STATUS "benchmarks: PCL 1.13 not found, spin_images_bench and spin_vs_pcl time artisan only")
endif()

add_executable(spin_images_bench spin_images_bench.cpp)
target_link_libraries(spin_images_bench PRIVATE ${_bench_libs} benchmark::benchmark)
artisan_warnings(spin_images_bench)

add_executable(spin_vs_pcl spin_vs_pcl.cpp)
target_link_libraries(spin_vs_pcl PRIVATE ${_bench_libs})
artisan_warnings(spin_vs_pcl)

# Scene processing by step (plain program, prints a table).
add_executable(scene_processing_bench scene_processing_bench.cpp)
target_link_libraries(scene_processing_bench PRIVATE artisan::artisan artisan::import fmt::fmt)
target_compile_definitions(scene_processing_bench PRIVATE ARTISAN_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

# Recognition evaluation (issue 4): random cluttered scenes of a model set (the sample models by
# default), scanned by a scanner preset, processed and recognized; prints rates by occlusion, false
# positives, pose errors and timings next to the targets (scripts/run-recognition-eval.sh,
# scripts/run-heldout-eval.sh, docs/evaluation.md).
find_package(CLI11 REQUIRED)
add_executable(recognition_eval recognition_eval.cpp eval_library.cpp eval_shapes.cpp
               eval_scene.cpp eval_site.cpp eval_evaluator.cpp eval_report.cpp)
target_link_libraries(recognition_eval PRIVATE artisan::artisan artisan_bench_inputs CLI11::CLI11
                      nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
artisan_warnings(recognition_eval)

# A generated model library for the scaling benchmark (issue 22,
# scripts/run-library-scaling.sh): the samples and parametric variants, as PLY files.
add_executable(library_variants library_variants.cpp eval_library.cpp)
target_link_libraries(library_variants PRIVATE artisan::artisan artisan::import CLI11::CLI11
                      nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(library_variants PRIVATE ARTISAN_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
artisan_warnings(library_variants)
