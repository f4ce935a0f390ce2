#!/usr/bin/env bash
# The runtime tests built for this machine's CPU (-O2 -march=native): the vector paths that the portable
# -O2 build of the README's test command does not compile (the foot lock's AVX2 / AVX-512 lane blocks: 64-byte
# double rows, the new angles written from registers) and the compiler's multiply-add contraction
# (the blend's partial evaluation must keep the full evaluation's bits there too).
set -eu
cd "$(dirname "$0")/../.."
B=build/ci-native
# -Wno-maybe-uninitialized -Wno-uninitialized: g++ 12 warns inside its own AVX-512 intrinsics header as inlined
# into Eigen (the _mm512_undefined_pd() operand of _mm512_unpacklo_pd in Eigen's ptranspose, GCC bug 105593).
# The allocation-counting tests are the test preset's (LOCO_TEST_ALLOCATION_COUNTS=OFF here). The runtime part is
# split into JOBS translation units so that every core compiles.
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -march=native -Wno-maybe-uninitialized -Wno-uninitialized" \
    -DLOCO_WERROR=ON -DLOCO_BUILD_BENCHMARKS=OFF -DLOCO_BUILD_EXAMPLES=OFF -DLOCO_BUILD_TESTS=ON -DLOCO_HEADER_CHECK=OFF \
    -DLOCO_TEST_ALLOCATION_COUNTS=OFF "-DLOCO_TEST_UNITY_BATCHES=${JOBS:-2}" >/dev/null
cmake --build "$B" -j "${JOBS:-2}" --target loco_tests_runtime
ctest --test-dir "$B" -j "${JOBS:-2}" -R '^runtime\.' --output-on-failure --no-tests=error

# A plain Release configure for this CPU (the user's flags: -O3 -DNDEBUG -march=native, no LOCO_WERROR) builds the
# example programs (controller, foot lock, pose API and crowd, instantiated as an engine would). g++ 12 may warn
# inside Eigen's AVX-512 paths there: the log is shown only on failure.
P=build/ci-native-plain
cmake -S . -B "$P" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native -DLOCO_BUILD_BENCHMARKS=OFF \
    -DLOCO_BUILD_EXAMPLES=ON -DLOCO_BUILD_TESTS=OFF -DLOCO_BUILD_TOOLS=OFF >/dev/null
if ! cmake --build "$P" -j "${JOBS:-2}" --target loco_embed loco_game_loop loco_crowd_example >"$P/build.log" 2>&1; then
    tail -n 60 "$P/build.log"
    exit 1
fi
echo "native: plain -O3 -march=native examples built ($(grep -c 'warning:' "$P/build.log" || true) warnings)"
