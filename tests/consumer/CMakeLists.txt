# A stand-alone project that uses an installed loco through find_package (run by .ci/run from a copy outside the tree).
cmake_minimum_required(VERSION 3.21)
project(loco_consumer LANGUAGES CXX)
find_package(loco 0.1 REQUIRED)
add_executable(loco_consumer main.cpp controller_only.cpp)
target_link_libraries(loco_consumer PRIVATE loco::loco)
