find_package(doctest REQUIRED)

# doctest's main, compiled once.
add_library(loco_test_main OBJECT main.cpp)
target_link_libraries(loco_test_main PRIVATE doctest::doctest loco::loco)

# Every tests/<part>/test_<name>.cpp is its own CTest test "<part>.<name>" (label <part>), run in parallel by ctest.
# Executables: the files of one part are compiled together as ONE translation unit (a unity build: they
# instantiate the same templates, so this halves the CPU time of a full build; LOCO_TEST_UNITY_BATCHES below can
# split it) into loco_test_<part>, and each
# test runs that executable filtered to its own file (doctest --source-file); a filter that selects no test case
# fails the test, so a file can never be silently left out. A file that replaces the global operator new
# (allocation counting) gets an executable of its own, loco_test_<part>_<name>, as does every file when
# LOCO_TEST_UNITY_BUILD is OFF.
option(LOCO_TEST_UNITY_BUILD "Compile the tests of each part as one translation unit" ON)
# A build that compiles one part on N cores (e.g. .ci/steps/builds.sh: the runtime tests alone) splits each part's
# unity build into N translation units of consecutive files; a full build keeps one per part (less CPU in all).
set(LOCO_TEST_UNITY_BATCHES 1 CACHE STRING "Translation units per test part in the unity build")
if(NOT LOCO_TEST_UNITY_BATCHES MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "loco: LOCO_TEST_UNITY_BATCHES must be a positive integer, got '${LOCO_TEST_UNITY_BATCHES}'")
endif()
file(GLOB _loco_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
list(SORT _loco_test_sources)
# tests/tool/ runs the `loco` tool end to end: only when it is built (LOCO_BUILD_TOOLS).
if(NOT TARGET loco_tool)
  list(FILTER _loco_test_sources EXCLUDE REGEX "/tool/test_[^/]*\\.cpp$")
  message(STATUS "loco: the tool is not built (LOCO_BUILD_TOOLS=OFF): the tests in tests/tool are left out")
endif()
# Files named test_<name>_alloc.cpp only count allocations (the real-time path allocates nothing); a sanitizer
# build, whose allocator is the sanitizer's, can leave them out.
option(LOCO_TEST_ALLOCATION_COUNTS "Build the allocation-counting tests (tests/<part>/test_*_alloc.cpp)" ON)
if(NOT LOCO_TEST_ALLOCATION_COUNTS)
  list(FILTER _loco_test_sources EXCLUDE REGEX "/test_[^/]*_alloc\\.cpp$")
  message(STATUS "loco: LOCO_TEST_ALLOCATION_COUNTS=OFF: the allocation-counting tests are left out")
endif()
set(LOCO_TEST_TARGETS "" CACHE INTERNAL "")

# The library-building helpers (support/library_support.cpp: offline::build_library for float and double, the
# clip_library.hpp functions) are compiled in a translation unit of their own: the test files that build a library
# (through support/clip_library.hpp or support/quality_fixture.hpp, which declare those instantiations extern)
# then leave the builder uninstantiated. A full build compiles it once, into loco_test_support, linked into the
# executables of such files; a split build (LOCO_TEST_UNITY_BATCHES > 1, one part at a time) compiles it inside the
# part's own target, so that it compiles in parallel with the part's batches (a target waits for the libraries it
# links before compiling anything).
set(_loco_library_support "${CMAKE_CURRENT_SOURCE_DIR}/support/library_support.cpp")
if(LOCO_TEST_UNITY_BATCHES EQUAL 1)
  add_library(loco_test_support STATIC "${_loco_library_support}")
  target_link_libraries(loco_test_support PRIVATE loco::loco loco_warnings doctest::doctest)
  target_include_directories(loco_test_support PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(loco_test_support PRIVATE LOCO_ASSERT_MODE=2)
endif()
function(loco_use_library_support _target)
  if(TARGET loco_test_support)
    target_link_libraries(${_target} PRIVATE loco_test_support)
  else()
    target_sources(${_target} PRIVATE "${_loco_library_support}")
    set_source_files_properties("${_loco_library_support}" PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endfunction()

function(loco_add_test_executable _target)
  add_executable(${_target} ${ARGN} $<TARGET_OBJECTS:loco_test_main>)
  target_link_libraries(${_target} PRIVATE loco::loco loco_warnings doctest::doctest)
  target_include_directories(${_target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${_target} PRIVATE
    LOCO_ASSERT_MODE=2
    LOCO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    LOCO_MOCAP_DIR_DEFAULT="${LOCO_MOCAP_DIR}")
  if(TARGET loco_tool)
    # Tests that run the tool only need it at run time (`all` builds it before ctest runs): no build-order
    # dependency, so the test objects compile in parallel with the tool.
    target_compile_definitions(${_target} PRIVATE LOCO_TOOL_PATH="$<TARGET_FILE:loco_tool>")
  endif()
  set(LOCO_TEST_TARGETS "${LOCO_TEST_TARGETS};${_target}" CACHE INTERNAL "")
endfunction()

# A file named test_<name>_contracted.cpp is compiled with floating-point contraction forced on, in an executable of
# its own (flags on that target only): -O2 -ffp-contract=fast (g++ forms FMAs only when optimising), plus -mfma when
# the compiler takes it and this machine's CPU has FMA (then LOCO_TEST_EXPECT_FMA: the test checks that contraction
# really happened). It checks code that relies on separately rounded operations (the exact predicates).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-ffp-contract=fast LOCO_CXX_HAS_FP_CONTRACT_FAST)
check_cxx_compiler_flag(-mfma LOCO_CXX_HAS_MFMA)
set(LOCO_CPU_HAS_FMA OFF)
if(LOCO_CXX_HAS_MFMA AND NOT CMAKE_CROSSCOMPILING)
  try_run(_loco_fma_run _loco_fma_compile SOURCE_FROM_CONTENT loco_cpu_fma.cpp
    "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"fma\") ? 0 : 1; }")
  if(_loco_fma_compile AND _loco_fma_run EQUAL 0)
    set(LOCO_CPU_HAS_FMA ON)
  endif()
endif()
function(loco_force_fp_contraction _target)
  if(LOCO_CXX_HAS_FP_CONTRACT_FAST)
    target_compile_options(${_target} PRIVATE -O2 -ffp-contract=fast)
  endif()
  if(LOCO_CPU_HAS_FMA)
    target_compile_options(${_target} PRIVATE -mfma)
    target_compile_definitions(${_target} PRIVATE LOCO_TEST_EXPECT_FMA=1)
  endif()
endfunction()

# tinygltf (Debian libtinygltf-dev), a test-only glTF reader: a tests/<part>/test_<name>_tinygltf.cpp file gets an
# executable of its own, linked with it (LOCO_HAVE_TINYGLTF) when found; without it the file builds and skips visibly.
find_package(TinyGLTF QUIET)

set(_loco_test_parts "")
set(_loco_all_parts "")
foreach(_src IN LISTS _loco_test_sources)
  get_filename_component(_stem "${_src}" NAME_WE)
  get_filename_component(_dir "${_src}" DIRECTORY)
  get_filename_component(_part "${_dir}" NAME)
  string(REGEX REPLACE "^test_" "" _name "${_stem}")
  file(STRINGS "${_src}" _replaces_new REGEX "operator new|support/alloc_counter\\.hpp")
  file(STRINGS "${_src}" _builds_library REGEX "support/(clip_library|quality_fixture)\\.hpp")
  if(_replaces_new OR _name MATCHES "_contracted$|_tinygltf$" OR NOT LOCO_TEST_UNITY_BUILD)
    loco_add_test_executable(loco_test_${_part}_${_name} "${_src}")
    if(_builds_library)
      loco_use_library_support(loco_test_${_part}_${_name})
    endif()
    list(APPEND _loco_part_targets_${_part} loco_test_${_part}_${_name})
    list(APPEND _loco_all_parts ${_part})
    add_test(NAME "${_part}.${_name}" COMMAND loco_test_${_part}_${_name})
    if(_name MATCHES "_tinygltf$" AND TARGET TinyGLTF::TinyGLTF)
      target_link_libraries(loco_test_${_part}_${_name} PRIVATE TinyGLTF::TinyGLTF)
      target_compile_definitions(loco_test_${_part}_${_name} PRIVATE LOCO_HAVE_TINYGLTF=1)
    endif()
    if(_name MATCHES "_contracted$")
      loco_force_fp_contraction(loco_test_${_part}_${_name})
    endif()
  else()
    list(APPEND _loco_test_parts ${_part})
    list(APPEND _loco_part_sources_${_part} "${_src}")
    if(_builds_library)
      set(_loco_part_builds_library_${_part} ON)
    endif()
    add_test(NAME "${_part}.${_name}" COMMAND loco_test_${_part} "--source-file=*/${_part}/${_stem}.cpp")
    # doctest prints "test cases: 0 |" when the filter selected nothing.
    set_tests_properties("${_part}.${_name}" PROPERTIES FAIL_REGULAR_EXPRESSION "test cases: +0 \\|")
  endif()
  set_tests_properties("${_part}.${_name}" PROPERTIES LABELS "${_part}" TIMEOUT 600)
endforeach()
# ctest -j starts tests in decreasing COST, else in the order above, where the longest test (tool.quality) comes last
# and would run alone at the end: the longest tests, with their seconds in the sanitizer build, start first.
foreach(_slow IN ITEMS tool.quality=41 offline.blend_walks=16 planning.corridor_libraries=15 tool.runtime=12
                       runtime.foot_lock=12 tool.gltf=10 offline.quality=9 io.gltf=8 tool.offline=7)
  string(REPLACE "=" ";" _slow "${_slow}")
  list(GET _slow 0 _slow_name)
  list(GET _slow 1 _slow_cost)
  if(TEST "${_slow_name}")
    set_tests_properties("${_slow_name}" PROPERTIES COST ${_slow_cost})
  endif()
endforeach()
list(REMOVE_DUPLICATES _loco_test_parts)
foreach(_part IN LISTS _loco_test_parts)
  loco_add_test_executable(loco_test_${_part} ${_loco_part_sources_${_part}})
  list(LENGTH _loco_part_sources_${_part} _count)
  math(EXPR _batch "(${_count} + ${LOCO_TEST_UNITY_BATCHES} - 1) / ${LOCO_TEST_UNITY_BATCHES}")
  set_target_properties(loco_test_${_part} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${_batch})
  if(_loco_part_builds_library_${_part})
    loco_use_library_support(loco_test_${_part})
  endif()
  list(APPEND _loco_part_targets_${_part} loco_test_${_part})
  list(APPEND _loco_all_parts ${_part})
endforeach()
# loco_tests_<part>: every executable of the tests "<part>.*", for builds that run one part
# (cmake --build B --target loco_tests_geometry && ctest --test-dir B -R '^geometry\.').
list(REMOVE_DUPLICATES _loco_all_parts)
foreach(_part IN LISTS _loco_all_parts)
  add_custom_target(loco_tests_${_part})
  add_dependencies(loco_tests_${_part} ${_loco_part_targets_${_part}})
endforeach()

# Every test executable (and the tool they run), for builds that only want the tests, e.g. the sanitizer step of
# .ci/run: cmake --build B --target loco_tests
add_custom_target(loco_tests)
add_dependencies(loco_tests ${LOCO_TEST_TARGETS})
if(TARGET loco_tool)
  add_dependencies(loco_tests loco_tool)
endif()

option(LOCO_HEADER_CHECK "Compile every public header alone (and count them)" ON)
if(LOCO_HEADER_CHECK)
  # Every public header compiles on its own (twice included, to check the guard), counted so that the check cannot
  # silently check nothing. LOCO_HEADER_CHECK_FLAGS adds flags, e.g. "-fno-exceptions;-fno-rtti" (the test preset).
  set(LOCO_HEADER_CHECK_FLAGS "" CACHE STRING "Extra compile flags for the compile-every-header-alone check")
  file(GLOB_RECURSE _loco_headers CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/include"
    "${PROJECT_SOURCE_DIR}/include/loco/*.hpp")
  list(SORT _loco_headers)
  list(LENGTH _loco_headers _loco_header_count)
  if(_loco_header_count EQUAL 0)
    message(FATAL_ERROR "loco: no public header found under include/loco: the header check would check nothing")
  endif()
  set(_hc_sources "")
  foreach(_h IN LISTS _loco_headers)
    string(MAKE_C_IDENTIFIER "${_h}" _id)
    set(_hc "${CMAKE_CURRENT_BINARY_DIR}/header_check/${_id}.cpp")
    file(CONFIGURE OUTPUT "${_hc}" CONTENT "#include <${_h}>\n#include <${_h}>\nint loco_header_check_${_id}() { return 0; }\n")
    list(APPEND _hc_sources "${_hc}")
  endforeach()
  add_library(loco_header_check OBJECT ${_hc_sources})
  target_link_libraries(loco_header_check PRIVATE loco::loco loco_warnings)
  target_compile_options(loco_header_check PRIVATE ${LOCO_HEADER_CHECK_FLAGS})
  file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/header_check/count.txt" CONTENT "${_loco_header_count}\n")
  message(STATUS "loco: header check covers ${_loco_header_count} public headers")
  # The test recounts the headers in the source tree and compares with what was compiled.
  add_test(NAME header_check.count
    COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
            -DCOUNT_FILE=${CMAKE_CURRENT_BINARY_DIR}/header_check/count.txt
            -P ${CMAKE_CURRENT_SOURCE_DIR}/support/count_headers.cmake)
  # Build the header check as part of the default build so a broken header fails `cmake --build`.
  add_custom_target(loco_header_check_all ALL DEPENDS loco_header_check)
endif()
# libFuzzer targets (tests/fuzz/CMakeLists.txt; clang only, off by default).
if(LOCO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
