#!/usr/bin/env bash
# Fuzzes the BVH reader for a bounded time (FUZZ_SECONDS, default 30, in FUZZ_JOBS = 2 parallel libFuzzer fork-mode
# workers: about 60 s of fuzzing on two cores) under ASan/UBSan, seeded with the hostile-file corpus tests/data/bad_bvh
# (read only: new inputs go to a temporary directory). Exits non-zero on any finding.
set -eu
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
B="$ROOT/build/ci-fuzz"
SECONDS_TO_RUN=${FUZZ_SECONDS:-30}
FUZZ_JOBS=${FUZZ_JOBS:-2}
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ -DLOCO_BUILD_FUZZERS=ON \
    -DLOCO_WERROR=ON -DLOCO_BUILD_BENCHMARKS=OFF -DLOCO_BUILD_EXAMPLES=OFF -DLOCO_BUILD_TESTS=ON >/dev/null
cmake --build "$B" -j "${JOBS:-2}" --target loco_fuzz_bvh
WORK=$(mktemp -d)
ARTIFACTS="$B/artifacts"  # crashing inputs are kept here (the temporary corpus is removed)
mkdir -p "$ARTIFACTS"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$B/tests/fuzz/loco_fuzz_bvh" -fork="$FUZZ_JOBS" -max_total_time="$SECONDS_TO_RUN" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -dict="$ROOT/tests/fuzz/bvh.dict" -print_final_stats=1 -artifact_prefix="$ARTIFACTS/" "$WORK" "$ROOT/tests/data/bad_bvh"
