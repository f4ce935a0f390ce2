#!/usr/bin/env bash
# The runtime tests built for this machine's CPU (-O2 -march=native): the vector paths that the portable
# -O2 build of the README's test command does not compile (the foot lock's AVX2 / AVX-512 lane blocks: 64-byte
# double rows, the new angles written from registers) and the compiler's multiply-add contraction
# (the blend's partial evaluation must keep the full evaluation's bits there too).
set -eu
cd "$(dirname "$0")/../.."
B=build/ci-native
# -Wno-maybe-uninitialized: g++ 12 warns inside its own AVX-512 intrinsics header as inlined into Eigen.
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -march=native -Wno-maybe-uninitialized" \
    -DLOCO_WERROR=ON -DLOCO_BUILD_BENCHMARKS=OFF -DLOCO_BUILD_EXAMPLES=OFF -DLOCO_BUILD_TESTS=ON -DLOCO_HEADER_CHECK=OFF >/dev/null
cmake --build "$B" -j "${JOBS:-2}" --target loco_tests_runtime
ctest --test-dir "$B" -j "${JOBS:-2}" -R '^runtime\.' --output-on-failure --no-tests=error

# A plain Release configure for this CPU (the user's flags: -O3 -DNDEBUG -march=native, no LOCO_WERROR) builds the
# tool, which makes a library. g++ 12 may warn inside Eigen's AVX-512 paths there: the log is shown only on failure.
P=build/ci-native-plain
cmake -S . -B "$P" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native -DLOCO_BUILD_BENCHMARKS=OFF \
    -DLOCO_BUILD_EXAMPLES=OFF -DLOCO_BUILD_TESTS=OFF >/dev/null
if ! cmake --build "$P" -j "${JOBS:-2}" --target loco_tool >"$P/build.log" 2>&1; then tail -n 60 "$P/build.log"; exit 1; fi
"$P/tools/loco" build --synthetic -o "$P/synthetic.loco" >/dev/null
echo "native: plain -O3 -march=native tool built ($(grep -c 'warning:' "$P/build.log" || true) warnings)"
