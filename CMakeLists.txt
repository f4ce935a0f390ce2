cmake_minimum_required(VERSION 3.21)

# The version lives in one place: include/loco/version.hpp.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/loco/version.hpp" _loco_version_hpp)
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define LOCO_VERSION_${_part} ([0-9]+)" _m "${_loco_version_hpp}")
  if(NOT _m)
    message(FATAL_ERROR "loco: LOCO_VERSION_${_part} not found in include/loco/version.hpp")
  endif()
  set(_loco_version_${_part} "${CMAKE_MATCH_1}")
endforeach()

project(loco
  VERSION ${_loco_version_MAJOR}.${_loco_version_MINOR}.${_loco_version_PATCH}
  DESCRIPTION "Header-only real-time locomotion blending from motion capture (v, omega, v_lateral control space)"
  LANGUAGES CXX)
include(GNUInstallDirs)

option(LOCO_BUILD_TESTS "Build loco's tests" ${PROJECT_IS_TOP_LEVEL})
option(LOCO_BUILD_TOOLS "Build the loco command-line tool (tools/loco)" ${PROJECT_IS_TOP_LEVEL})
option(LOCO_BUILD_EXAMPLES "Build loco's examples" ${PROJECT_IS_TOP_LEVEL})
option(LOCO_BUILD_BENCHMARKS "Build loco's Google Benchmark suite (skipped with a message when it is not installed)"
  ${PROJECT_IS_TOP_LEVEL})
option(LOCO_WERROR "Treat warnings as errors on loco's own targets (the presets and CI turn it on)" OFF)
option(LOCO_INSTALL "Generate loco's install rules" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(loco INTERFACE)
add_library(loco::loco ALIAS loco)
target_include_directories(loco INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(loco INTERFACE cxx_std_17)
target_link_libraries(loco INTERFACE Eigen3::Eigen)

# Warnings on loco's own targets only (never exported, never global); errors only with LOCO_WERROR.
add_library(loco_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(loco_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion -Wshadow
    $<$<BOOL:${LOCO_WERROR}>:-Werror>)
elseif(MSVC)
  target_compile_options(loco_warnings INTERFACE /W4 $<$<BOOL:${LOCO_WERROR}>:/WX>)
endif()

# Where the real (non-redistributable) mocap clips are looked for by tests; overridable with the LOCO_MOCAP_DIR
# environment variable at test time.
set(LOCO_MOCAP_DIR "${PROJECT_SOURCE_DIR}/../shared/mocap" CACHE PATH "Folder of real BVH clips used by optional tests")

if(LOCO_BUILD_TESTS)
  enable_testing()
endif()
if(LOCO_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(LOCO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LOCO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LOCO_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "loco: Google Benchmark not found, the benchmarks are not built (Debian: libbenchmark-dev)")
  endif()
  # loco against CGAL (bench/peers/, its own programs; skipped with a message when CGAL is not installed).
  add_subdirectory(bench/peers)
endif()

if(LOCO_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(LOCO_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/loco")
  install(TARGETS loco EXPORT locoTargets)
  install(DIRECTORY include/loco DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT locoTargets NAMESPACE loco:: DESTINATION ${LOCO_CMAKE_DIR})
  configure_package_config_file(cmake/locoConfig.cmake.in "${PROJECT_BINARY_DIR}/locoConfig.cmake"
    INSTALL_DESTINATION ${LOCO_CMAKE_DIR})
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/locoConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/locoConfig.cmake" "${PROJECT_BINARY_DIR}/locoConfigVersion.cmake"
    DESTINATION ${LOCO_CMAKE_DIR})
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/loco)
endif()
