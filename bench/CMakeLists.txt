# One executable per kernel: bench/bench_<kernel>.cpp -> loco_bench_<kernel>.
file(GLOB _loco_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
list(SORT _loco_bench_sources)
foreach(_src IN LISTS _loco_bench_sources)
  get_filename_component(_stem "${_src}" NAME_WE)
  string(REGEX REPLACE "^bench_" "" _name "${_stem}")
  add_executable(loco_bench_${_name} "${_src}")
  target_link_libraries(loco_bench_${_name} PRIVATE loco::loco loco_warnings benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(loco_bench_${_name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()

