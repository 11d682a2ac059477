#!/usr/bin/env bash
# Several films in one scene (scenes/bubbles.gltf: three bubbles, each a node): each keeps its
# own volume, a burst on one leaves the others as they were, each reports its own figures; a
# node's extras.bubble sets its own physics, or makes it a prop.
set -u
BUBBLE=${1:?usage: films_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCENES=${2:?usage: films_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

expect 0 '"films"' -- "$BUBBLE" simulate "$SCENES/bubbles.gltf" --resolution 16 --steps 10 --stats "$SCRATCH/still.json" \
    --trace "$SCRATCH/still.csv" --trace-every 5
check "three films in node order, each volume and surfactant kept to 1e-6, each its own thickness range" python3 - "$SCRATCH/still.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
films = s["films"]
assert [(f["node"], f["name"]) for f in films] == [(0, "large"), (1, "medium"), (2, "small")], films
for f in films:
    assert abs(f["volume_end"] / f["volume_start"] - 1) < 1e-6, f
    assert abs(f["surfactant_end"] / f["surfactant_start"] - 1) < 1e-6, f
    assert f["burst_area_fraction"] == 0 and f["burst_time_s"] is None, f
# The large bubble has the scene's range (250-1100 nm), the small one its own (150-600 nm).
assert films[2]["thickness_max_nm"] < 700 and films[0]["thickness_max_nm"] > 900, films
assert abs(sum(f["volume_end"] for f in films) / s["volume_end"] - 1) < 1e-9
PY
check "the trace has each film's columns" grep -q "film2_volume,film2_surfactant" "$SCRATCH/still.csv"

# A poke at the top of the small bubble (centre x 2.25, radius 0.45): it bursts, the others not.
expect 0 '"films"' -- "$BUBBLE" simulate "$SCENES/bubbles.gltf" --resolution 16 --steps 20 --burst-at 2.25,0.45,0 --burst-time 0.05 \
    --stats "$SCRATCH/burst.json"
check "the burst stays on the small bubble; the others' volumes are untouched to 1e-6" python3 - "$SCRATCH/burst.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
large, medium, small = s["films"]
assert small["burst_area_fraction"] > 0.5 and small["burst_time_s"] is not None, small
for f in (large, medium):
    assert f["burst_area_fraction"] == 0 and f["burst_time_s"] is None, f
    assert abs(f["volume_end"] / f["volume_start"] - 1) < 1e-6, f
PY

# The others flow on once the burst's front has stopped: after as many flow steps, the large and
# the medium bubble are as they are without any burst.
steps=$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['steps_total'])" "$SCRATCH/burst.json")
expect 0 '"films"' -- "$BUBBLE" simulate "$SCENES/bubbles.gltf" --resolution 16 --steps "$steps" --stats "$SCRATCH/unburst.json"
check "the unburst films flowed on as without the burst ($steps flow steps of 20)" python3 - "$SCRATCH/burst.json" "$SCRATCH/unburst.json" "$steps" <<'PY'
import json, sys
burst, unburst = (json.load(open(p))["films"] for p in sys.argv[1:3])
assert 10 < int(sys.argv[3]) < 20
for a, b in zip(burst[:2], unburst[:2]):
    for key in ("thickness_min_nm", "thickness_max_nm", "volume_end", "surfactant_end"):
        assert abs(a[key] / b[key] - 1) < 1e-6, (a["name"], key, a[key], b[key])
PY

# Resumed from a checkpoint (each film's targets in it), the films step as straight through.
expect 0 '"films"' -- "$BUBBLE" simulate "$SCENES/bubbles.gltf" --resolution 16 --steps 6 --dump-cells "$SCRATCH/straight.csv"
expect 0 '"films"' -- "$BUBBLE" simulate "$SCENES/bubbles.gltf" --resolution 16 --steps 3 --save-state "$SCRATCH/half.bin"
expect 0 '"films"' -- "$BUBBLE" simulate "$SCENES/bubbles.gltf" --resolution 16 --steps 3 --load-state "$SCRATCH/half.bin" \
    --dump-cells "$SCRATCH/resumed.csv"
check "three films resumed from a checkpoint step as straight through, byte for byte" cmp -s "$SCRATCH/straight.csv" "$SCRATCH/resumed.csv"

# Node keys: a film's own ones, the scene's refused on a node, props left out.
python3 - "$SCENES/bubbles.gltf" "$SCRATCH" <<'PY'
import json, sys
scene = json.load(open(sys.argv[1]))
def write(name, edit):
    s = json.loads(json.dumps(scene))
    edit(s)
    json.dump(s, open(f"{sys.argv[2]}/{name}", "w"))
write("global_key.gltf", lambda s: s["nodes"][1].setdefault("extras", {}).setdefault("bubble", {}).update({"dt": 0.01}))
write("bad_range.gltf", lambda s: s["nodes"][1]["extras"]["bubble"].update({"surfactant": 1.0}))
write("prop.gltf", lambda s: s["nodes"][0].update({"extras": {"bubble": {"prop": True}}}))
write("bad_prop.gltf", lambda s: s["nodes"][0].update({"extras": {"bubble": {"prop": 1}}}))
PY
expect 2 'nodes\[1\].extras.bubble.dt: is not a setting a film may have of its own' -- \
    "$BUBBLE" simulate "$SCRATCH/global_key.gltf" --resolution 16 --steps 1
expect 2 'nodes\[1\].extras.bubble.surfactant: .*outside' -- "$BUBBLE" simulate "$SCRATCH/bad_range.gltf" --resolution 16 --steps 1
expect 2 'nodes\[0\].extras.bubble.prop: must be true or false' -- "$BUBBLE" simulate "$SCRATCH/bad_prop.gltf" --resolution 16 --steps 1
expect 0 '"films"' -- "$BUBBLE" simulate "$SCRATCH/prop.gltf" --resolution 16 --steps 2 --stats "$SCRATCH/prop.json"
check "a prop is no film" python3 -c "import json, sys; f = json.load(open(sys.argv[1]))['films']; sys.exit([x['name'] for x in f] != ['medium', 'small'])" "$SCRATCH/prop.json"
finish
