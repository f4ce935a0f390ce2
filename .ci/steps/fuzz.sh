#!/usr/bin/env bash
# Fuzzes the BVH reader, then the library-file reader, each for FUZZ_SECONDS (default 20) in FUZZ_JOBS = 2 parallel
# libFuzzer fork-mode workers, under ASan/UBSan. Exits non-zero on any finding; crashing inputs are kept in
# build/ci-fuzz/artifacts (bvh-* and library-*).
#   BVH reader: seeded with the hostile-file corpus tests/data/bad_bvh (read only: new inputs go to a temporary
#   directory).
#   Library reader: seeded with small valid libraries written into a temporary directory by the loco tool
#   (`loco build --synthetic` with K = 0, and 1-sample libraries built from a 4 s walk it synthesizes), plus truncated
#   and corrupted copies of them. The tool is LOCO_TOOL, else build/test/tools/loco (the `tests` step's), else it is
#   built here.
set -eu
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
B="$ROOT/build/ci-fuzz"
SECONDS_TO_RUN=${FUZZ_SECONDS:-20}
FUZZ_JOBS=${FUZZ_JOBS:-2}
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ -DLOCO_BUILD_FUZZERS=ON \
    -DLOCO_WERROR=ON -DLOCO_BUILD_BENCHMARKS=OFF -DLOCO_BUILD_EXAMPLES=OFF -DLOCO_BUILD_TESTS=ON >/dev/null
cmake --build "$B" -j "${JOBS:-2}" --target loco_fuzz_bvh loco_fuzz_library
LOCO=${LOCO_TOOL:-}
if [ -z "$LOCO" ]; then
    if [ -x "$ROOT/build/test/tools/loco" ]; then
        LOCO="$ROOT/build/test/tools/loco"
    else
        cmake --build "$B" -j "${JOBS:-2}" --target loco_tool
        LOCO="$B/tools/loco"
    fi
fi
WORK=$(mktemp -d)
ARTIFACTS="$B/artifacts"  # crashing inputs are kept here (the temporary corpora are removed)
mkdir -p "$ARTIFACTS"
trap 'rm -rf "$WORK"' EXIT

# Library seeds.
SEEDS="$WORK/library_seeds"
mkdir -p "$SEEDS" "$WORK/library" "$WORK/bvh"
"$LOCO" build --synthetic --harmonics 0 --scalar float -o "$SEEDS/synthetic_k0_float.loco" >/dev/null 2>&1
# K = 0 holds no motion; the walk to build 1-sample libraries from comes from a K = 1 library (80 KB, not a seed:
# libFuzzer would cut it to -max_len).
"$LOCO" build --synthetic --harmonics 1 --scalar float -o "$WORK/synthetic_k1_float.loco" >/dev/null 2>&1
printf 't,v,omega,v_lateral\n0,1.2,0,0\n' >"$WORK/straight.csv"
"$LOCO" synth "$WORK/synthetic_k1_float.loco" --commands "$WORK/straight.csv" -o "$WORK/walk.bvh" --duration 4 \
    --foot-lock off >/dev/null
"$LOCO" build -o "$SEEDS/walk_k1_float.loco" "$WORK/walk.bvh" --harmonics 1 --scalar float >/dev/null 2>&1
"$LOCO" build -o "$SEEDS/walk_k2_double.loco" "$WORK/walk.bvh" --harmonics 2 >/dev/null 2>&1
for f in "$SEEDS"/walk_*.loco; do
    n=$(stat -c %s "$f")
    for cut in 39 40 100 $((n / 2)) $((n - 1)); do head -c "$cut" "$f" >"${f%.loco}_cut$cut.loco"; done
    # One payload byte flipped (the fuzzer re-seals the header, so this reaches the payload reader).
    cp "$f" "${f%.loco}_flip.loco"
    printf '\xff' | dd of="${f%.loco}_flip.loco" bs=1 seek=$((n / 3)) conv=notrunc status=none
done

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# -malloc_limit_mb: one allocation larger than this is a finding (a size taken from the file, not from the bytes).
cd "$WORK/bvh"
"$B/tests/fuzz/loco_fuzz_bvh" -fork="$FUZZ_JOBS" -max_total_time="$SECONDS_TO_RUN" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -dict="$ROOT/tests/fuzz/bvh.dict" -print_final_stats=1 -artifact_prefix="$ARTIFACTS/bvh-" \
    "$WORK/bvh" "$ROOT/tests/data/bad_bvh"
cd "$WORK/library"
"$B/tests/fuzz/loco_fuzz_library" -fork="$FUZZ_JOBS" -max_total_time="$SECONDS_TO_RUN" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=64 -print_final_stats=1 -artifact_prefix="$ARTIFACTS/library-" \
    "$WORK/library" "$SEEDS"
