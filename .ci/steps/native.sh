#!/usr/bin/env bash
# The runtime and quality tests built for this machine's CPU (-O2 -march=native): the vector paths that the portable
# -O2 build of the README's test command does not compile (the foot lock's AVX2 / AVX-512 lane blocks: 64-byte
# double rows, the new angles written from registers) and the compiler's multiply-add contraction
# (the blend's partial evaluation must keep the full evaluation's bits there too).
set -eu
cd "$(dirname "$0")/../.."
B=build/ci-native
# -Wno-maybe-uninitialized: g++ 12 warns inside its own AVX-512 intrinsics header as inlined into Eigen.
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -march=native -Wno-maybe-uninitialized" \
    -DLOCO_WERROR=ON -DLOCO_BUILD_BENCHMARKS=OFF -DLOCO_BUILD_EXAMPLES=ON -DLOCO_BUILD_TESTS=ON -DLOCO_HEADER_CHECK=OFF >/dev/null
cmake --build "$B" -j "${JOBS:-2}" --target loco_tests_runtime loco_tool
ctest --test-dir "$B" -j "${JOBS:-2}" -R '^runtime\.' --output-on-failure --no-tests=error
