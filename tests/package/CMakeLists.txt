# A downstream project: find_package(artisan) and link artisan::artisan.
cmake_minimum_required(VERSION 3.21)
project(artisan_consumer LANGUAGES CXX)
find_package(artisan 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE artisan::artisan artisan::modeldb artisan::import)
