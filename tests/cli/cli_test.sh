#!/usr/bin/env bash
# End-to-end checks of the real `bubble` binary: exit statuses, messages, and output files.
set -u
BUBBLE=${1:?usage: cli_test.sh PATH_TO_BUBBLE}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

expect 0 "usage: bubble" -- "$BUBBLE" --help
expect 0 "^bubble [0-9]+\.[0-9]+\.[0-9]+" -- "$BUBBLE" --version
expect 0 "usage: bubble render" -- "$BUBBLE" render --help
expect 0 "device: .*" -- "$BUBBLE" info
expect 0 "limits:" -- "$BUBBLE" info --validate
expect 2 "bubble: error: unknown command 'frobnicate'" -- "$BUBBLE" frobnicate
expect 2 "bubble: error: unknown option '--bogus'" -- "$BUBBLE" render --bogus
expect 2 "bubble: error: --size: expected WIDTHxHEIGHT" -- "$BUBBLE" render --size 12by4
expect 2 "bubble: error: --frames: .* is outside" -- "$BUBBLE" render --frames 0
expect 2 "bubble: error: --frames: expected an integer" -- "$BUBBLE" render --frames two
expect 2 "bubble: error: --detail-error: -1 is outside 0 to 100 pixels" -- "$BUBBLE" render --detail-error -1
expect 2 "bubble: error: --out: .* has no %d" -- "$BUBBLE" render --frames 2 --out "$SCRATCH/one.png"
expect 2 "bubble: error: --out: .* one %d" -- "$BUBBLE" render --out "$SCRATCH/f_%s.png"
expect 2 "bubble: error: --filter: no benchmark figure" -- "$BUBBLE" bench --filter nothing.here
expect 3 "bubble: error: no Vulkan device matches --device 'NoSuchGPU'; found:" -- "$BUBBLE" info --device NoSuchGPU
expect 3 "bubble: error: no Vulkan device matches --device '7'" -- "$BUBBLE" info --device 7

# Headless render: files appear, named by the pattern, and nothing else is left in the folder.
expect 0 "wrote 3 frame" -- "$BUBBLE" render --validate --frames 3 --size 96x64 --out "$SCRATCH/r/f_%02d.png"
check "three frames written" test -s "$SCRATCH/r/f_00.png" -a -s "$SCRATCH/r/f_01.png" -a -s "$SCRATCH/r/f_02.png"
check "no temporary files left" test "$(ls -A "$SCRATCH/r" | wc -l)" -eq 3
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 32x16 --out "$SCRATCH/hdr.exr"
check "exr is half float" bash -c "oiiotool --info -v '$SCRATCH/hdr.exr' | grep -q half"
# No negative light: the sun's highlight on the film is gamut-mapped, every pixel >= 0.
expect 0 "wrote 1 frame" -- "$BUBBLE" render "$(dirname "$0")/../../scenes/bubble.gltf" --size 160x120 --prewarm 2 --out "$SCRATCH/lit.exr"
check "no negative channel in an EXR frame" bash -c "oiiotool --stats '$SCRATCH/lit.exr' | grep 'Stats Min' | grep -qv -- ' -'"
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 32x16 --png-bits 16 --out "$SCRATCH/deep.png"
check "png is 16 bit" bash -c "oiiotool --info -v '$SCRATCH/deep.png' | grep -q uint16"
# An unwritable target is a runtime failure with the file named, and leaves no file.
mkdir -p "$SCRATCH/ro" && chmod 500 "$SCRATCH/ro"
if [[ $(id -u) -ne 0 ]]; then
    expect 1 "bubble: error: .*ro/x.png" -- "$BUBBLE" render --size 8x8 --out "$SCRATCH/ro/x.png"
