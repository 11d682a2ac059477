#!/usr/bin/env bash
# A bubble's own shape (--shape-dynamics): a squashed sphere let go rings at Lamb's n = 2
# frequency and keeps its volume, the flow's cells and film follow the shape, a checkpoint
# resumes to the same bytes, a poke pushes it in; open films, animated meshes and settings
# without it are refused.
set -u
BUBBLE=${1:?usage: shape_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCENES=${2:?usage: shape_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

python3 "$(dirname "$0")/make_sphere_gltf.py" 8 6 "$SCRATCH/sphere.gltf"
# A 4 cm sphere (its limit surface a little smaller), 0.2 s in steps of 4 ms: about three periods.
SIM=("$BUBBLE" simulate "$SCRATCH/sphere.gltf" --resolution 16 --metres-per-unit 0.04 --dt 0.004 --shape-dynamics on)
expect 0 '"shape_dynamics": true' -- "${SIM[@]}" --squash 0.8 --steps 50 --stats "$SCRATCH/ring.json" --dump-cells "$SCRATCH/cells.csv"
check "the squashed sphere rings at Lamb's n = 2 frequency, its air's volume kept, the cells on its shape" \
    python3 - "$SCRATCH/ring.json" "$SCRATCH/cells.csv" <<'PY'
import csv, json, math, sys
s = json.load(open(sys.argv[1]))
R, sigma, h = s["shape_radius_m"], s["shape_surface_tension_n_per_m"], s["thickness_mean_nm"] * 1e-9
# Lamb: omega^2 = 2 sigma (n - 1)(n + 2) / (R^2 [rho_air R (2n + 1) / (n (n + 1)) + rho_w h]), n = 2.
omega = math.sqrt(2 * sigma * 4 / (R * R * (1.184 * R * 5 / 6 + 1000 * h)))
half_period = math.pi / omega
assert s["shape_height_min_m"] < 0.85 * 2 * R, s  # started squashed
assert s["shape_height_max_m"] > 1.05 * 2 * R, s  # overshot past round
assert abs(s["shape_first_peak_s"] / half_period - 1) < 0.1, (s["shape_first_peak_s"], half_period)
assert abs(s["shape_volume_end_m3"] / s["shape_volume_start_m3"] - 1) < 1e-9, s
# What the flow's surface encloses (its cells, the limit surface of a coarse cage) follows.
assert abs(s["shape_surface_volume_m3"] / s["shape_volume_start_m3"] - 1) < 5e-3, s
# The film's liquid and surfactant ride on the moving surface (each cell keeps h and G times its area).
assert abs(s["volume_end"] / s["volume_start"] - 1) < 1e-6, (s["volume_end"], s["volume_start"])
assert abs(s["surfactant_end"] / s["surfactant_start"] - 1) < 1e-6, (s["surfactant_end"], s["surfactant_start"])
ys = [float(r["y"]) for r in csv.DictReader(open(sys.argv[2]))]
assert abs((max(ys) - min(ys)) / s["shape_height_m"] - 1) < 0.05, (max(ys) - min(ys), s["shape_height_m"])
PY

# Resuming from a checkpoint halfway makes the same checkpoint at the end, byte for byte.
expect 0 '"steps": 10' -- "${SIM[@]}" --squash 0.8 --steps 10 --save-state "$SCRATCH/whole.bin"
expect 0 '"steps": 5' -- "${SIM[@]}" --squash 0.8 --steps 5 --save-state "$SCRATCH/half.bin"
expect 0 '"steps": 5' -- "${SIM[@]}" --squash 0.8 --steps 5 --load-state "$SCRATCH/half.bin" --save-state "$SCRATCH/resumed.bin"
check "the resumed checkpoint is the same bytes" cmp -s "$SCRATCH/whole.bin" "$SCRATCH/resumed.bin"
expect 2 "half.bin: checkpoint was written with shape dynamics on, this run has it off" -- "$BUBBLE" simulate "$SCRATCH/sphere.gltf" \
    --resolution 16 --metres-per-unit 0.04 --dt 0.004 --steps 1 --load-state "$SCRATCH/half.bin"

# A poke at the top pushes it in there (the coarse sphere's limit surface is not round: it rings
# by itself too).
expect 0 '"shape_dynamics": true' -- "${SIM[@]}" --poke 0,2,0,0.3 --steps 5 --stats "$SCRATCH/poke.json"
expect 0 '"shape_dynamics": true' -- "${SIM[@]}" --steps 5 --stats "$SCRATCH/still.json"
check "poked at the top, it is lower than unpoked" python3 - "$SCRATCH/poke.json" "$SCRATCH/still.json" <<'PY'
import json, sys
poke, still = (json.load(open(p)) for p in sys.argv[1:3])
assert poke["shape_height_m"] < still["shape_height_m"] - 3e-4, (poke["shape_height_m"], still["shape_height_m"])
PY

# The scene's key turns it on; the flag over it turns it off.
python3 - "$SCRATCH/sphere.gltf" "$SCRATCH/keyed.gltf" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.setdefault("scenes", [{"nodes": [0]}])[0]["extras"] = {"bubble": {"shape_dynamics": True, "metres_per_unit": 0.04}}
json.dump(d, open(sys.argv[2], "w"))
PY
expect 0 '"shape_dynamics": true' -- "$BUBBLE" simulate "$SCRATCH/keyed.gltf" --resolution 16 --steps 2 --squash 0.9
expect 2 "error: --squash: moves the bubble's own shape: needs --shape-dynamics on" -- "$BUBBLE" simulate "$SCRATCH/keyed.gltf" \
    --resolution 16 --steps 2 --squash 0.9 --shape-dynamics off
expect 0 '"shape_dynamics": false' -- "$BUBBLE" simulate "$SCRATCH/sphere.gltf" --resolution 16 --steps 1

# Refused: an open film, an animated mesh, settings without shape dynamics, values out of range.
python3 "$(dirname "$0")/make_animated_gltf.py" "$SCENES" "$SCRATCH/stretch.gltf"
expect 2 "error: --shape-dynamics: the scene's animation moves its meshes already: give --animation none" -- "$BUBBLE" simulate \
    "$SCRATCH/stretch.gltf" --resolution 16 --steps 1 --shape-dynamics on
expect 0 '"shape_dynamics": true' -- "$BUBBLE" simulate "$SCRATCH/stretch.gltf" --resolution 16 --steps 1 --shape-dynamics on --animation none
expect 2 "ring_film.gltf: shape dynamics: the film is open \([0-9]+ boundary edges\)" -- "$BUBBLE" simulate "$SCENES/ring_film.gltf" \
    --resolution 16 --steps 1 --shape-dynamics on
expect 2 "error: --poke: moves the bubble's own shape" -- "$BUBBLE" simulate "$SCRATCH/sphere.gltf" --resolution 16 --steps 1 --poke 0,1,0,1
expect 2 "error: --shape-dynamics: 'yes' is not on or off" -- "${SIM[@]}" --steps 1 --shape-dynamics yes
expect 2 "error: --squash: 3 is outside \[0.7, 1.4\]" -- "${SIM[@]}" --steps 1 --squash 3
expect 2 "error: --poke: '0,1,0' is not X,Y,Z,SPEED" -- "${SIM[@]}" --steps 1 --poke 0,1,0
expect 2 "error: --poke: its speed 30 is outside \[-10, 10\] m/s" -- "${SIM[@]}" --steps 1 --poke 0,1,0,30
python3 - "$SCRATCH/sphere.gltf" "$SCRATCH/bad_key.gltf" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.setdefault("scenes", [{"nodes": [0]}])[0]["extras"] = {"bubble": {"shape_dynamics": "on"}}
json.dump(d, open(sys.argv[2], "w"))
PY
expect 2 "scene.extras.bubble.shape_dynamics: must be true or false" -- "$BUBBLE" simulate "$SCRATCH/bad_key.gltf" --resolution 16 --steps 1
# The seed's cube: eight control points hold no deformation; a squash says so rather than doing nothing in silence.
expect 0 "warning: --shape-dynamics: the film's cage has too few control points to hold any deformation" -- "$BUBBLE" simulate "$SCENES/cube.gltf" --shape-dynamics on --squash 0.7 --resolution 16 --steps 1
# A closed film that is not a sphere's topology: its shape is no radius about a centre.
expect 2 "torus.gltf: shape dynamics: the film is closed but not a sphere's topology \(Euler characteristic 0" -- "$BUBBLE" simulate "$SCENES/torus.gltf" --shape-dynamics on --resolution 16 --steps 1
finish
