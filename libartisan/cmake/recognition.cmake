# match, pose, recognition and registration: spin-image matching, grouping, pose, verification,
# the pose graph of registered views.
target_sources(artisan PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/match/spin_similarity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/match/correspondences.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/match/group_correspondences.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/match/ring_correspondences.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/match/library_index.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/rigid_transform.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/verify_pose.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/pose_error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/fit_cylinder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/cylinder_extent.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/free_space.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/hypothesize_poses.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/hypothesize_ring_poses.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/near_symmetries.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/surface_fit.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/screen_pose.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/flat_continuation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pose/scene_planes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/prepare_models.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/scene_context.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/scene_normals.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/select_points.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/match_points.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/hypothesize.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/verify_hypotheses.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/accept.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/duplicates.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/place_rivals.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/turns.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/polish.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/explain.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/registration/pose_graph.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/registration/line_of_sight.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/registration/volumetric_merge_vdb.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/recognition_result.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/recognize_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recognition/recognize.cpp)
# The similarity kernel is a reduction in eight explicit lanes; no errno from sqrt.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/match/spin_similarity.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# The volumetric merge's sparse grid and mesher; volumetric_merge_vdb.cpp is the only translation
# unit that includes OpenVDB. Debian installs its FindOpenVDB.cmake outside CMake's module path.
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
target_link_libraries(artisan PRIVATE OpenVDB::openvdb)