fi
expect 2 "bubble: error: --out: .*x.bmp' is not a .png or .exr file" -- "$BUBBLE" render --size 8x8 --out "$SCRATCH/x.bmp"
check "no .bmp left" test ! -e "$SCRATCH/x.bmp"
# With no display and no command: a headless render into out/ (run in the scratch folder).
expect 0 "no display found; rendering headless into out/" -- env -u DISPLAY -u WAYLAND_DISPLAY \
    bash -c "cd '$SCRATCH' && '$BUBBLE' --size 64x48"
check "default render landed in out/" test -s "$SCRATCH/out/frame_0000.png"
expect 0 "vk.empty_dispatch_us" -- "$BUBBLE" bench --json --filter vk.empty

# bubble film: CSV shape and values.
csv=$("$BUBBLE" film reflectance --thickness-nm 0,103.383458646617,250 --cos-theta 1,0.5 --wavelength-nm 550,600,650 2>&1)
check "reflectance header" test "$(head -1 <<<"$csv")" = "thickness_nm,cos_theta,wavelength_nm,R"
check "reflectance rows: 3 x 2 x 3" test "$(tail -n +2 <<<"$csv" | wc -l)" -eq 18
check "reflectance order: thickness, cos, wavelength" test "$(sed -n 2,4p <<<"$csv" | cut -d, -f1-3 | tr '\n' ' ')" = "0,1,550 0,1,600 0,1,650 "
check "black film reflects nothing" test "$(sed -n 2p <<<"$csv" | cut -d, -f4)" = "0"
# 550 / (4 * 1.33) nm at normal incidence: the quarter-wave maximum 4r^2/(1+r^2)^2 = 0.0771126 (r = -0.33/2.33)
check "quarter-wave maximum" awk -F, 'NR==8 { exit !($3 == 550 && $4 > 0.0771125 && $4 < 0.0771127) }' <<<"$csv"
rgb=$("$BUBBLE" film rgb --thickness-nm 0:1000:250 --cos-theta 1,0.5 --illuminant A 2>&1)
check "rgb header" test "$(head -1 <<<"$rgb")" = "thickness_nm,cos_theta,r,g,b"
check "rgb rows: 5 x 2" test "$(tail -n +2 <<<"$rgb" | wc -l)" -eq 10
check "rgb keeps out-of-gamut values negative" bash -c "grep -q ',-' <<<'$("$BUBBLE" film rgb --thickness-nm 250 --cos-theta 1)'"
expect 0 "wrote .*lut.png" -- "$BUBBLE" film lut --out "$SCRATCH/lut.exr" --plot "$SCRATCH/lut.png" --thickness-samples 256 --angle-samples 16
check "lut exr has both tables" bash -c "oiiotool --info -v '$SCRATCH/lut.exr' | grep -q 'environment.B' && oiiotool --info -v '$SCRATCH/lut.exr' | grep -q '256 x   16'"
check "lut plot written" test -s "$SCRATCH/lut.png"
# bubble film: bad input names the argument, exit status 2.
expect 2 "--thickness-nm: -5 is outside" -- "$BUBBLE" film reflectance --thickness-nm -5 --cos-theta 1 --wavelength-nm 500
expect 2 "--cos-theta: 1.5 is outside \[0, 1\]" -- "$BUBBLE" film reflectance --thickness-nm 5 --cos-theta 1.5 --wavelength-nm 500
expect 2 "--cos-theta: -0.1 is outside" -- "$BUBBLE" film rgb --thickness-nm 5 --cos-theta -0.1
expect 2 "--wavelength-nm: 900 is outside" -- "$BUBBLE" film reflectance --thickness-nm 5 --cos-theta 1 --wavelength-nm 900
expect 2 "--illuminant: unknown illuminant 'D66'.*D65" -- "$BUBBLE" film rgb --thickness-nm 5 --cos-theta 1 --illuminant D66
printf '380 1\n500 lots\n780 1\n' >"$SCRATCH/bad.spd"
expect 2 "--illuminant: .*bad.spd:2: power 'lots' is not a number" -- "$BUBBLE" film rgb --thickness-nm 5 --cos-theta 1 --illuminant "$SCRATCH/bad.spd"
printf '380 1\n780 2\n' >"$SCRATCH/good.spd"
expect 0 "thickness_nm,cos_theta,r,g,b" -- "$BUBBLE" film rgb --thickness-nm 5 --cos-theta 1 --illuminant "$SCRATCH/good.spd"
expect 2 "--thickness-nm: empty item in list '1,,2'" -- "$BUBBLE" film rgb --thickness-nm 1,,2 --cos-theta 1
expect 2 "--cos-theta: 'abc' is not a number" -- "$BUBBLE" film rgb --thickness-nm 1 --cos-theta abc
expect 2 "--thickness-nm: '1:2' is not START:STOP:STEP" -- "$BUBBLE" film rgb --thickness-nm 1:2 --cos-theta 1
expect 2 "--thickness-nm: step must be positive" -- "$BUBBLE" film rgb --thickness-nm 1:2:0 --cos-theta 1
expect 2 "--wavelength-nm is required" -- "$BUBBLE" film reflectance --thickness-nm 1 --cos-theta 1
expect 2 "--ior: 0.5 is outside" -- "$BUBBLE" film reflectance --thickness-nm 1 --cos-theta 1 --wavelength-nm 500 --ior 0.5
expect 2 "--out: .* is not a .exr file" -- "$BUBBLE" film lut --out "$SCRATCH/lut.png"
expect 2 "unknown film command 'colour'" -- "$BUBBLE" film colour
expect 0 "film.lut_bake_ms" -- "$BUBBLE" bench --json --filter film.

