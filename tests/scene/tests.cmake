artisan_add_test(scene_grid_mesh_test SOURCES scene/grid_mesh_test.cpp LIBS artisan::artisan)
artisan_add_test(scene_processing_steps_test SOURCES scene/processing_steps_test.cpp LIBS artisan::artisan)
artisan_add_test(scene_choose_subsample_test SOURCES scene/choose_subsample_test.cpp LIBS artisan::artisan)
artisan_add_test(scene_estimate_range_noise_test SOURCES scene/estimate_range_noise_test.cpp LIBS artisan::artisan)
