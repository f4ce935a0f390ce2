# loco against CGAL 5.5 (optional, benchmark only: the library never includes CGAL). One program per flag set, each
# holding both peers (main.cpp, loco_peer.cpp and cgal_peer.cpp, the only CGAL translation unit), so the two are
# compiled with the same flags and timed in the same process:
#   loco_peers_o2      -O2 -DNDEBUG (generic x86-64: the compiler's default target)
#   loco_peers_native  -O3 -DNDEBUG -march=native (the bench preset's flags)
# The CGAL unit also gets CGAL's own -frounding-math (its interval filters need it). `loco_peers_run` (not in ALL)
# builds and runs both, one after the other, and writes <build>/bench/peers/peers_<variant>.json.
find_package(CGAL QUIET)
if(NOT CGAL_FOUND)
  message(STATUS "loco: CGAL not found, bench/peers (loco against CGAL) is not built (Debian: libcgal-dev)")
  add_custom_target(loco_peers_run  # so that a workflow naming it still succeeds
    COMMAND "${CMAKE_COMMAND}" -E echo "loco: CGAL not found at configure time, bench/peers skipped" VERBATIM)
  return()
endif()
message(STATUS "loco: bench/peers against CGAL ${CGAL_VERSION}")

set(LOCO_PEERS_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# Defines loco_peers_<variant> compiled with `flags` alone in every configuration (called from o2/ and native/,
# which clear their directory's CMAKE_CXX_FLAGS*).
function(loco_peers_variant variant flags)
  separate_arguments(_flags UNIX_COMMAND "${flags}")
  add_library(loco_peers_cgal_${variant} STATIC "${LOCO_PEERS_SOURCE_DIR}/cgal_peer.cpp")
  target_compile_options(loco_peers_cgal_${variant} PRIVATE ${_flags})
  target_link_libraries(loco_peers_cgal_${variant} PRIVATE CGAL::CGAL)
  add_executable(loco_peers_${variant} "${LOCO_PEERS_SOURCE_DIR}/main.cpp" "${LOCO_PEERS_SOURCE_DIR}/loco_peer.cpp")
  target_compile_options(loco_peers_${variant} PRIVATE ${_flags})
  target_include_directories(loco_peers_${variant} PRIVATE "${LOCO_PEERS_SOURCE_DIR}" "${LOCO_PEERS_SOURCE_DIR}/..")
  target_compile_definitions(loco_peers_${variant} PRIVATE LOCO_PEERS_VARIANT="${variant}" LOCO_PEERS_FLAGS="${flags}")
  target_link_libraries(loco_peers_${variant} PRIVATE loco::loco loco_warnings loco_peers_cgal_${variant})
endfunction()

add_subdirectory(o2)
add_subdirectory(native)

add_custom_target(loco_peers_run
  COMMAND loco_peers_o2 --json "${CMAKE_CURRENT_BINARY_DIR}/peers_o2.json"
  COMMAND loco_peers_native --json "${CMAKE_CURRENT_BINARY_DIR}/peers_native.json"
  DEPENDS loco_peers_o2 loco_peers_native
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  COMMENT "loco against CGAL at -O2 and at -O3 -march=native (a missed target is printed, not an error)"
  USES_TERMINAL
  VERBATIM)
