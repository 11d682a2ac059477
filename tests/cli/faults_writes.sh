#!/usr/bin/env bash
# The second round's faults in what is written and in the run's settings, on the real binary:
# outputs on one path, lost standard output, values that mean nothing, clipping, shot timing.
source "$(dirname "$0")/faults_common.sh"
S=$SCRATCH
SIM=("$BUBBLE" simulate --steps 1 --resolution 16)

# 1. One registry of outputs: none on another output or on an input, before any work.
expect 2 "--trace '.*F.csv' and --dump-cells '.*F.csv' name the same file" -- "${SIM[@]}" --trace "$S/F.csv" --dump-cells "$S/F.csv"
expect 2 "--stats .* and --save-state .* name the same file" -- "${SIM[@]}" --stats "$S/s.json" --save-state "$S/sub/../s.json"
check "nothing was written" test ! -e "$S/s.json" -a ! -e "$S/F.csv"
ln -s "$S" "$S/again" # the same folder by another name
expect 2 "--trace .* and --dump-cells .* name the same file" -- "${SIM[@]}" --trace "$S/G.csv" --dump-cells "$S/again/G.csv"
expect 2 "--out .* and --state-pattern .* name the same file" -- \
    "$BUBBLE" render --size 16x16 --frames 2 --save-state-every 1 --state-pattern "$S/f_%04d.png" --out "$S/f_%04d.png"
expect 2 "--state-pattern .* name the same file .*s_12.bin" -- \
    "${SIM[@]}" --save-state-every 1 --state-pattern "$S/s_%d.bin" --save-state "$S/s_12.bin"
expect 2 "--out .* and --mesh-out .* name the same file" -- "$BUBBLE" export --frames 2 --out "$S/a_%d.glb" --mesh-out "$S/a_1.glb"
cp "$SCENES/cube.gltf" "$S/cube.gltf"
"$BUBBLE" export "$S/cube.gltf" --prewarm 0 --resolution 16 --tessellation 2 --out "$S/X.glb" >/dev/null 2>&1
cp "$S/X.glb" "$S/X_before.glb"
expect 2 "--out would overwrite the scene '.*X.glb'" -- "$BUBBLE" export "$S/X.glb" --out "$S/X.glb"
expect 2 "--mesh-out would overwrite the scene" -- "$BUBBLE" export "$S/X.glb" --mesh-out "$S/again/X.glb"
check "the input scene is intact" cmp -s "$S/X.glb" "$S/X_before.glb"
expect 0 '"steps": 1' -- "${SIM[@]}" --trace "$S/t.csv" --dump-cells "$S/d.csv" # distinct files still work
"${SIM[@]}" --save-state-every 1 --state-pattern "$S/k_%d.bin" --prewarm 0 >/dev/null 2>&1
expect 2 "--save-state would overwrite --load-state '.*k_1.bin'" -- "${SIM[@]}" --load-state "$S/k_1.bin" --save-state "$S/k_1.bin"
expect 0 '"checkpoints_written": 1' -- "${SIM[@]}" --load-state "$S/k_1.bin" --save-state-every 1 --state-pattern "$S/k_%d.bin" --prewarm 0

# 2. Standard output checked: a lost write is exit 1 with the reason.
expect 1 "error: standard output: No space left on device" -- bash -c "'$BUBBLE' simulate --steps 1 --resolution 16 >/dev/full"
expect 1 "error: standard output: Bad file descriptor" -- bash -c "'$BUBBLE' simulate --steps 1 --resolution 16 >&-"
expect 1 "error: standard output: No space left on device" -- bash -c "'$BUBBLE' --help >/dev/full"
expect 1 "error: standard output" -- bash -c "'$BUBBLE' info >&-"
expect 1 "error: standard output" -- bash -c "'$BUBBLE' mesh '$SCENES/cube.gltf' >/dev/full"
expect 1 "error: standard output: No space left on device" -- bash -c "'$BUBBLE' film rgb --thickness-nm 0:999999:1 --cos-theta 1 >/dev/full"
expect 0 "thickness_nm" -- "$BUBBLE" film rgb --thickness-nm 100 --cos-theta 1

