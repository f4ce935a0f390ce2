# A game loop that drives a character with loco's engine pose API (runtime/pose.hpp). Builds inside loco's tree, or
# stand-alone against an installed loco:
#   cmake -S examples/game_loop -B build/game_loop -DCMAKE_PREFIX_PATH=<loco install prefix>
cmake_minimum_required(VERSION 3.21)
project(loco_game_loop LANGUAGES CXX)
if(NOT TARGET loco::loco)
  find_package(loco REQUIRED)
endif()
add_executable(loco_game_loop main.cpp)
target_link_libraries(loco_game_loop PRIVATE loco::loco)
if(TARGET loco_warnings)
  target_link_libraries(loco_game_loop PRIVATE loco_warnings)
endif()
