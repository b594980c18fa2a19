# artisan::import: CAD files -> Mesh via assimp (assimp is PRIVATE and only in src/).
find_package(assimp REQUIRED)
add_library(artisan_import src/import_mesh.cpp)
add_library(artisan::import ALIAS artisan_import)
set_target_properties(artisan_import PROPERTIES EXPORT_NAME import POSITION_INDEPENDENT_CODE ON)
target_include_directories(artisan_import PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(artisan_import PUBLIC artisan::artisan PRIVATE assimp::assimp fmt::fmt)
artisan_warnings(artisan_import)
install(TARGETS artisan_import EXPORT artisanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