# bubble simulate: statistics, checkpoints that resume exactly, bad input.
expect 0 '"volume_end"' -- "$BUBBLE" simulate --steps 6 --resolution 16 --stats "$SCRATCH/stats.json"
for key in steps volume_start volume_end thickness_min_nm thickness_mean_nm thickness_max_nm divergence_max nonfinite ms_per_step_median; do
    check "stats has $key" grep -q "\"$key\"" "$SCRATCH/stats.json"
done
check "no non-finite values" grep -q '"nonfinite": 0' "$SCRATCH/stats.json"
"$BUBBLE" simulate --steps 8 --resolution 16 --seed 3 --save-state "$SCRATCH/straight.bin" >/dev/null 2>&1
"$BUBBLE" simulate --steps 4 --resolution 16 --seed 3 --save-state "$SCRATCH/half.bin" >/dev/null 2>&1
"$BUBBLE" simulate --steps 4 --resolution 16 --seed 3 --load-state "$SCRATCH/half.bin" --save-state "$SCRATCH/resumed.bin" >/dev/null 2>&1
check "resumed run equals the straight one" cmp -s "$SCRATCH/straight.bin" "$SCRATCH/resumed.bin"
expect 0 '"solver": "cpu"' -- "$BUBBLE" simulate --steps 2 --resolution 16 --cpu
expect 2 "--steps N is required" -- "$BUBBLE" simulate
# --pass-timings: GPU time per pass in the stats (and a table on stderr); not for the CPU reference.
expect 0 '"pass": "multigrid_smooth_measured_whole"' -- "$BUBBLE" simulate --steps 2 --resolution 16 --pass-timings
expect 2 "--pass-timings times the GPU's passes: not with --cpu" -- "$BUBBLE" simulate --steps 1 --resolution 16 --cpu --pass-timings
expect 2 "--resolution: 17 is not even" -- "$BUBBLE" simulate --steps 1 --resolution 17
expect 2 "--drainage: -1 is outside \[0, 10\]" -- "$BUBBLE" simulate --steps 1 --drainage -1
# The film's physics in SI units, the same flags for simulate, render and view; trace, plot, cells.
expect 0 '"model": "chemomechanical"' -- "$BUBBLE" simulate --steps 20 --resolution 16 --trace "$SCRATCH/trace.csv" --trace-every 5 \
    --trace-plot "$SCRATCH/trace.png" --dump-cells "$SCRATCH/cells.csv" --stats "$SCRATCH/film.json" --air-flow 0.05 --thickness-nm 300:600
