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
                           artisan/cmd_index.cpp artisan/library_index_store.cpp)
set_target_properties(artisan_cli PROPERTIES OUTPUT_NAME artisan)
target_link_libraries(artisan_cli PRIVATE artisan_tools_common artisan::import artisan::modeldb
                      nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
artisan_warnings(artisan_cli)
install(TARGETS artisan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
