#!/usr/bin/env bash
# glTF output checked by real readers. Installs what it needs (Debian: libtinygltf-dev, chromium, nodejs and npm when
# missing; npm, pinned by tests/gltf/package-lock.json: the Khronos glTF-Validator, playwright-core and pngjs), runs
# the glTF tests of the test build again with their outputs kept (the tinygltf read-back compares joint positions with loco's forward
# kinematics), has the tool write glTF from synth (including a 10-minute recording at 60 fps), follow, goal and demo,
# runs the validator on every .glb / .gltf written (0 errors and 0 warnings required; the validator's report is
# printed for a file that fails), then loads the viewer pages (demo's corridor.html, `loco view` of a .gltf) in
# headless Chromium: no console error, and two screenshots 2 s apart differ where the walkers are.
set -eu
cd "$(dirname "$0")/../.."
ROOT=$(pwd)

missing=()
dpkg-query -W -f='${Status}' libtinygltf-dev 2>/dev/null | grep -q "install ok installed" || missing+=(libtinygltf-dev)
command -v node >/dev/null || missing+=(nodejs)
[ -x /usr/lib/chromium/chromium ] || command -v chromium >/dev/null || missing+=(chromium)
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq "${missing[@]}"
fi
(cd tests/gltf && npm ci --no-audit --no-fund --loglevel=error)

# The tests and the tool of the README's test build (the test preset, which .ci/run builds first; the packages step
# installs libtinygltf-dev before it is configured, so the tinygltf read-back is part of it).
B="$ROOT/build/test"
[ -x "$B/tools/loco" ] || { echo "gltf.sh: build the test preset first (cmake --workflow --preset test)"; exit 1; }
grep -q '^TinyGLTF_DIR:PATH=.*-NOTFOUND' "$B/CMakeCache.txt" && { echo "gltf.sh: CMake did not find tinygltf"; exit 1; }
OUT="$ROOT/build/ci-gltf/out"

rm -rf "$OUT"
mkdir -p "$OUT"
LOCO_GLTF_OUT_DIR="$OUT" ctest --test-dir "$B" -R '^(io\.gltf|io\.gltf_tinygltf|io\.gltf_viewer|tool\.gltf)$' --output-on-failure --no-tests=error

# The tool's own outputs.
LOCO="$B/tools/loco"
T="$OUT/tool"
mkdir -p "$T"
"$LOCO" build -o "$T/synthetic.loco" --synthetic >/dev/null
printf 't,v,omega,v_lateral\n0,1.0,0,0\n3,1.2,0.5,0\n6,0.9,-0.4,0.1\n9,1.1,0,0\n' > "$T/commands.csv"
"$LOCO" synth "$T/synthetic.loco" --commands "$T/commands.csv" --duration 600 --fps 60 -o "$T/synth_10min_60fps.glb" >/dev/null
"$LOCO" synth "$T/synthetic.loco" --commands "$T/commands.csv" -o "$T/synth.gltf" >/dev/null
printf 'straight 2 1.0\narc 1.5 90d 1.0\nside 0.5 0.3\nstraight 1 1.2\n' > "$T/path.txt"
"$LOCO" follow "$T/synthetic.loco" --path "$T/path.txt" -o "$T/follow.glb" >/dev/null
"$LOCO" goal "$T/synthetic.loco" 0 0 0 4 -2 -0.4636476090008061 -o "$T/goal.gltf" >/dev/null
"$LOCO" demo --out "$T/demo" >/dev/null
"$LOCO" view "$T/goal.gltf" -o "$T/goal.html" >/dev/null
for f in synth_10min_60fps.glb synth.gltf synth.bin follow.glb goal.gltf goal.html goal.bin demo/corridor.glb demo/corridor.html; do
    [ -s "$T/$f" ] || { echo "gltf.sh: the tool did not write $T/$f"; exit 1; }
done

node tests/gltf/validate.js "$OUT"

# The viewer pages in headless Chromium (screenshots kept in $OUT/screens).
node tests/gltf/view_test.js "$T/demo/corridor.html" "$OUT/screens/corridor"
node tests/gltf/view_test.js "$T/goal.html" "$OUT/screens/goal"