for key in time_s surfactant_start surfactant_end kinetic_energy thickness_below_rupture_fraction; do
    check "stats has $key" grep -q "\"$key\"" "$SCRATCH/film.json"
done
check "trace header" grep -qx 'step,time_s,volume,surfactant,kinetic_energy,thickness_min_nm,thickness_mean_nm,thickness_max_nm,pressure_cycles,burst_area_fraction,burst_time_s,thickness_gradient_nm_per_mm,enstrophy,area_m2,extent_x_m,extent_y_m,extent_z_m' "$SCRATCH/trace.csv"
check "trace has a row before the first step and every 5 steps" test "$(wc -l <"$SCRATCH/trace.csv")" -eq 6
check "trace rows: 16 numbers, no burst time (the film is whole)" awk -F, 'NR > 1 && (NF != 17 || $10 != 0 || $11 != "" || $12 <= 0 || $13 < 0 || $14 <= 0 || $16 <= 0) { exit 1 }' "$SCRATCH/trace.csv"
check "trace plot is a PNG" python3 -c "import sys; sys.exit(open('$SCRATCH/trace.png', 'rb').read(8) != b'\x89PNG\r\n\x1a\n')"
check "cells header" grep -qx 'patch,i,j,x,y,z,area_m2,thickness_nm,surfactant,ux,uy,uz,arrival_time_s' "$SCRATCH/cells.csv"
check "a row per interior cell" test "$(wc -l <"$SCRATCH/cells.csv")" -eq $((6 * 16 * 16 + 1))
# The cells' areas add up to the film's area, their thickness times area to the stats' volume (SI).
check "cells add up to the stats' volume" python3 - "$SCRATCH/cells.csv" "$SCRATCH/film.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
volume = sum(float(r["area_m2"]) * float(r["thickness_nm"]) * 1e-9 for r in rows)
stats = json.load(open(sys.argv[2]))
sys.exit(abs(volume / stats["volume_end"] - 1) > 1e-5)
PY
# A burst: poked at 0.1 s, the film gone milliseconds later; stats, trace and cells say when.
expect 0 '"burst_area_fraction": (1|0.99999)' -- "$BUBBLE" simulate --steps 10 --resolution 16 --burst-at 0,2,0 --burst-time 0.1 \
    --trace "$SCRATCH/burst.csv" --trace-every 1 --dump-cells "$SCRATCH/burst_cells.csv" --stats "$SCRATCH/burst.json"
check "the film went after the poke, within 20 ms" python3 - "$SCRATCH/burst.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(not (s["burst_start_s"] > 0.09 and s["burst_start_s"] < s["burst_time_s"] < s["burst_start_s"] + 0.02))
PY
check "the trace's burst columns fill once it is gone" awk -F, 'NR == 2 && ($10 != 0 || $11 != "") { exit 1 } END { if ($10 < 0.99999 || $11 == "") exit 1 }' "$SCRATCH/burst.csv"
check "every cell has its arrival time, after the poke" awk -F, 'NR > 1 && ($13 == "" || $13 < 0.09) { exit 1 }' "$SCRATCH/burst_cells.csv"
expect 0 '"burst_start_s": null' -- "$BUBBLE" simulate --steps 2 --resolution 16 --rupture-nm 0
expect 2 "--burst-at: '1,2' is not X,Y,Z" -- "$BUBBLE" simulate --steps 1 --burst-at 1,2
expect 2 "--burst-at: '1,2,z' is not X,Y,Z" -- "$BUBBLE" render --burst-at 1,2,z
expect 2 "--burst-time: needs --burst-at" -- "$BUBBLE" simulate --steps 1 --burst-time 2
expect 2 "--burst-slowdown: 0 is outside \[1, 1e\+06\]" -- "$BUBBLE" render --burst-slowdown 0
# A burst in frames: the hole shows, the finish message says when it burst.
expect 0 "the film burst at 0.1000 s \(frame 0\)" -- "$BUBBLE" render --size 64x48 --prewarm 6 --frames 2 --steps-per-frame 40 \
    --burst-at 0,2,0 --burst-time 0.1 --out "$SCRATCH/burst_%d.png"