# 3. A film of no volume is refused up front (was: written, then refused on load).
expect 2 "--thickness-nm: 0 nm everywhere is a film of no volume" -- "${SIM[@]}" --thickness-nm 0 --save-state "$S/zero.bin"
check "no checkpoint of it" test ! -e "$S/zero.bin"
scene zero.gltf 'd["scenes"][0]["extras"] = {"bubble": {"thickness_min_nm": 0, "thickness_max_nm": 0}}'
expect 2 "thickness_max_nm: 0 nm everywhere is a film of no volume" -- "${SIM[@]}" "$S/zero.gltf"

# 4. A burst of a small bubble stops sub-stepping once the film is gone (was: 39 s, > 120 s).
expect 0 '"burst_area_fraction": 1\.0,' -- timeout 20 "$BUBBLE" simulate --steps 2 --resolution 16 --burst-at 1,1,1 --metres-per-unit 1e-4 --dt 0.1
expect 0 "wrote 2 frames" -- timeout 20 "$BUBBLE" render --size 16x16 --resolution 16 --frames 2 --prewarm 1 --burst-at 1,1,1 \
    --metres-per-unit 1e-4 --dt 0.1 --out "$S/b_%d.png"

# 5. Derived and empty values obey the flags' rules.
expect 2 "--fps 0.01 with --dt 1e-05 s makes 1e\+07 steps a frame, over --steps-per-frame's limit" -- "$BUBBLE" render --fps 0.01 --dt 1e-5
expect 2 "--filter: the prefix is empty" -- "$BUBBLE" bench --filter ''

# 6. Checkpoints record the shot's timing; a resume with another is refused.
"$BUBBLE" render --size 16x16 --resolution 16 --frames 16 --prewarm 2 --save-state-every 4 --state-pattern "$S/st_%04d.bin" \
    --out "$S/shot_%04d.png" >/dev/null 2>&1
for changed in "--steps-per-frame 2:--steps-per-frame 1, this run's shot has 2" "--prewarm 3:--prewarm 2, this run's shot has 3" \
    "--first-number 1:--first-number 0, this run's shot has 1"; do
    flags=${changed%%:*}
    expect 2 "st_0012.bin: checkpoint is a frame of a shot with ${changed#*:}" -- "$BUBBLE" render --size 16x16 --resolution 16 \
        --frames 16 --prewarm 2 $flags --frame-range 13:13 --state-pattern "$S/st_%04d.bin" --out "$S/g_%04d.png"
done
expect 2 "st_0012.bin: checkpoint is a frame of a shot with --prewarm 2, this run's shot has 3" -- "$BUBBLE" render --size 16x16 \
    --resolution 16 --frames 16 --prewarm 3 --frame-range 13:13 --state-pattern "$S/st_%04d.bin" --out "$S/g_%04d.png"
expect 0 "resuming at frame 12" -- "$BUBBLE" render --size 16x16 --resolution 16 --frames 16 --prewarm 2 --frame-range 13:13 \
    --state-pattern "$S/st_%04d.bin" --out "$S/g_%04d.png"
python3 -c "
import struct, sys
b = bytearray(open(sys.argv[1], 'rb').read()); struct.pack_into('<I', b, 8, 6); open(sys.argv[2], 'wb').write(b)" "$S/st_0012.bin" "$S/v6.bin"
expect 2 "v6.bin: checkpoint version 6, this bubble reads version 9 \(written by an older bubble" -- "${SIM[@]}" --load-state "$S/v6.bin"

# 7. Outputs that clip say so.
expect 0 '"thickness_map_clipped_fraction": 1\.0' -- "$BUBBLE" export --prewarm 0 --resolution 16 --tessellation 2 \
    --thickness-nm 88000:90000 --out "$S/e.glb" --thickness-maps "$S/m.png"
expect 0 "warning: --thickness-maps: a PNG map holds at most 6553.5 nm" -- "$BUBBLE" export --prewarm 0 --resolution 16 \
    --tessellation 2 --thickness-nm 88000:90000 --out "$S/e.glb" --thickness-maps "$S/m.png"
expect 0 '"thickness_map_clipped_fraction": 0\.0' -- "$BUBBLE" export --prewarm 0 --resolution 16 --tessellation 2 \
    --out "$S/e.glb" --thickness-maps "$S/m.png"
