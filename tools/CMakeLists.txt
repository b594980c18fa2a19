find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)

# Shared by all CLIs: exit codes, error handling, PNG canvas, poses in JSON.
add_library(artisan_tools_common STATIC common/cli.cpp common/png_canvas.cpp common/pose_json.cpp)
target_include_directories(artisan_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(artisan_tools_common PUBLIC artisan::artisan CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json PRIVATE PNG::PNG)
artisan_warnings(artisan_tools_common)

add_executable(artisan_cli artisan/main.cpp artisan/cmd_import.cpp artisan/cmd_db.cpp
                           artisan/cmd_spin.cpp artisan/build_model.cpp
                           artisan/cmd_scan.cpp artisan/cmd_process.cpp artisan/scene_input.cpp
                           artisan/cmd_recognize.cpp artisan/overlay.cpp
                           artisan/capture_model.cpp artisan/cmd_capture.cpp
                           artisan/register_views.cpp artisan/cmd_register.cpp
                           artisan/merge_scans.cpp artisan/cmd_merge.cpp artisan/cmd_compare.cpp
                           artisan/cmd_index.cpp artisan/library_index_store.cpp
                           artisan/workspace_scene.cpp artisan/record_run.cpp
                           artisan/edit_detection.cpp artisan/world_export.cpp
                           artisan/cmd_world.cpp artisan/scan_pictures.cpp)
set_target_properties(artisan_cli PROPERTIES OUTPUT_NAME artisan)
target_link_libraries(artisan_cli PRIVATE artisan_tools_common artisan::import artisan::modeldb
                      nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
artisan_warnings(artisan_cli)
install(TARGETS artisan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# artisan serve (tools/serve/): the HTTP server (Debian's cpp-httplib, found by pkg-config) and
# its page. The page's 3-D view uses three.js, vendored at build time from the npm registry at
# the version pinned in tools/serve/web/package-lock.json (artisan_web); nothing is fetched at
# run time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(artisan_serve STATIC serve/cmd_serve.cpp serve/serve_server.cpp serve/serve_context.cpp
            serve/api.cpp serve/routes_library.cpp serve/routes_scans.cpp
            serve/routes_recognition.cpp serve/routes_decisions.cpp serve/recognition_jobs.cpp)
target_include_directories(artisan_serve PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(artisan_serve PUBLIC artisan_tools_common artisan::modeldb
                      PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json fmt::fmt)
artisan_warnings(artisan_serve)
target_link_libraries(artisan_cli PRIVATE artisan_serve)

find_program(NPM_EXECUTABLE npm REQUIRED)
set(ARTISAN_WEB_DIR ${CMAKE_CURRENT_BINARY_DIR}/web)
set(_web_src ${CMAKE_CURRENT_SOURCE_DIR}/serve/web)
set(_web_npm ${CMAKE_CURRENT_BINARY_DIR}/web-npm)
add_custom_command(
  OUTPUT ${_web_npm}/node_modules/three/build/three.module.js
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_web_npm}
  COMMAND ${CMAKE_COMMAND} -E copy ${_web_src}/package.json ${_web_src}/package-lock.json ${_web_npm}
  COMMAND ${NPM_EXECUTABLE} ci --prefix ${_web_npm} --no-audit --no-fund --ignore-scripts --loglevel=error
  DEPENDS ${_web_src}/package.json ${_web_src}/package-lock.json
  COMMENT "npm ci: three.js for the artisan serve page")
set(_web_pages index.html app.js style.css)
set(_web_outputs ${ARTISAN_WEB_DIR}/vendor/three.module.js ${ARTISAN_WEB_DIR}/vendor/OrbitControls.js)
foreach(_p ${_web_pages})
  list(APPEND _web_outputs ${ARTISAN_WEB_DIR}/${_p})
endforeach()
list(TRANSFORM _web_pages PREPEND ${_web_src}/ OUTPUT_VARIABLE _web_page_paths)
add_custom_command(
  OUTPUT ${_web_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ARTISAN_WEB_DIR}/vendor
  COMMAND ${CMAKE_COMMAND} -E copy ${_web_page_paths} ${ARTISAN_WEB_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${_web_npm}/node_modules/three/build/three.module.min.js
          ${ARTISAN_WEB_DIR}/vendor/three.module.js
  COMMAND ${CMAKE_COMMAND} -E copy
          ${_web_npm}/node_modules/three/examples/jsm/controls/OrbitControls.js
          ${ARTISAN_WEB_DIR}/vendor/OrbitControls.js
  DEPENDS ${_web_npm}/node_modules/three/build/three.module.js ${_web_page_paths}
  COMMENT "the artisan serve page")
add_custom_target(artisan_web ALL DEPENDS ${_web_outputs})
add_dependencies(artisan_cli artisan_web)
install(DIRECTORY ${ARTISAN_WEB_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/artisan/web)
