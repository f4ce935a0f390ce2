# libFuzzer targets (clang only), built when LOCO_BUILD_FUZZERS is ON:
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DLOCO_BUILD_FUZZERS=ON
#   cmake --build build/fuzz --target loco_fuzz_bvh loco_fuzz_library
# .ci/steps/fuzz.sh builds both with -fsanitize=fuzzer,address,undefined and runs each for a bounded time: the BVH
# reader seeded with tests/data/bad_bvh, the library reader with small libraries `loco build --synthetic` writes
# (and truncated / corrupted copies of them).
option(LOCO_BUILD_FUZZERS "Build loco's libFuzzer targets (needs clang)" OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "loco: LOCO_BUILD_FUZZERS needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()
foreach(_fuzz bvh library)
  add_executable(loco_fuzz_${_fuzz} fuzz_${_fuzz}.cpp)
  target_link_libraries(loco_fuzz_${_fuzz} PRIVATE loco::loco loco_warnings)
  target_compile_options(loco_fuzz_${_fuzz} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
  target_link_options(loco_fuzz_${_fuzz} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
