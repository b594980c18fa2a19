find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Procedural shapes (sphere, cube, plane patch) and pose helpers shared by the tests.
add_library(artisan_test_fixtures STATIC fixtures/shapes.cpp fixtures/cli.cpp)
target_include_directories(artisan_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(artisan_test_fixtures PUBLIC artisan::artisan)

artisan_add_test(core_units_test      SOURCES core/units_test.cpp LIBS artisan::artisan)
artisan_add_test(core_median_test     SOURCES core/median_test.cpp LIBS artisan::artisan)
artisan_add_test(mesh_clean_triangle_soup_test SOURCES mesh/clean_triangle_soup_test.cpp LIBS artisan::artisan)
artisan_add_test(mesh_edge_length_stats_test SOURCES mesh/edge_length_stats_test.cpp LIBS artisan::artisan)
artisan_add_test(mesh_compute_vertex_normals_test SOURCES mesh/compute_vertex_normals_test.cpp LIBS artisan::artisan)
if(ARTISAN_WITH_CGAL)  # remeshing and the scanner's ray caster need CGAL
  artisan_add_test(mesh_remesh_isotropic_test SOURCES mesh/remesh_isotropic_test.cpp LIBS artisan::artisan artisan::import nlohmann_json::nlohmann_json)
endif()
artisan_add_test(spin_compute_spin_images_test SOURCES spin/compute_spin_images_test.cpp LIBS artisan::artisan TBB::tbb)
artisan_add_test(spin_refit_normals_test SOURCES spin/refit_normals_test.cpp LIBS artisan::artisan)
artisan_add_test(spin_model_stack_test SOURCES spin/model_stack_test.cpp LIBS artisan::artisan artisan_test_fixtures)
artisan_add_test(spin_pca_test SOURCES spin/spin_pca_test.cpp LIBS artisan::artisan)
artisan_add_test(match_library_index_test SOURCES match/library_index_test.cpp LIBS artisan::artisan artisan_test_fixtures)
artisan_add_test(import_import_mesh_test SOURCES import/import_mesh_test.cpp LIBS artisan::import nlohmann_json::nlohmann_json)
artisan_add_test(registration_pose_graph_test SOURCES registration/pose_graph_test.cpp LIBS artisan::artisan)
artisan_add_test(registration_volumetric_merge_test SOURCES registration/volumetric_merge_test.cpp LIBS artisan::artisan)
artisan_add_test(pose_fit_cylinder_test SOURCES pose/fit_cylinder_test.cpp LIBS artisan::artisan)
artisan_add_test(pose_cylinder_extent_test SOURCES pose/cylinder_extent_test.cpp LIBS artisan::artisan)
artisan_add_test(modeldb_model_database_test SOURCES modeldb/model_database_test.cpp LIBS artisan::modeldb)
artisan_add_test(modeldb_workspace_test SOURCES modeldb/workspace_test.cpp LIBS artisan::modeldb)

include(${CMAKE_CURRENT_SOURCE_DIR}/sensor/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sensor/simulate_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/scene/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/recognition/tests.cmake OPTIONAL)

if(ARTISAN_BUILD_TOOLS AND ARTISAN_WITH_CGAL)  # `artisan import` remeshes, `scan` ray-casts
  # End-to-end checks of the `artisan` command (exit codes, --json, atomicity under kill -9).
  artisan_add_test(tools_artisan_cli_test SOURCES tools/artisan_cli_test.cpp
                   LIBS nlohmann_json::nlohmann_json LABELS slow)
  set_property(TEST tools_artisan_cli_test APPEND PROPERTY ENVIRONMENT "ARTISAN_BIN=$<TARGET_FILE:artisan_cli>")
  artisan_add_test(tools_recognize_cli_test SOURCES tools/recognize_cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS slow ENV "ARTISAN_BIN=$<TARGET_FILE:artisan_cli>")
  # process and recognize read a Stanford range grid (../shared/data/bunny; skipped without it).
  # capture: one view of a simulated pump found from another side; a bunny scan in its neighbours.
  artisan_add_test(tools_capture_cli_test SOURCES tools/capture_cli_test.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS slow ENV "ARTISAN_BIN=$<TARGET_FILE:artisan_cli>")
  artisan_add_test(tools_scene_input_cli_test SOURCES tools/scene_input_cli_test.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS slow ENV "ARTISAN_BIN=$<TARGET_FILE:artisan_cli>")
endif()

if(ARTISAN_BUILD_TOOLS AND ARTISAN_WITH_CGAL)
  # artisan serve in a real headless browser (Playwright driving Debian's chromium; the Khronos
  # glTF validator checks the exported world model) and under 50 concurrent API clients. The
  # npm packages are pinned by tests/web/package-lock.json and installed into the build tree.
  find_program(NODE_EXECUTABLE node REQUIRED)
  find_program(CHROMIUM_EXECUTABLE chromium REQUIRED)
  set(_web_tests ${CMAKE_CURRENT_BINARY_DIR}/web)
  set(_web_scripts e2e.mjs fixture.mjs load.mjs)
  list(TRANSFORM _web_scripts PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/ OUTPUT_VARIABLE _web_script_paths)
  # The page's load-time benchmark runs beside them (scripts/run-serve-bench.sh; not a test).
  list(APPEND _web_script_paths ${PROJECT_SOURCE_DIR}/benchmarks/serve/page_load.mjs)
  add_custom_command(
    OUTPUT ${_web_tests}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_web_tests}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json ${_web_tests}
    COMMAND ${NPM_EXECUTABLE} ci --prefix ${_web_tests} --no-audit --no-fund --ignore-scripts --loglevel=error
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
    COMMENT "npm ci: playwright-core and gltf-validator for the browser tests")
  add_custom_target(artisan_web_tests ALL
    COMMAND ${CMAKE_COMMAND} -E copy ${_web_script_paths} ${_web_tests}
    DEPENDS ${_web_tests}/node_modules/.package-lock.json ${_web_script_paths})
  set(_web_env "ARTISAN_BIN=$<TARGET_FILE:artisan_cli>" "ARTISAN_SAMPLES=${PROJECT_SOURCE_DIR}/samples"
               "ARTISAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp" "CHROMIUM=${CHROMIUM_EXECUTABLE}")
  add_test(NAME serve_browser_e2e COMMAND ${NODE_EXECUTABLE} ${_web_tests}/e2e.mjs)
  add_test(NAME serve_concurrent_clients COMMAND ${NODE_EXECUTABLE} ${_web_tests}/load.mjs 10 50)
  set_tests_properties(serve_browser_e2e serve_concurrent_clients PROPERTIES
    ENVIRONMENT "${_web_env}" LABELS slow TIMEOUT 600)
  artisan_add_test(tools_world_cli_test SOURCES tools/world_cli_test.cpp
                   LIBS nlohmann_json::nlohmann_json Eigen3::Eigen artisan::import LABELS slow
                   ENV "ARTISAN_BIN=$<TARGET_FILE:artisan_cli>")
endif()

# Layering rule of ../shared/STYLE.md: every #include "artisan/..." edge must be in the table.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)

# find_package(artisan) from an installed tree builds and runs a consumer.
add_test(NAME package_export COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh
         ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/package)
set_tests_properties(package_export PROPERTIES LABELS slow)
