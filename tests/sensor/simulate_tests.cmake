# The simulated scanner (sensor/simulate_scan.h) and its ray caster.
artisan_add_test(sensor_simulate_scan_test SOURCES sensor/simulate_scan_test.cpp
                 LIBS artisan::artisan TBB::tbb)
