#!/usr/bin/env bash
# Builds as users make them, each only as far as its check needs:
#   1. a plain Release configure (the user's flags: -O3 -DNDEBUG, no LOCO_WERROR) with clang, the foot lock's portable
#      fallback (LOCO_NO_LANE_VECTORS): the runtime tests;
#   2. g++ -O2 -mavx2 -mfma (AVX2 without AVX-512), warnings as errors: the runtime tests (the foot lock's AVX2 lane
#      paths, which neither the portable test build nor an AVX-512 machine's native build compiles);
#   3. a plain Release configure with g++ (-O3 -DNDEBUG): the geometry and io tests (where g++ 12's -O3 warnings were).
# The README's test command builds every test at -O2 with g++; a plain -O3 -march=native build is native.sh.
set -eu
cd "$(dirname "$0")/../.."
J=${JOBS:-2}
# The allocation-counting tests are the test preset's: these builds check the code paths their flags select.
common=(-DLOCO_BUILD_BENCHMARKS=OFF -DLOCO_BUILD_EXAMPLES=OFF -DLOCO_BUILD_TESTS=ON -DLOCO_HEADER_CHECK=OFF
        -DLOCO_TEST_ALLOCATION_COUNTS=OFF)
# The runtime tests alone: their part split into $J translation units so that every core compiles (the geometry
# and io build has several executables to compile side by side already).
split=("-DLOCO_TEST_UNITY_BATCHES=$J")

echo "-- clang++ plain Release, LOCO_NO_LANE_VECTORS"
B=build/ci-clang-portable
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS=-DLOCO_NO_LANE_VECTORS \
    "${common[@]}" "${split[@]}" >/dev/null
cmake --build "$B" -j "$J" --target loco_tests_runtime
ctest --test-dir "$B" -j "$J" -R '^runtime\.' --output-on-failure --no-tests=error

echo "-- g++ -O2 -mavx2 -mfma, LOCO_WERROR"
B=build/ci-avx2
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -mavx2 -mfma" -DLOCO_WERROR=ON \
    "${common[@]}" "${split[@]}" >/dev/null
cmake --build "$B" -j "$J" --target loco_tests_runtime
ctest --test-dir "$B" -j "$J" -R '^runtime\.' --output-on-failure --no-tests=error

echo "-- g++ plain Release"
B=build/ci-plain
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release "${common[@]}" >/dev/null
cmake --build "$B" -j "$J" --target loco_tests_geometry loco_tests_io
ctest --test-dir "$B" -j "$J" -R '^(geometry|io)\.' --output-on-failure --no-tests=error
echo "builds: all configurations built"
