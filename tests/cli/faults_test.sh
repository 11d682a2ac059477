#!/usr/bin/env bash
# The faults found by trying to break `bubble`, each on the real binary: exit status, message,
# and that no output file was damaged or left half-written.
source "$(dirname "$0")/faults_common.sh"

# 1. Degenerate geometry is bad input found at load, on every command (was: abort, exit 134).
python3 "$(dirname "$0")/make_broken_gltf.py" "$SCENES" "$SCRATCH/broken" >/dev/null
collinear=$SCRATCH/broken/collinear.gltf
for command in "simulate --steps 1 --resolution 16" "simulate --steps 1 --resolution 16 --cpu" "render --size 16x16"; do
    expect 2 "collinear.gltf: face 0 .* has no area" -- $BUBBLE $command "$collinear"
done

# 2. A scene index out of range (was: segfault, or std::bad_alloc).
expect 2 "default scene 1000000 does not exist" -- "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/broken/huge_scene_index.gltf"
expect 2 "default scene 4 does not exist" -- "$BUBBLE" render --size 16x16 "$SCRATCH/broken/bad_scene.gltf"

# 3. A full disk: the write fails, the earlier file stays whole, no temporary file is left.
mkdir -p "$SCRATCH/full"
"$BUBBLE" render --size 320x240 --prewarm 1 --out "$SCRATCH/full/frame.png" >/dev/null 2>&1
cp "$SCRATCH/full/frame.png" "$SCRATCH/good.png"
expect 1 "frame.png: cannot write: File too large" -- bash -c "ulimit -f 8; '$BUBBLE' render --size 320x240 --prewarm 3 --out '$SCRATCH/full/frame.png'"
check "the earlier frame is intact" cmp -s "$SCRATCH/full/frame.png" "$SCRATCH/good.png"
expect 1 "big.exr: cannot write" -- bash -c "ulimit -f 8; '$BUBBLE' render --size 320x240 --prewarm 1 --out '$SCRATCH/full/big.exr'"
check "no half-written EXR" test ! -e "$SCRATCH/full/big.exr"
expect 1 "state.bin: cannot write" -- bash -c "ulimit -f 16; '$BUBBLE' simulate --steps 1 --resolution 32 --save-state '$SCRATCH/full/state.bin'"
check "no half-written checkpoint" test ! -e "$SCRATCH/full/state.bin"
expect 1 "cube.obj: cannot write" -- bash -c "ulimit -f 16; '$BUBBLE' mesh '$SCENES/cube.gltf' --tessellation 32 --obj '$SCRATCH/full/cube.obj'"
check "no half-written OBJ" test ! -e "$SCRATCH/full/cube.obj"
check "no temporary files left" no_temporaries "$SCRATCH/full"

