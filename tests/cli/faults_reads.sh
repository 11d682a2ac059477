#!/usr/bin/env bash
# What bubble reads (issue 35): one file rule for every file (a regular file within a size
# limit, a scene's files inside its folder), bounded parsing, indices and scene keys checked
# as the flags are, and the device's limits checked before the work.
source "$(dirname "$0")/faults_common.sh"

# hdr FILE WIDTH HEIGHT [R G B]: an uncompressed Radiance image of one colour (RGBE bytes).
hdr() {
    /usr/bin/env python3 - "$@" <<'PYEOF'
import sys
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rgbe = bytes(int(v) for v in sys.argv[4:8]) if len(sys.argv) > 4 else bytes([128, 128, 128, 129])
with open(path, "wb") as f:
    f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (h, w))
    if w * h < 1 << 20:
        f.write(rgbe * (w * h))
PYEOF
}
render16=("$BUBBLE" render --size 16x16 --resolution 16 --prewarm 0)

# 1. The scene's environment image obeys the scene folder's rule, as its buffers do; every
#    file read is a regular file (no directory, device or pipe: no hang) within a limit.
mkdir -p "$SCRATCH/a/b/scene/sub"
hdr "$SCRATCH/a/outside.hdr" 8 4
hdr "$SCRATCH/a/b/scene/inside.hdr" 8 4
mkfifo "$SCRATCH/fifo" "$SCRATCH/a/b/scene/fifo.hdr"
ln -s ../../outside.hdr "$SCRATCH/a/b/scene/link.hdr"
ln -s /dev/zero "$SCRATCH/a/b/scene/zero.hdr"
environment_scene() { # environment_scene NAME URI: the cube in a/b/scene with that environment
    scene "a/b/scene/$1.gltf" "d['scenes'][0].setdefault('extras', {})['bubble'] = {'environment': '$2'}"
}
environment_scene up ../../outside.hdr
environment_scene absolute "$SCRATCH/a/outside.hdr"
environment_scene through_sub sub/../../../outside.hdr
environment_scene link link.hdr
environment_scene passwd ../../../etc/passwd
environment_scene zero zero.hdr
for name in up absolute through_sub link passwd zero; do
    expect 2 "$name.gltf: scene.extras.bubble.environment: '.*' lies outside the scene's folder .*--allow-outside-uris" -- \
        "${render16[@]}" "$SCRATCH/a/b/scene/$name.gltf" --out "$SCRATCH/$name.png"
    check "no frame from the refused $name.gltf" test ! -e "$SCRATCH/$name.png"
done
# Every command that reads the scene applies it, reading the image or not.
expect 2 "up.gltf: .*lies outside the scene's folder" -- "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/a/b/scene/up.gltf"
expect 0 "" -- "${render16[@]}" "$SCRATCH/a/b/scene/up.gltf" --allow-outside-uris --out "$SCRATCH/up.png"
environment_scene inside inside.hdr
expect 0 "" -- "${render16[@]}" "$SCRATCH/a/b/scene/inside.gltf" --out "$SCRATCH/inside.png"
environment_scene pipe fifo.hdr
expect 2 "fifo.hdr: is not a regular file \(a device or a pipe\?\), not an environment image" -- \
    "${render16[@]}" "$SCRATCH/a/b/scene/pipe.gltf" --out "$SCRATCH/pipe.png"
# Files named on the command line: not bound to a folder, but regular files all the same.
mkdir -p "$SCRATCH/folder.hdr"
for file in /dev/zero "$SCRATCH/fifo"; do
    expect 2 "$file: is not a regular file \(a device or a pipe\?\), not an environment image" -- \
        "${render16[@]}" --environment "$file" --out "$SCRATCH/env.png"
    expect 2 "$file: is not a regular file \(a device or a pipe\?\), not a checkpoint" -- \
        "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$file"
    expect 2 "^bubble: error: --illuminant: $file: is not a regular file \(a device or a pipe\?\), not an SPD file" -- \
        "$BUBBLE" film rgb --thickness-nm 500 --cos-theta 1 --illuminant "$file"
    expect 2 "$file: is not a regular file \(a device or a pipe\?\), not a glTF file" -- \
        "$BUBBLE" mesh "$file"
done
expect 2 "folder.hdr: is a directory, not an environment image" -- "${render16[@]}" --environment "$SCRATCH/folder.hdr" --out "$SCRATCH/env.png"
expect 2 "folder.hdr: is a directory, not a checkpoint" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/folder.hdr"
expect 2 "--illuminant: .*folder.hdr: is a directory, not an SPD file" -- \
    "$BUBBLE" film rgb --thickness-nm 500 --cos-theta 1 --illuminant "$SCRATCH/folder.hdr"
# The CIE data: a missing folder is named as such, not blamed on a flag that was not given.
expect 2 "^bubble: error: $SCRATCH/none/illuminant: the CIE data folder does not exist, so illuminant 'D65' cannot be read" -- \
    env BUBBLE_COLORD_DIR="$SCRATCH/none" "$BUBBLE" film rgb --thickness-nm 500 --cos-theta 1
