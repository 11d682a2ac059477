#!/usr/bin/env bash
# `bubble export` on the real binary: the Khronos glTF validator finds nothing wrong, `bubble
# mesh` reads the film back (welded vertex count, thickness within the texture's quantisation),
# the thickness maps hold nm in a channel of that name, bad options are refused before any work,
# and headless Chromium shows the exported film with interference colour in the three.js player.
set -u
BUBBLE=${1:?usage: export_test.sh PATH_TO_BUBBLE SCENES_DIR WEB_TOOLS_DIR}
SCENES=${2:?}
WEB=${3:?}
SCRATCH=$(mktemp -d)
SERVER_PID=
cleanup() { [[ -n $SERVER_PID ]] && kill "$SERVER_PID" 2>/dev/null; rm -rf "$SCRATCH"; }
trap cleanup EXIT
source "$(dirname "$0")/expect.sh"

for need in "$WEB/node_modules/gltf-validator" "$WEB/node_modules/three"; do
    [[ -d $need ]] || { echo "FAIL: $need is missing: scripts/setup.sh installs the web tools"; exit 1; }
done
command -v chromium >/dev/null || { echo "FAIL: chromium is missing: scripts/setup.sh installs it"; exit 1; }

json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
near() { python3 -c "import sys; a,b,t=map(float,sys.argv[1:]); sys.exit(0 if abs(a-b)<=t else 1)" "$@"; }

# 1. Three frames of the bubble with everything on.
$BUBBLE export "$SCENES/bubble.gltf" --out "$SCRATCH/film_%04d.glb" --frames 3 --steps-per-frame 5 --prewarm 5 \
    --thickness-maps "$SCRATCH/map_%04d.exr" --mesh-out "$SCRATCH/mesh.glb" >"$SCRATCH/export.json" 2>"$SCRATCH/export.log"
check "export exits 0" test $? -eq 0
check "three frames written" test -s "$SCRATCH/film_0002.glb" -a -s "$SCRATCH/map_0002.exr"
check "no temporaries left" bash -c "! ls -A '$SCRATCH' | grep -q '\.tmp'"

# 2. The validator: no errors, no warnings, on every frame and on the mesh alone.
expect 0 '"errors":0,"warnings":0' -- node "$WEB/validate_gltf.mjs" "$SCRATCH"/film_000{0,1,2}.glb "$SCRATCH/mesh.glb"

# 3. Read back by `bubble mesh`: the welded vertices, the last frame's thickness within half a
# 16-bit step of the texture's range.
$BUBBLE mesh "$SCRATCH/film_0002.glb" >"$SCRATCH/mesh.json"
check "mesh reads the export" test $? -eq 0
check "welded vertex count" test "$(json "$SCRATCH/mesh.json" "d['vertices']")" = "$(json "$SCRATCH/export.json" "d['distinct_positions']")"
step=$(json "$SCRATCH/export.json" "(d['last_frame']['texture_range_nm'][1]-d['last_frame']['texture_range_nm'][0])/65535*0.51")
for stat in min max mean; do
    check "thickness $stat read back" near "$(json "$SCRATCH/mesh.json" "d['iridescence_thickness']['${stat}_nm']")" \
        "$(json "$SCRATCH/export.json" "d['last_frame']['thickness_${stat}_nm']")" "$step"
done
check "16-bit texture" test "$(json "$SCRATCH/mesh.json" "d['iridescence_thickness']['bits']")" = 16

# 4. The thickness map: one float channel named thickness, the film's range in nm.
info=$(oiiotool --info -v "$SCRATCH/map_0002.exr")
check "map channel named thickness, float" bash -c "grep -q 'channel list: thickness' <<<'$info' && grep -q 'float' <<<'$info'"
stats=$(oiiotool "$SCRATCH/map_0002.exr" --printstats 2>&1)
map_max=$(sed -n 's/.*Max: *\([0-9.e+-]*\).*/\1/p' <<<"$stats" | head -1)
check "map maximum is the film's" near "$map_max" "$(json "$SCRATCH/export.json" "d['last_frame']['thickness_max_nm']")" 0.01

