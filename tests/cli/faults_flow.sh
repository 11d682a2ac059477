#!/usr/bin/env bash
# The flow's bounds: meshes the solver cannot solve are refused at load (a vertex of too high a
# valence, a limit surface that folds over), and a step that leaves physical bounds is an error
# (exit 1) naming the step and the quantity, with no figures, trace or checkpoint written.
source "$(dirname "$0")/faults_common.sh"
make_mesh() { python3 "$(dirname "$0")/make_valence_gltf.py" "$@"; }

# 1. High valence: a disc of 64 or 128 quads and a fan of 1,000 triangles around one vertex
# (was: 1.9e12 J, non-finite by step 6, 2e-3 J in 3 steps, exit 0).
make_mesh disc 32 "$SCRATCH/disc32.gltf"
make_mesh disc 64 "$SCRATCH/disc64.gltf"
make_mesh disc 128 "$SCRATCH/disc128.gltf"
make_mesh fan 1000 "$SCRATCH/fan1000.gltf"
for solver in "" --cpu; do
    expect 2 "disc64.gltf: the vertex at \(0, 0, 0\) has 64 faces around it \(valence 64\); the flow is stable up to 32" -- \
        "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/disc64.gltf"
    expect 2 "disc128.gltf: the vertex at \(0, 0, 0\) has 128 faces around it" -- "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/disc128.gltf"
    expect 2 "fan1000.gltf: the vertex at \(0, 0, 0\) has 500 faces around it \(valence 500\)" -- \
        "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/fan1000.gltf"
    # The limit itself still runs, and stays bounded.
    expect 0 '"kinetic_energy": [0-9.e-]+,' -- "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/disc32.gltf"
done
expect 2 "disc64.gltf: the vertex .* \(valence 64\)" -- "$BUBBLE" render --size 16x16 --resolution 16 --prewarm 1 --out "$SCRATCH/disc.png" "$SCRATCH/disc64.gltf"
expect 2 "disc64.gltf: the vertex .* \(valence 64\)" -- "$BUBBLE" export --resolution 16 --frames 1 --prewarm 1 --out "$SCRATCH/disc.glb" "$SCRATCH/disc64.gltf"
check "no frame of a refused mesh" test ! -e "$SCRATCH/disc.png" -a ! -e "$SCRATCH/disc.glb"
# An n-gon's face point counts the same: a 40-gon becomes 40 quads around it.
make_mesh star 20 "$SCRATCH/polygon40.gltf" 1.0
expect 2 "polygon40.gltf: face 0 is an n-gon of 40 corners: its face point has as many quads around it \(valence 40\)" -- \
    "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/polygon40.gltf"

# 2. A star n-gon (valence 20) whose inner corners are too sharply concave: its limit surface
# folds over along the boundary there (was: 22.7 J in 10 steps, NaN by 60, exit 0). A milder
# star, still concave, and the regular polygon (inner corners at 0.9 and 1.0 of the radius)
# do not fold (at 0.6 the fold is a sliver a hundredth of a patch wide: refused too).
make_mesh star 10 "$SCRATCH/star.gltf"
make_mesh star 10 "$SCRATCH/mild_star.gltf" 0.9
make_mesh star 10 "$SCRATCH/polygon20.gltf" 1.0
for solver in "" --cpu; do
    expect 2 "star.gltf: the limit surface of face 0 \(patch [0-9]+\) folds over itself at its boundary" -- \
        "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/star.gltf"
    expect 0 '"kinetic_energy": [0-9.e-]+,' -- "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/mild_star.gltf"
    expect 0 '"kinetic_energy": [0-9.e-]+,' -- "$BUBBLE" simulate --steps 30 --resolution 16 $solver "$SCRATCH/polygon20.gltf"
done

# 3. A flow past its bounds is an error naming the step and the quantity: a checkpoint of the
# cube whose film moves at thousands of m/s (its checksum made valid).
"$BUBBLE" simulate --steps 3 --resolution 16 --save-state "$SCRATCH/good.bin" >/dev/null 2>&1
python3 - "$SCRATCH/good.bin" "$SCRATCH/fast.bin" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
for i in range(6 * 18 * 18):  # plane 0's u^1 in every cell (the header is 288 bytes)
    struct.pack_into("<f", b, 288 + 16 * i, 1e5)
struct.pack_into("<Q", b, 224, 0)
h = 1469598103934665603
for x in b:
    h = ((h ^ x) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
struct.pack_into("<Q", b, 224, h)
open(sys.argv[2], "wb").write(b)
PY
for solver in "" --cpu; do
    expect 1 "bubble: error: the flow diverged by step [0-9]+: its kinetic energy .* J is above .* J \(the film's mass at 340 m/s\)" -- \
        "$BUBBLE" simulate --steps 30 --resolution 16 $solver --load-state "$SCRATCH/fast.bin" --stats "$SCRATCH/stats.json" \
        --trace "$SCRATCH/trace.csv" --save-state "$SCRATCH/after.bin"
    check "no stats, trace or checkpoint of a diverged flow" test ! -e "$SCRATCH/stats.json" -a ! -e "$SCRATCH/trace.csv" -a ! -e "$SCRATCH/after.bin"
done
# render resumes it from a shot's checkpoint: no frame of it is written.
mkdir -p "$SCRATCH/shot"
cp "$SCRATCH/fast.bin" "$SCRATCH/shot/state_0001.bin"
expect 1 "the flow diverged by step [0-9]+: its kinetic energy" -- "$BUBBLE" render --frames 3 --size 16x16 --resolution 16 \
    --save-state-every 1 --state-pattern "$SCRATCH/shot/state_%04d.bin" --frame-range 1:2 --out "$SCRATCH/shot/frame_%04d.png"
check "no frame of a diverged flow" test ! -e "$SCRATCH/shot/frame_0001.png" -a ! -e "$SCRATCH/shot/frame_0002.png"

# 4. Legitimate runs stay inside the bounds: every scene, a burst, the extreme settings.
for gltf in "$SCENES"/*.gltf; do
    expect 0 '"kinetic_energy"' -- "$BUBBLE" simulate --steps 30 --resolution 16 "$gltf"
done
expect 0 '"burst_start_s": 0' -- "$BUBBLE" simulate --steps 30 --resolution 16 --burst-at 1,1,1
expect 0 '"kinetic_energy"' -- "$BUBBLE" simulate --steps 300 --resolution 16 --metres-per-unit 100 --gravity 100 --air-flow 2 --air-friction 0.001
expect 0 '"kinetic_energy"' -- "$BUBBLE" simulate --steps 100 --resolution 16 --thickness-nm 0:100000 --gravity 100 --dt 0.1

finish