# Camera and time: a glTF animation of the camera node drives the view, --camera-position
# overrides it; --fps sets the steps between frames, --first-number numbers the files.
python3 - "$(dirname "$0")/../../scenes/cube.gltf" "$SCRATCH/animated.gltf" <<'PY'
import base64, json, struct, sys
d = json.load(open(sys.argv[1]))
def add(values, kind):
    data = struct.pack("<%df" % len(values), *values)
    d["buffers"].append({"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()})
    d["bufferViews"].append({"buffer": len(d["buffers"]) - 1, "byteLength": len(data)})
    d["accessors"].append({"bufferView": len(d["bufferViews"]) - 1, "componentType": 5126, "type": kind,
                           "count": len(values) // {"SCALAR": 1, "VEC3": 3}[kind]})
    return len(d["accessors"]) - 1
d["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.1}}]
d["nodes"].append({"camera": 0, "translation": [0, 0, 6]})
d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
d["animations"] = [{"samplers": [{"input": add([0, 1], "SCALAR"), "output": add([-3, 0, 6, 3, 0, 6], "VEC3")}],
                    "channels": [{"sampler": 0, "target": {"node": len(d["nodes"]) - 1, "path": "translation"}}]}]
json.dump(d, open(sys.argv[2], "w"))
PY
expect 0 "wrote 2 frame.*a_1001.png to .*a_1002.png" -- "$BUBBLE" render "$SCRATCH/animated.gltf" --size 80x60 --frames 2 --fps 1 --dt 0.1 \
    --prewarm 2 --first-number 1001 --out "$SCRATCH/a_%04d.png"
# (the film uniform and the air still, so that only the camera could change the picture)
expect 0 "wrote 2 frame" -- "$BUBBLE" render "$SCRATCH/animated.gltf" --size 80x60 --frames 2 --fps 1 --dt 0.1 --prewarm 2 \
    --camera-position 0,0,6 --camera-target 0,0,0 --fov 35 --thickness-nm 400 --air-flow 0 --out "$SCRATCH/still_%d.png"
rmse() { compare -metric RMSE "$1" "$2" null: 2>&1 | sed 's/.*(\(.*\))/\1/'; }
check "the animated camera moves between frames" awk -v e="$(rmse "$SCRATCH/a_1001.png" "$SCRATCH/a_1002.png")" 'BEGIN { exit !(e > 0.02) }'
check "a camera given by flags stays put" awk -v e="$(rmse "$SCRATCH/still_0.png" "$SCRATCH/still_1.png")" 'BEGIN { exit !(e < 0.005) }'
expect 2 "--fps: give it or --steps-per-frame, not both" -- "$BUBBLE" render --fps 24 --steps-per-frame 2
# A farm: the shot once with checkpoints, then ranges of it resumed from them, byte for byte
# the same frames.
shot=(--size 64x48 --frames 6 --steps-per-frame 3 --prewarm 4 --first-number 1001 --state-pattern "$SCRATCH/farm/state_%04d.bin")
expect 0 "wrote 1 frame" -- "$BUBBLE" render "${shot[@]}" --save-state-every 2 --frame-range 1001:1001 --out "$SCRATCH/farm/first_%04d.png"
check "a checkpoint run draws its range and steps through the whole shot" test -s "$SCRATCH/farm/state_1005.bin" -a ! -e "$SCRATCH/farm/first_1002.png"
rm "$SCRATCH"/farm/state_*
expect 0 "wrote 6 frames" -- "$BUBBLE" render "${shot[@]}" --save-state-every 2 --out "$SCRATCH/farm/whole_%04d.png"
check "checkpoints every 2 frames" test -s "$SCRATCH/farm/state_1001.bin" -a -s "$SCRATCH/farm/state_1003.bin" -a -s "$SCRATCH/farm/state_1005.bin" -a ! -e "$SCRATCH/farm/state_1002.bin"
expect 0 "resuming at frame 1003 from" -- "$BUBBLE" render "${shot[@]}" --frame-range 1004:1006 --out "$SCRATCH/farm/part_%04d.png"
expect 0 "resuming at frame 1001 from" -- "$BUBBLE" render "${shot[@]}" --frame-range 1002:1002 --out "$SCRATCH/farm/part_%04d.png"
for f in 1002 1004 1005 1006; do
    check "frame $f from a checkpoint is the whole shot's, byte for byte" cmp -s "$SCRATCH/farm/whole_$f.png" "$SCRATCH/farm/part_$f.png"
done
check "a range writes only its frames" test ! -e "$SCRATCH/farm/part_1001.png" -a ! -e "$SCRATCH/farm/part_1003.png"
# The same shot's checkpoints written by simulate (its flow alone, no frames drawn).
rm "$SCRATCH"/farm/state_*
expect 0 '"checkpoints_written": 3' -- "$BUBBLE" simulate --resolution 32 --steps 16 --steps-per-frame 3 --prewarm 4 --first-number 1001 \
    --save-state-every 2 --state-pattern "$SCRATCH/farm/state_%04d.bin"
check "simulate numbers checkpoints by the shot's frames" test -s "$SCRATCH/farm/state_1003.bin" -a -s "$SCRATCH/farm/state_1005.bin" -a ! -e "$SCRATCH/farm/state_1002.bin"
expect 0 "resuming at frame 1005 from" -- "$BUBBLE" render "${shot[@]}" --frame-range 1006:1006 --out "$SCRATCH/farm/sim_%04d.png"
check "a frame resumed from simulate's checkpoint is the whole shot's, byte for byte" cmp -s "$SCRATCH/farm/whole_1006.png" "$SCRATCH/farm/sim_1006.png"
expect 2 "--state-pattern: needs --save-state-every K" -- "$BUBBLE" simulate --steps 1 --state-pattern "$SCRATCH/farm/x_%d.bin"
expect 2 "--save-state-every: needs --steps-per-frame of 1 or more" -- "$BUBBLE" simulate --steps 1 --steps-per-frame 0 --save-state-every 1 --state-pattern "$SCRATCH/farm/x_%d.bin"
expect 2 "state_1003.bin: checkpoint was written with --seed 1, this run has 9" -- "$BUBBLE" render "${shot[@]}" --frame-range 1004:1004 --seed 9 --out "$SCRATCH/farm/other_%04d.png"
expect 2 "--frame-range: 1:3 is outside the shot's frames 1001:1006" -- "$BUBBLE" render "${shot[@]}" --frame-range 1:3
expect 2 "--frame-range: '5-7' is not A:B" -- "$BUBBLE" render --frame-range 5-7
expect 2 "--save-state-every: needs --state-pattern" -- "$BUBBLE" render --save-state-every 2
# Compositing: a transparent background (alpha the film's coverage, straight in PNG and
# premultiplied in EXR), no ground, the environment turned and dimmed; every frame records the
# run (EXR attributes and chromaticities, PNG text and colour chunks), and so do the stats.
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 96x64 --prewarm 2 --background none --out "$SCRATCH/plate.png"
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 96x64 --prewarm 2 --background none --out "$SCRATCH/plate.exr"
check "transparent corners" test "$(convert "$SCRATCH/plate.png" -format '%[fx:int(255*p{1,1}.a)]' info:)" -eq 0
check "the film covers a little of the light behind it" awk -v a="$(convert "$SCRATCH/plate.png" -format '%[fx:int(255*p{48,32}.a)]' info:)" 'BEGIN { exit !(a > 1 && a < 128) }'
check "EXR alpha: the same coverage, colour premultiplied" bash -c "oiiotool --stats '$SCRATCH/plate.exr' | grep -q 'Stats Min: 0.000000 0.000000 0.000000 0.000000'"
check "EXR records its primaries and the run" bash -c "oiiotool --info -v '$SCRATCH/plate.exr' | grep -q 'chromaticities: 0.64, 0.33' && oiiotool --info -v '$SCRATCH/plate.exr' | grep -q 'bubble:physics:.*rupture_nm'"
check "PNG records the run and its colour space" bash -c "oiiotool --info -v '$SCRATCH/plate.png' | grep -q 'bubble:seed: \"1\"' && grep -qa sRGB '$SCRATCH/plate.png'"
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 96x64 --prewarm 2 --out "$SCRATCH/ground.png"
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 96x64 --prewarm 2 --no-ground --out "$SCRATCH/no_ground.png"
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 96x64 --prewarm 2 --environment-rotation 90 --out "$SCRATCH/turned.png"
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 96x64 --prewarm 2 --environment-intensity 0.25 --out "$SCRATCH/dim.png"
brightness() { convert "$1" -crop "$4x$4+$2+$3" -colorspace gray -format "%[fx:int(255*mean)]" info:; }
check "no ground: the floor below the horizon is gone" awk -v a="$(brightness "$SCRATCH/ground.png" 0 54 10)" -v b="$(brightness "$SCRATCH/no_ground.png" 0 54 10)" 'BEGIN { exit !(b > a + 60) }'
check "a turned environment moves its pillars" awk -v e="$(rmse "$SCRATCH/ground.png" "$SCRATCH/turned.png")" 'BEGIN { exit !(e > 0.02) }'
check "a dimmer environment" awk -v a="$(brightness "$SCRATCH/ground.png" 0 0 20)" -v b="$(brightness "$SCRATCH/dim.png" 0 0 20)" 'BEGIN { exit !(b < a - 40) }'
# Compositing passes: EXR layers, linear, named; the thickness in nm within the film's range, the
# normal a unit vector, the transmission at most one, and over a transparent background the
# reflection is the beauty.
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 64x48 --prewarm 2 --background none --thickness-nm 300:600 \
    --passes thickness,normal,depth,reflection,transmission --out "$SCRATCH/passes.exr"
check "passes are named layers" bash -c "oiiotool --info -v '$SCRATCH/passes.exr' | grep -q 'channel list: R, G, B, A, depth.Z, normal.X, normal.Y, normal.Z, reflection.R, reflection.G, reflection.B, thickness.Y, transmission.R, transmission.G, transmission.B'"
check "the passes hold what they say" python3 - "$SCRATCH/passes.exr" <<'PY'
import subprocess, sys
stats = subprocess.run(["oiiotool", "--stats", sys.argv[1]], capture_output=True, text=True).stdout
row = lambda name: [float(v) for v in stats.split(name + ":")[1].split("(")[0].split()]
low, high = row("Stats Min"), row("Stats Max")
# R G B A depth normal(3) reflection(3) thickness transmission(3)
ok = 250 < high[11] < 650 and low[11] == 0 and high[4] > 1 and max(abs(v) for v in high[5:8] + low[5:8]) <= 1.001
ok = ok and max(high[12:15]) <= 1.0 and min(low[12:15]) > 0 and abs(high[8] - high[0]) < 0.02 * high[0] + 1e-3
sys.exit(not ok)
PY
expect 2 "--passes: 'albedo' is not thickness" -- "$BUBBLE" render --passes normal,albedo --out "$SCRATCH/x.exr"
expect 2 "--passes: needs EXR frames" -- "$BUBBLE" render --passes normal --out "$SCRATCH/x.png"
expect 2 "--background: 'plate' is not sky, environment or none" -- "$BUBBLE" render --background plate
expect 2 "--background environment: needs an image" -- "$BUBBLE" render --background environment
expect 0 '"physics": \{' -- "$BUBBLE" simulate --steps 1 --resolution 16
expect 2 "--fov: 0 is outside \[1, 170\] degrees" -- "$BUBBLE" render --fov 0
expect 2 "--camera-position: '1,2' is not X,Y,Z" -- "$BUBBLE" render --camera-position 1,2
expect 0 '"model": "stam"' -- "$BUBBLE" simulate --steps 2 --resolution 16 --model stam
expect 2 "--model: 'navier' is not chemomechanical or stam" -- "$BUBBLE" simulate --steps 1 --model navier
expect 2 "--surfactant: 1 is outside \[1e-09, 0.0001\] mol/m\^2" -- "$BUBBLE" simulate --steps 1 --surfactant 1
expect 2 "--thickness-nm: the maximum 100 is below the minimum 500" -- "$BUBBLE" simulate --steps 1 --thickness-nm 500:100
expect 2 "--thickness-nm: '5o0' is not MIN:MAX" -- "$BUBBLE" simulate --steps 1 --thickness-nm 5o0
expect 2 "--air-scale: 0 is outside" -- "$BUBBLE" render --air-scale 0
expect 0 "wrote 1 frame" -- "$BUBBLE" render --size 48x32 --prewarm 2 --model stam --gravity 0.1 --out "$SCRATCH/stam.png"
printf 'not a checkpoint at all' >"$SCRATCH/bad.bin"
expect 2 "bad.bin: not a bubble flow checkpoint" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/bad.bin"
expect 2 "checkpoint is for 6 patches at 16 cells, the scene has 6 patches at 32" -- \
    "$BUBBLE" simulate --steps 1 --resolution 32 --load-state "$SCRATCH/half.bin"
expect 2 "half.bin: checkpoint is for 6 patches at 16 cells, the scene has 96 patches" -- "$BUBBLE" simulate --steps 1 --resolution 16 --load-state "$SCRATCH/half.bin" "$(dirname "$0")/../../scenes/torus.gltf"
# Thousands of patches: a UV sphere of 1056 (the multigrid's aggregate level below the patches'
# levels) converges within the cycle cap, the film and Stam's flow alike (the CPU reference's
# passes against the GPU's: tests/gpu).
python3 "$(dirname "$0")/make_sphere_gltf.py" 32 34 "$SCRATCH/sphere.gltf"
for model in stam chemomechanical; do
    expect 0 '"patches": 1056,' -- "$BUBBLE" simulate --steps 2 --resolution 16 --model $model --stats "$SCRATCH/sphere.json" "$SCRATCH/sphere.gltf"
    check "the sphere's solve stops short of the cap ($model)" grep -q '"pressure_cap_steps": 0,' "$SCRATCH/sphere.json"
done
# bubble render: the bubble, headless, with debug views and an orbit.
expect 0 "wrote 2 frame" -- "$BUBBLE" render --frames 2 --size 64x48 --prewarm 2 --orbit 30 --debug-view patches --out "$SCRATCH/d_%d.png"
expect 2 "--debug-view: 'sparkle' is not" -- "$BUBBLE" render --debug-view sparkle
expect 2 "--video: needs PNG frames" -- "$BUBBLE" render --out "$SCRATCH/x.exr" --video "$SCRATCH/x.mp4"
if ! command -v ffmpeg >/dev/null; then
    expect 1 "--video: ffmpeg is not installed" -- "$BUBBLE" render --size 32x32 --video "$SCRATCH/x.mp4" --out "$SCRATCH/v_%04d.png"
fi

finish