mkdir -p "$SCRATCH/colord_folder/illuminant/CIE-D65.sp" "$SCRATCH/colord_pipe/cmf"
expect 2 "^bubble: error: $SCRATCH/colord_folder/illuminant/CIE-D65.sp: is a directory, not a CGATS spectral data file" -- \
    env BUBBLE_COLORD_DIR="$SCRATCH/colord_folder" "$BUBBLE" film rgb --thickness-nm 500 --cos-theta 1
cp -r "${BUBBLE_COLORD_DIR:-/usr/share/colord}/illuminant" "$SCRATCH/colord_pipe/"
mkfifo "$SCRATCH/colord_pipe/cmf/CIE1931-2deg-XYZ.cmf"
expect 2 "^bubble: error: $SCRATCH/colord_pipe/cmf/CIE1931-2deg-XYZ.cmf: is not a regular file" -- \
    env BUBBLE_COLORD_DIR="$SCRATCH/colord_pipe" "$BUBBLE" film rgb --thickness-nm 500 --cos-theta 1
# The scene itself, and a pipe as the scene.
expect 2 "fifo: is not a regular file \(a device or a pipe\?\), not a glTF file" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/fifo"

# 2. JSON nested 20,000 deep: refused before anything recurses, on every command that reads
#    a scene (was: SIGSEGV). The broken glTF set (and so the fuzz corpus) holds more.
python3 "$(dirname "$0")/make_broken_gltf.py" "$SCENES" "$SCRATCH/broken" >/dev/null
deep=$SCRATCH/broken/deep_extras.gltf
for command in "mesh" "simulate --steps 1 --resolution 16" "render --size 16x16 --resolution 16 --prewarm 0 --out $SCRATCH/deep.png" \
               "export --resolution 16 --out $SCRATCH/deep.glb"; do
    expect 2 "deep_extras.gltf: the JSON nests arrays and objects deeper than 64 levels" -- $BUBBLE $command "$deep"
done
expect 2 "deep_brackets.gltf: the JSON nests arrays and objects deeper than 64 levels" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/broken/deep_brackets.gltf"

# 3. Indices are whole numbers tinygltf's int holds, named by their JSON path (was: 2^32 read
#    index 0, 2^32 + 1 was "default scene 1").
expect 2 "index_wraps_position.gltf: meshes\[0\]\.primitives\[0\]\.attributes\.POSITION: index 4294967296 is out of range" -- \
    "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/broken/index_wraps_position.gltf"
expect 2 "scene_index_2_32_1.gltf: scene: index 4294967297 is out of range" -- \
    "$BUBBLE" render --size 16x16 --resolution 16 "$SCRATCH/broken/scene_index_2_32_1.gltf"
expect 2 "scene_index_negative.gltf: scene: index -2 is negative" -- "$BUBBLE" mesh "$SCRATCH/broken/scene_index_negative.gltf"

# 4. Scene keys go through the flags' range table: the camera as --fov and --camera-position,
#    a node's camera that exists, and keys of the wrong type or beyond the range refused.
with_camera='d["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.01}}]; d["nodes"].append({"camera": 0, "translation": [0, 0, 5]}); d["scenes"][0]["nodes"].append(1)'
scene yfov.gltf "$with_camera; d['cameras'][0]['perspective']['yfov'] = 1e-30"
expect 2 "yfov.gltf: cameras\[0\]\.perspective\.yfov: 1e-30 rad: .* is outside \[1, 170\] degrees \(as --fov\)" -- \
    "${render16[@]}" "$SCRATCH/yfov.gltf" --out "$SCRATCH/yfov.png"
scene far_camera.gltf "$with_camera; d['nodes'][1]['translation'] = [1e30, 0, 5]"
expect 2 "far_camera.gltf: nodes\[1\]: the camera's position x = 1e\+30 is outside \[-1e\+06, 1e\+06\] scene units" -- \
    "${render16[@]}" "$SCRATCH/far_camera.gltf" --out "$SCRATCH/far.png"
scene no_camera.gltf "$with_camera; d['nodes'][1]['camera'] = 5"
expect 2 "no_camera.gltf: nodes\[1\]: camera 5 does not exist \(1 cameras\)" -- "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/no_camera.gltf"
scene good_camera.gltf "$with_camera"
expect 0 "" -- "${render16[@]}" "$SCRATCH/good_camera.gltf" --out "$SCRATCH/good_camera.png"
for key in resolution viscosity burst_at seed droplets; do
    scene "empty_$key.gltf" "d['scenes'][0]['extras'] = {'bubble': {'$key': {}}}"
    expect 2 "empty_$key.gltf: scene.extras.bubble.$key: must be .*, not \{\}|empty_$key.gltf: scene.extras.bubble.$key: must be \[x, y, z\]" -- \
        "$BUBBLE" simulate --steps 1 "$SCRATCH/empty_$key.gltf"