# 4. Checkpoints: every byte checked, every header value in range, the scene and settings compared.
"$BUBBLE" simulate --steps 3 --resolution 16 --save-state "$SCRATCH/good.bin" >/dev/null 2>&1
edit_checkpoint() { # edit_checkpoint OUT 'python on bytearray b' [resum]: a copy of good.bin, changed
    /usr/bin/env python3 - "$SCRATCH/good.bin" "$SCRATCH/$1" "$2" "${3:-}" <<'EOF'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
exec(sys.argv[3])
if sys.argv[4]:  # a valid checksum over the edited file: what a bug, not a flipped bit, would write
    struct.pack_into("<Q", b, 224, 0)  # the header's file_checksum
    h = 1469598103934665603
    for x in b:
        h = ((h ^ x) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    struct.pack_into("<Q", b, 224, h)
open(sys.argv[2], "wb").write(b)
EOF
}
edit_checkpoint flipped_header.bin 'b[55] ^= 0x01'  # one bit of the film volume
expect 2 "flipped_header.bin: checkpoint checksum does not match" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/flipped_header.bin"
edit_checkpoint nan_time.bin 'struct.pack_into("<d", b, 40, float("nan"))' resum
expect 2 "checkpoint time nan s is not a valid time" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/nan_time.bin"
edit_checkpoint many_steps.bin 'struct.pack_into("<Q", b, 32, 2**64 - 1)' resum
expect 2 "step count 18446744073709551615 is out of range" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/many_steps.bin"
edit_checkpoint other_fields.bin 'b[72] ^= 0x01' resum  # the field table's fingerprint
expect 2 "other_fields.bin: checkpoint holds other state fields" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/other_fields.bin"
edit_checkpoint few_coefficients.bin 'struct.pack_into("<Q", b, 216, 5)' resum  # the coarser levels' coefficient count
expect 2 "few_coefficients.bin: checkpoint has trailing bytes" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/few_coefficients.bin"
edit_checkpoint zero_volume.bin 'struct.pack_into("<d", b, 48, 0.0)' resum
expect 2 "film volume 0 is not a positive volume" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/zero_volume.bin"
scene scaled.gltf 'd["nodes"][0]["scale"] = [2.0, 2.0, 2.0]'
expect 2 "good.bin: checkpoint was written for other geometry" -- "$BUBBLE" simulate "$SCRATCH/scaled.gltf" --steps 1 --resolution 16 --load-state "$SCRATCH/good.bin"
expect 2 "checkpoint was written with --viscosity 0.0001, this run has 0.001" -- "$BUBBLE" simulate --steps 1 --resolution 16 --viscosity 0.001 --load-state "$SCRATCH/good.bin"
expect 0 '"steps_total": 4' -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/good.bin"

# 5. An HDR environment with a sun above the half-float maximum gives no NaN or Inf pixels.
oiiotool --pattern constant:color=0.5,0.6,0.9 128x64 3 --box:color=200000,180000,150000:fill=1 60,10,66,16 -d float \
    -o "$SCRATCH/sun.exr" >/dev/null 2>&1
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 160x90 --prewarm 2 --environment "$SCRATCH/sun.exr" --out "$SCRATCH/sun_frame.exr"
check "no NaN or Inf in the EXR frame" bash -c "oiiotool --stats '$SCRATCH/sun_frame.exr' | grep -E 'NanCount|InfCount' | grep -qvE ': (0 )+\$' && exit 1 || exit 0"
oiiotool --pattern constant:color=0.5,0.5,0.5 64x32 3 --box:color=nan,nan,nan:fill=1 4,4,8,8 -d float -o "$SCRATCH/nan_env.exr" >/dev/null 2>&1
expect 0 "nan_env.exr: [0-9]+ non-finite and [0-9]+ negative values in the environment set to 0" -- \
    "$BUBBLE" render --size 32x16 --prewarm 0 --environment "$SCRATCH/nan_env.exr" --out "$SCRATCH/nan_env_frame.png"

# 6. The pressure solve at high valence: finite, converged (was: 28,088 non-finite values at 16).
expect 0 '"nonfinite": 0' -- "$BUBBLE" simulate "$SCRATCH/broken/valence_16.gltf" --steps 20 --resolution 16
expect 0 '"nonfinite": 0' -- "$BUBBLE" simulate "$SCRATCH/broken/valence_32.gltf" --steps 10 --resolution 16 --cpu

# 7. Film thicker than the colour table is a warning, and a key of the stats.
scene thick.gltf 'd["scenes"][0]["extras"] = {"bubble": {"thickness_min_nm": 2800, "thickness_max_nm": 5000}}'
expect 0 "warning: .*% of the film is thicker than the colour table's 3000 nm" -- "$BUBBLE" simulate "$SCRATCH/thick.gltf" --steps 2 --resolution 16
expect 0 '"thickness_above_table_fraction": (0\.[0-9]|1\.0)' -- "$BUBBLE" simulate "$SCRATCH/thick.gltf" --steps 2 --resolution 16

# 8. Values outside their range are refused before any work, flags and scene keys alike.
expect 2 "--exposure: nan is outside \[0.001, 1000\]" -- "$BUBBLE" render --exposure nan
expect 2 "--exposure: 1e\+30 is outside" -- "$BUBBLE" render --exposure 1e30
expect 2 "--exposure: -1 is outside" -- "$BUBBLE" render --exposure -1
expect 2 "--orbit: nan is outside" -- "$BUBBLE" render --orbit nan
expect 2 "--viscosity: 1e\+300 is outside \[0, 0.01\] m\^2/s" -- "$BUBBLE" simulate --steps 1 --viscosity 1e300
expect 2 "--seed: 1.5 is not a whole number" -- "$BUBBLE" render --seed 1.5
scene camera_scale.gltf 'd["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]; d["nodes"].append({"camera": 0, "scale": [0, 0, 0]}); d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)'
expect 2 "nodes\[1\]: the camera's transform has no view direction" -- "$BUBBLE" render --size 16x16 "$SCRATCH/camera_scale.gltf"
scene camera_fov.gltf 'd["cameras"] = [{"type": "perspective", "perspective": {"yfov": 3.12, "znear": 0.1}}]; d["nodes"].append({"camera": 0}); d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)'
expect 2 "cameras\[0\]\.perspective\.yfov: 3\.12 rad: .* is outside \[1, 170\] degrees" -- "$BUBBLE" render --size 16x16 "$SCRATCH/camera_fov.gltf"
scene sun.gltf 'd["extensionsUsed"] = ["KHR_lights_punctual"]; d["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": -3}]}}; d["nodes"].append({"extensions": {"KHR_lights_punctual": {"light": 0}}}); d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)'
expect 2 "lights\[0\]: intensity -3.* is outside \[0, 1e6\]" -- "$BUBBLE" render --size 16x16 "$SCRATCH/sun.gltf"
scene swapped.gltf 'd["scenes"][0]["extras"] = {"bubble": {"thickness_min_nm": 500, "thickness_max_nm": 100}}'
expect 2 "thickness_min_nm 500.* is above thickness_max_nm 100" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/swapped.gltf"
scene seed.gltf 'd["scenes"][0]["extras"] = {"bubble": {"seed": 1.5}}'
expect 2 "scene.extras.bubble.seed: 1.5 is not a whole number" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/seed.gltf"
scene dt_null.gltf 'd["scenes"][0]["extras"] = {"bubble": {"dt": None}}'
expect 2 "scene.extras.bubble.dt: is null" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/dt_null.gltf"
scene burst_at.gltf 'd["scenes"][0]["extras"] = {"bubble": {"burst_at": [1, 2]}}'
expect 2 "scene.extras.bubble.burst_at: must be \[x, y, z\]" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/burst_at.gltf"
scene burst_slow.gltf 'd["scenes"][0]["extras"] = {"bubble": {"burst_at": [0, 1, 0], "burst_slowdown": 0.5}}'
expect 2 "scene.extras.bubble.burst_slowdown: 0.5 is outside" -- "$BUBBLE" render "$SCRATCH/burst_slow.gltf"
scene viscous.gltf 'd["scenes"][0]["extras"] = {"bubble": {"viscosity": 1e300}}'
expect 2 "scene.extras.bubble.viscosity: 1e\+300 is outside \[0, 0.01\] m\^2/s" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/viscous.gltf"
expect 2 "extensionsRequired: bubble does not support the required extension" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/broken/draco_required.gltf"
expect 2 "tiny_scale.gltf: the mesh is .* scene units across" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/broken/tiny_scale.gltf"
expect 2 "huge_scale.gltf: the mesh is .* scene units across" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/broken/huge_scale.gltf"

# 9. Work and memory estimated up front.
expect 2 "--thickness-nm: .* gives more than a million values" -- "$BUBBLE" film rgb --thickness-nm 0:2000000:1 --cos-theta 1
expect 2 "the lists make 1e\+08 rows, over the limit of 10000000 \(raise it with --max-rows\)" -- \
    "$BUBBLE" film rgb --thickness-nm 0:999.99:0.001 --cos-theta "$(seq -s, 0 0.01 0.99)"
expect 2 "/dev/zero: is not a regular file" -- "$BUBBLE" mesh /dev/zero
expect 2 "this run would need about 12.9 GB .*over the limit of 8 GB" -- "$BUBBLE" render --size 16384x16384
expect 2 "over the limit of 0.001 GB" -- "$BUBBLE" simulate --steps 1 --resolution 512 --max-memory-gb 0.001
/usr/bin/env python3 - "$SCRATCH/grid.gltf" <<'EOF'
# A 450 x 450 quad sheet (202,500 quads) as triangle pairs: too much at --tessellation 128.
import base64, json, struct, sys
n = 450
pos = b"".join(struct.pack("<3f", i / n, j / n, 0.0) for j in range(n + 1) for i in range(n + 1))
idx = bytearray()
for j in range(n):
    for i in range(n):
        a = j * (n + 1) + i
        idx += struct.pack("<6I", a, a + 1, a + n + 2, a, a + n + 2, a + n + 1)
data = pos + bytes(idx)
json.dump({"asset": {"version": "2.0"}, "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
           "bufferViews": [{"buffer": 0, "byteLength": len(pos)}, {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": (n + 1) ** 2, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                         {"bufferView": 1, "componentType": 5125, "count": 6 * n * n, "type": "SCALAR"}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]},
          open(sys.argv[1], "w"))
EOF
expect 2 "this run would need about .* GB .*tessellated surface" -- "$BUBBLE" mesh "$SCRATCH/grid.gltf" --tessellation 128 --obj "$SCRATCH/grid.obj"
check "no OBJ from a refused run" test ! -e "$SCRATCH/grid.obj"

# 10. Paths: a folder as the scene, URIs that leave the scene's folder.
expect 2 "bubble: error: $SCENES: is a directory, not a glTF file" -- "$BUBBLE" simulate --steps 1 "$SCENES"
expect 2 "uri_dot.gltf: not a readable glTF file: .* is a directory, not a file a glTF scene names" -- "$BUBBLE" simulate --steps 1 "$SCRATCH/broken/uri_dot.gltf"
expect 2 "lies outside the scene's folder" -- "$BUBBLE" render --size 16x16 "$SCRATCH/broken/uri_parent.gltf"
mkdir -p "$SCRATCH/inner/scene"
scene inner/scene/outside.gltf 'import base64; d["buffers"][0]["uri"] = "../cube.bin"; open(sys.argv[2].rsplit("/", 2)[0] + "/cube.bin", "wb").write(base64.b64decode(json.load(open(sys.argv[1]))["buffers"][0]["uri"].split(",", 1)[1]))'
expect 2 "outside.gltf: .*lies outside the scene's folder" -- "$BUBBLE" simulate --steps 1 --resolution 16 "$SCRATCH/inner/scene/outside.gltf"
expect 0 '"nonfinite": 0' -- "$BUBBLE" simulate --steps 1 --resolution 16 --allow-outside-uris "$SCRATCH/inner/scene/outside.gltf"

# 11. Output names checked before the work.
for out in a.jpg noextension "$SCRATCH"; do
    expect 2 "^bubble: error: --out: " -- "$BUBBLE" render --size 16x16 --out "$out"
done
expect 2 "--out: .*the frame number's width is at most 99 digits" -- "$BUBBLE" render --out "$SCRATCH/a%99999d.png"
expect 2 "--screenshot: '.*c.jpg' is not a .png or .exr file" -- "$BUBBLE" view --frames 1 --screenshot "$SCRATCH/c.jpg"
expect 2 "--frames: 0 is outside \[1, " -- "$BUBBLE" view --frames 0
expect 2 "--stats: .* is not a .json file" -- "$BUBBLE" simulate --steps 1 --stats "$SCRATCH/stats.txt"
expect 2 "--obj: .* is not a .obj file" -- "$BUBBLE" mesh "$SCENES/cube.gltf" --obj "$SCRATCH/cube.stl"
check "nothing written for refused names" test ! -e a.jpg -a ! -e "$SCRATCH/c.jpg" -a ! -e "$SCRATCH/stats.txt"

finish
