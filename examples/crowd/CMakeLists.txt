# 10 000 walkers sharing one library, stepped by loco::crowd, split over a small std::thread pool (frame_pool.hpp).
find_package(Threads REQUIRED)
add_executable(loco_crowd_example main.cpp)
target_link_libraries(loco_crowd_example PRIVATE loco::loco loco_warnings Threads::Threads)
