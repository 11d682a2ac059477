#!/usr/bin/env bash
# An animated base mesh (a morph target's weight animated): `bubble mesh` lists its animations
# and writes the limit surface posed at --time of --animation; bad names and times are refused;
# simulate, render and export play it, the film thinning as its surface stretches.
set -u
BUBBLE=${1:?usage: animated_mesh_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCENES=${2:?usage: animated_mesh_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

python3 "$(dirname "$0")/make_animated_gltf.py" "$SCENES" "$SCRATCH/stretch.gltf"
expect 0 '"name": "stretch"' -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf"
expect 0 '"duration_s": 2' -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf"
expect 0 '"animations": \[\]' -- "$BUBBLE" mesh "$SCENES/cube.gltf"
# height OBJ: the limit surface's extent along y.
height() { awk '/^v / { if (min == "" || $3 < min) min = $3; if (max == "" || $3 > max) max = $3 } END { print max - min }' "$1"; }
expect 0 '"time_s": 0' -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --obj "$SCRATCH/rest.obj"
expect 0 '"animation": "stretch"' -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --obj "$SCRATCH/peak.obj" --time 1
expect 0 '"time_s": 3' -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --obj "$SCRATCH/looped.obj" --animation 0 --time 3
expect 0 '"animation": null' -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --obj "$SCRATCH/none.obj" --animation none --time 1
check "at the peak the surface is twice as tall" python3 -c "import sys; r, p = map(float, sys.argv[1:]); sys.exit(0 if abs(p / r - 2) < 1e-3 else 1)" "$(height "$SCRATCH/rest.obj")" "$(height "$SCRATCH/peak.obj")"
check "the animation loops: 3 s is 1 s" cmp -s "$SCRATCH/peak.obj" "$SCRATCH/looped.obj"
check "--animation none is the rest pose" cmp -s "$SCRATCH/rest.obj" "$SCRATCH/none.obj"
expect 2 "stretch.gltf: no animation 'wobble'; its animations by name \(or index\): 'stretch' \(0\), or none" -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --animation wobble
expect 2 "cube.gltf: no animation 'stretch' \(nothing in it moves the mesh\)" -- "$BUBBLE" mesh "$SCENES/cube.gltf" --animation stretch
expect 2 "time: -1 is outside \[0, 1e6\] s" -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --time -1
expect 0 "warning: --time poses the OBJ: without --obj it does nothing" -- "$BUBBLE" mesh "$SCRATCH/stretch.gltf" --time 1
expect 0 "warning: --time: nothing in the mesh moves" -- "$BUBBLE" mesh "$SCENES/cube.gltf" --obj "$SCRATCH/cube.obj" --time 1
expect 2 "no profile 'bogus'" -- "$BUBBLE" mesh "$SCENES/cube.gltf" --profile bogus
expect 2 "no profile 'bogus'" -- "$BUBBLE" film rgb --thickness-nm 100 --cos-theta 1 --profile bogus

# The film plays the animation in simulated time: its surface stretches to twice the height at 1 s
# (60 steps of 1/60 s), the film thins there with its volume and surfactant kept, in every command.
field() { python3 -c "import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }
expect 0 '"animation": "stretch"' -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 60 --stats "$SCRATCH/s.json" --trace "$SCRATCH/t.csv"
check "the film's volume and surfactant hold over the stretch" python3 - "$SCRATCH/s.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ok = abs(s["volume_end"] / s["volume_start"] - 1) < 1e-6 and abs(s["surfactant_end"] / s["surfactant_start"] - 1) < 1e-6
sys.exit(0 if ok and 0.06 < s["surface_tension_n_per_m"] < 0.0728 else 1)
PY
check "the trace follows the surface: area grows, extent y doubles, the film thins as the area grows" python3 - "$SCRATCH/t.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
first, last = rows[0], rows[-1]
f = lambda row, key: float(row[key])
stretch = f(last, "extent_y_m") / f(first, "extent_y_m")
thinning = f(last, "thickness_mean_nm") / f(first, "thickness_mean_nm")
area = f(last, "area_m2") / f(first, "area_m2")
ok = abs(stretch - 2) < 1e-3 and abs(f(last, "extent_x_m") / f(first, "extent_x_m") - 1) < 1e-6 and area > 1.5
sys.exit(0 if ok and abs(thinning * area - 1) < 1e-3 else 1)
PY
expect 0 '"animation": null' -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 60 --animation none --stats "$SCRATCH/still.json"
check "--animation none: the surface stands still" python3 -c "import json, sys; a, b = (json.load(open(f)) for f in sys.argv[1:]); sys.exit(0 if b['surface_area_m2'] < 0.7 * a['surface_area_m2'] else 1)" "$SCRATCH/s.json" "$SCRATCH/still.json"
expect 2 "stretch.gltf: no animation 'wobble'" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 1 --animation wobble
expect 2 "cube.gltf: no animation 'stretch'" -- "$BUBBLE" render "$SCENES/cube.gltf" --resolution 16 --animation stretch --out "$SCRATCH/never.png"
# A resumed animated film: the pose follows the checkpoint's steps, the same bytes as straight through.
expect 0 "" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 20 --save-state "$SCRATCH/straight.state"
expect 0 "" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 10 --save-state "$SCRATCH/half.state"
expect 0 "" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 10 --load-state "$SCRATCH/half.state" --save-state "$SCRATCH/resumed.state"
check "resuming an animated film gives the same bytes" cmp -s "$SCRATCH/straight.state" "$SCRATCH/resumed.state"
expect 2 "half.state: checkpoint was written with an animation moving the scene's meshes, this run plays none \(--animation\)" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 1 --load-state "$SCRATCH/half.state" --animation none
expect 2 "checkpoint was written with an animation moving the scene's meshes, this run plays none" -- "$BUBBLE" simulate "$SCENES/cube.gltf" --resolution 16 --steps 1 --load-state "$SCRATCH/half.state"
# The GPU and the CPU reference carry the film alike.
expect 0 "" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 30 --stats "$SCRATCH/gpu.json"
expect 0 "" -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 30 --cpu --stats "$SCRATCH/cpu.json"
check "GPU and CPU agree on an animated film" python3 - "$SCRATCH/gpu.json" "$SCRATCH/cpu.json" <<'PY'
import json, sys
g, c = (json.load(open(f)) for f in sys.argv[1:])
keys = ["volume_end", "thickness_mean_nm", "thickness_max_nm", "kinetic_energy", "surface_area_m2", "thickness_gradient_nm_per_mm"]
sys.exit(0 if all(abs(g[k] - c[k]) <= 1e-4 * abs(c[k]) for k in keys) else 1)
PY
# render: the film's coverage (alpha over no background) grows as the surface stretches.
expect 0 "wrote 2 frames" -- "$BUBBLE" render "$SCRATCH/stretch.gltf" --resolution 16 --frames 2 --steps-per-frame 60 --prewarm 0 --size 96x64 --background none --out "$SCRATCH/render_%d.png"
coverage() { oiiotool "$1" --printstats 2>&1 | awk '/Stats Avg/ { print $6 }'; }
check "the rendered film stretches with its surface" python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if b > 1.3 * a else 1)" "$(coverage "$SCRATCH/render_0.png")" "$(coverage "$SCRATCH/render_1.png")"
# view (under Xvfb where there is one): the film's coverage after a second (60 frames of a
# step) grows with the pose, against its first frame under the same framing.
if command -v xvfb-run >/dev/null; then
    for frames in 60 1; do
        expect 0 "saved" -- xvfb-run -a -s "-screen 0 640x480x24" "$BUBBLE" view "$SCRATCH/stretch.gltf" --resolution 16 --frames "$frames" --size 160x120 --background none --screenshot "$SCRATCH/view_$frames.png"
    done
    check "the viewer plays the animation" python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if a > 1.3 * b else 1)" "$(coverage "$SCRATCH/view_60.png")" "$(coverage "$SCRATCH/view_1.png")"
fi
# export: each frame its own mesh, as tall as the pose at its time.
expect 0 '"frames": 2' -- "$BUBBLE" export "$SCRATCH/stretch.gltf" --resolution 16 --frames 2 --steps-per-frame 60 --prewarm 0 --tessellation 4 --out "$SCRATCH/frame_%d.glb"
check "each exported frame has the surface's pose at its time" python3 - "$SCRATCH/frame_0.glb" "$SCRATCH/frame_1.glb" <<'PY'
import json, struct, sys
def height(path):
    data = open(path, "rb").read()
    doc = json.loads(data[20:20 + struct.unpack_from("<I", data, 12)[0]])
    position = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
    return position["max"][1] - position["min"][1]
sys.exit(0 if abs(height(sys.argv[2]) / height(sys.argv[1]) - 2) < 1e-3 else 1)
PY
finish