expect 0 "warning: .*r.exr: the thickness pass holds at most 65504 nm" -- "$BUBBLE" render --size 16x16 --resolution 16 --prewarm 0 \
    --thickness-nm 88000:90000 --passes thickness --out "$S/r.exr"
expect 0 '"burst_area_fraction": 1\.0,' -- "$BUBBLE" simulate --steps 4 --resolution 16 --burst-at 1,1,1 --cpu
# Once the film is gone its figures are those of no film, not the last ones it had.
for solver in "" --cpu; do
    "$BUBBLE" simulate --steps 12 --resolution 16 --burst-at 1,1,1 --burst-time 0.1 $solver --stats "$S/gone.json" \
        --trace "$S/gone.csv" --trace-every 3 >/dev/null 2>&1
    check "a burst film's kinetic energy and thickness are 0 ($solver)" grep -q '"kinetic_energy": 0.0,' "$S/gone.json"
    check "and its thickness ($solver)" grep -q '"thickness_max_nm": 0.0,' "$S/gone.json"
    check "the trace before the burst has a film, after it none ($solver)" \
        awk -F, 'NR == 3 && !($5 > 0 && $8 > 0) { exit 1 } END { if (!($5 == 0 && $8 == 0 && $10 == 1)) exit 1 }' "$S/gone.csv"
done

# 8. Flags for the other model, contradictions, a cap never met, what a resume overrides.
expect 0 "warning: --buoyancy is a setting of Stam's model: the chemomechanical model ignores it" -- "${SIM[@]}" --buoyancy 1
expect 0 "warning: --drainage is a setting of Stam's model" -- "${SIM[@]}" --drainage 0.1
expect 0 "warning: --air-flow is a setting of the chemomechanical model: Stam's model ignores it" -- "${SIM[@]}" --model stam --air-flow 0.1
expect 2 "--seed-faithful: the seed paper's film is Stam's model, not --model chemomechanical" -- "${SIM[@]}" --seed-faithful --model chemomechanical
expect 0 "warning: the pressure solve stopped at its cap of 20 V-cycles short of --residual 1e-08 on 2 of 2 steps" -- \
    "$BUBBLE" simulate --steps 2 --resolution 16 --residual 1e-8
expect 0 '"pressure_cap_steps": 0' -- "${SIM[@]}"
"${SIM[@]}" --save-state "$S/g.bin" >/dev/null 2>&1
expect 0 "warning: --thickness-nm sets the initial film: the checkpoint's film wins" -- "${SIM[@]}" --load-state "$S/g.bin" --thickness-nm 300
expect 0 "warning: --uniform-surfactant sets the initial film" -- "${SIM[@]}" --load-state "$S/g.bin" --uniform-surfactant

# 9. Messages that say what is wrong.
expect 2 "--dt: 0.10000001 is outside \[1e-05, 0.1\]" -- "${SIM[@]}" --dt 0.10000001
expect 0 "wrote 1 frame to .*z_0000000000.png" -- "$BUBBLE" render --size 16x16 --resolution 16 --prewarm 0 --out "$S/z_%010d.png"
expect 2 "the frame number's width is at most 99 digits, not 100" -- "$BUBBLE" render --out "$S/z_%0100d.png"
touch "$S/file.png"
expect 2 "--out: '.*file.png' is a file, not a folder" -- "$BUBBLE" film lut --out "$S/file.png/l.exr"
expect 2 "--plot: '.*file.png' is a file, not a folder" -- "$BUBBLE" film lut --out "$S/l.exr" --plot "$S/file.png/p.png"
check "no table written before the plot was refused" test ! -e "$S/l.exr"
expect 0 "--max-thickness-nm NM +thickness range of the table \(default 3000\)" -- "$BUBBLE" film lut --help
expect 0 "--thickness-samples N +columns \(default 2048\)" -- "$BUBBLE" film lut --help

# A checkpoint of one advection resumed with the other names both.
"$BUBBLE" simulate --steps 2 --resolution 16 --save-state "$SCRATCH/maccormack.bin" >/dev/null 2>&1
expect 2 "maccormack.bin: checkpoint was written with --maccormack advection, this run has --semi-lagrangian" -- \
    "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/maccormack.bin" --semi-lagrangian

finish