# 5. 16-bit PNG maps, 8-bit textures, OBJ meshes.
expect 0 '"texture_bits": 8' -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/cube.glb" --prewarm 2 --texture-bits 8 \
    --thickness-maps "$SCRATCH/cube_map.png" --mesh-out "$SCRATCH/cube.obj"
expect 0 '"errors":0,"warnings":0' -- node "$WEB/validate_gltf.mjs" "$SCRATCH/cube.glb"
check "PNG map: one 16-bit channel" bash -c "oiiotool --info '$SCRATCH/cube_map.png' | grep -qE '1 channel.*uint16'"
check "OBJ has texture coordinates" grep -q '^vt ' "$SCRATCH/cube.obj"

# 6. Bad options: refused before any work, nothing written.
expect 2 "--out: .*\.png.*\.glb|--out.*glb" -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/bad.png"
expect 2 "--texture-bits" -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/bad.glb" --texture-bits 12
expect 2 "has no %d for 2 frames" -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/bad.glb" --frames 2
expect 2 "has no %d for 5 frames" -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/bad.glb" --frames 5
expect 2 "--thickness-maps" -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/bad.glb" --thickness-maps "$SCRATCH/bad.tif"
expect 2 "--mesh-out" -- $BUBBLE export "$SCENES/cube.gltf" --out "$SCRATCH/bad.glb" --mesh-out "$SCRATCH/bad.ply"
expect 2 "no such file" -- $BUBBLE export "$SCRATCH/missing.gltf" --out "$SCRATCH/bad.glb"
check "nothing written by refused runs" bash -c "! ls '$SCRATCH' | grep -q '^bad'"

# 7. The player page in headless Chromium (SwiftShader's WebGL), over a loopback HTTP server:
# where the bubble is, interference colour (green and magenta film, not grey), and not uniform.
ln -s "$WEB/player.html" "$WEB/player.js" "$SCRATCH/"
ln -s "$WEB/node_modules" "$SCRATCH/node_modules"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
(cd "$SCRATCH" && exec python3 -m http.server "$port" --bind 127.0.0.1) >"$SCRATCH/http.log" 2>&1 &
SERVER_PID=$!
for _ in $(seq 50); do python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$port/player.html')" 2>/dev/null && break; sleep 0.1; done
timeout 120 chromium --headless=new --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --window-size=800,600 \
    --virtual-time-budget=10000 --screenshot="$SCRATCH/browser.png" \
    "http://127.0.0.1:$port/player.html?frames=film_%2504d.glb&count=3" >"$SCRATCH/chromium.log" 2>&1
check "the browser took a screenshot" test -s "$SCRATCH/browser.png"
if [[ -s $SCRATCH/browser.png ]]; then
    [[ -n ${BUBBLE_TEST_ARTIFACTS:-} ]] && mkdir -p "$BUBBLE_TEST_ARTIFACTS" && cp "$SCRATCH/browser.png" "$BUBBLE_TEST_ARTIFACTS/export_browser.png"
    film="-crop 280x140+260+110 +repage"
    measure() { convert "$SCRATCH/browser.png" $film -fx "$1" -format "%[fx:mean]" info:; }
    chroma=$(measure "max(r,max(g,b))-min(r,min(g,b))")
    green=$(measure "(g>r+0.05 && g>b+0.05)?1:0")
    magenta=$(measure "(r>g+0.05 && b>g+0.05)?1:0")
    spread=$(convert "$SCRATCH/browser.png" $film -format "%[fx:standard_deviation]" info:)
    check "film colourful in the browser (chroma $chroma)" python3 -c "import sys; sys.exit(0 if $chroma > 0.1 else 1)"
    check "green and magenta film (${green}, ${magenta})" python3 -c "import sys; sys.exit(0 if $green > 0.02 and $magenta > 0.02 else 1)"
    check "not uniform (${spread})" python3 -c "import sys; sys.exit(0 if $spread > 0.05 else 1)"
fi
finish
