# sensor module: sensor models, range images, scan readers and writers (PCD, PLY, .arimg).
# Included by libartisan/CMakeLists.txt.
find_path(LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf)
find_library(LZF_LIBRARY NAMES lzf)
if(NOT LZF_INCLUDE_DIR OR NOT LZF_LIBRARY)
  message(FATAL_ERROR "sensor: liblzf not found (header lzf.h, library liblzf), needed to read "
                      "and write PCD DATA binary_compressed; install Debian's liblzf-dev")
endif()
find_package(nlohmann_json 3 REQUIRED)
target_sources(artisan PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/sensor_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/range_image.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/median_of_frames.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/pcd_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/ply_scene_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/range_image_io.cpp)
# liblzf's header is only needed by the PCD translation unit.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/sensor/pcd_io.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${LZF_INCLUDE_DIR}")
# nlohmann_json is header-only and used only inside range_image_io.cpp: BUILD_INTERFACE keeps it out
# of the installed package's link interface. liblzf is linked by full path (static library).
target_link_libraries(artisan PRIVATE ${LZF_LIBRARY} $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
