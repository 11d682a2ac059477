#!/usr/bin/env bash
# An animated base mesh (a morph target's weight animated): `bubble mesh` lists its animations
# and writes the limit surface posed at --time of --animation; bad names and times are refused.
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
finish