done
scene big_seed.gltf "d['scenes'][0]['extras'] = {'bubble': {'seed': 2**63}}"
expect 2 "big_seed.gltf: scene.extras.bubble.seed: 9.223372036854776e\+18 is outside \[0, 9e\+15\]" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/big_seed.gltf"
scene good_seed.gltf "d['scenes'][0]['extras'] = {'bubble': {'seed': 9 * 10**15}}"
expect 0 '"seed": 9000000000000000' -- "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/good_seed.gltf"

# 5. The environment image: its header's size against --max-memory-gb before anything is
#    allocated (was: std::bad_alloc, exit 1); FLT_MAX is finite (was: zeroed as non-finite); a
#    black image gives --sun-from-environment nothing: bad input, exit 2 (was 1).
hdr "$SCRATCH/huge.hdr" 200000 100000
expect 2 "huge.hdr: the environment image is 200000x100000 pixels: decoding it would need about 480.0 GB, over the limit of 8 GB \(--max-memory-gb\)" -- \
    "${render16[@]}" --environment "$SCRATCH/huge.hdr" --out "$SCRATCH/huge.png"
pfm() { # pfm FILE FIRST_PIXEL_RED: an 8x4 float image (Portable Float Map), grey but its first pixel
    python3 -c 'import struct, sys; px = [float(sys.argv[2]), 0, 0] + [0.5] * 93; open(sys.argv[1], "wb").write(b"PF\n8 4\n-1.0\n" + struct.pack("<96f", *px))' "$@"
}
pfm "$SCRATCH/flt_max.pfm" 3.4028234663852886e38
pfm "$SCRATCH/nan.pfm" nan
output=$("${render16[@]}" --environment "$SCRATCH/flt_max.pfm" --out "$SCRATCH/flt_max.png" 2>&1)
check "FLT_MAX environment pixels are finite: no warning, a frame" bash -c '[[ -s $1 ]] && ! grep -q "non-finite" <<<"$2"' _ "$SCRATCH/flt_max.png" "$output"
expect 0 "nan.pfm: 1 non-finite and 0 negative values in the environment set to 0" -- \
    "${render16[@]}" --environment "$SCRATCH/nan.pfm" --out "$SCRATCH/nan.png"
hdr "$SCRATCH/black.hdr" 8 4 0 0 0 0
expect 2 "^bubble: error: --sun-from-environment: .*black.hdr: the environment image is black" -- \
    "${render16[@]}" --environment "$SCRATCH/black.hdr" --sun-from-environment --out "$SCRATCH/black.png"
expect 2 "^bubble: error: --illuminant: /dev/zero: is not a regular file" -- \
    "$BUBBLE" film rgb --thickness-nm 500 --cos-theta 1 --illuminant /dev/zero

# A checkpoint of the other model says so (was: a viscosity difference, the model's default).
"$BUBBLE" simulate --steps 1 --resolution 16 --save-state "$SCRATCH/chemomechanical.bin" >/dev/null 2>&1
expect 2 "chemomechanical.bin: checkpoint was written with --model chemomechanical, this run has --model stam" -- \
    "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/chemomechanical.bin" --model stam

# 6. The tessellation checked against the device before the work, as the flow's limits are,
#    naming the limit and the largest tessellation that fits (was: a validation error).
expect 2 "the surface on 60 patches at --tessellation 256 needs maxStorageBufferRange of 190221120; .* has [0-9]+ \(--tessellation [0-9]+ fits\)" -- \
    "$BUBBLE" mesh "$SCENES/icosahedron.gltf" --tessellation 256 --obj "$SCRATCH/icosahedron.obj"
check "no OBJ from the refused tessellation" test ! -e "$SCRATCH/icosahedron.obj"
python3 - "$SCRATCH/grid.gltf" <<'PYEOF'
import base64, json, struct, sys
n = 100  # 10,000 quads
pos = b"".join(struct.pack("<3f", i / n, j / n, 0) for j in range(n + 1) for i in range(n + 1))
idx = b"".join(struct.pack("<6I", a, a + 1, a + n + 2, a, a + n + 2, a + n + 1) for a in (j * (n + 1) + i for j in range(n) for i in range(n)))
data = "data:application/octet-stream;base64," + base64.b64encode(pos + idx).decode()
json.dump({"asset": {"version": "2.0"}, "buffers": [{"uri": data, "byteLength": len(pos) + len(idx)}],
           "bufferViews": [{"buffer": 0, "byteLength": len(pos)}, {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": (n + 1) ** 2, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                         {"bufferView": 1, "componentType": 5125, "count": 6 * n * n, "type": "SCALAR"}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]},
          open(sys.argv[1], "w"))
PYEOF
expect 2 "at --tessellation 32 needs max[A-Za-z]+(\[0\])? of [0-9]+; .* \(--tessellation [0-9]+ fits\)" -- \
    "${render16[@]}" "$SCRATCH/grid.gltf" --tessellation 32 --out "$SCRATCH/grid.png"
check "no frame from the refused tessellation" test ! -e "$SCRATCH/grid.png"

finish
