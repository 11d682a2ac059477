#!/usr/bin/env bash
# The real binary on broken glTF files: each gives exit status 2 and a message naming the file
# and the object; nothing crashes or hangs, nothing is written.
set -u
BUBBLE=${1:?usage: broken_gltf_test.sh PATH_TO_BUBBLE SCENES_DIR}
SCENES=${2:?}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
passed=0
failed=0
while IFS=$'\t' read -r name pattern; do
    output=$(timeout 30 "$BUBBLE" mesh "$SCRATCH/$name" --obj "$SCRATCH/$name.obj" 2>&1)
    rc=$?
    if [[ $pattern == OK ]]; then # a good variant: the same cube as scenes/cube.gltf
        if [[ $rc -eq 0 ]] && grep -q '"quads": 6' <<<"$output" && grep -q '"vertices": 8' <<<"$output"; then
            passed=$((passed + 1))
        else
            failed=$((failed + 1)); echo "FAIL: $name should load as the cube: $output"
        fi
        continue
    fi
    if [[ $pattern == LOADS ]]; then # another good mesh: loads, and its OBJ has no NaN normals
        if [[ $rc -eq 0 ]] && grep -q '^vn ' "$SCRATCH/$name.obj" && ! grep -qi nan "$SCRATCH/$name.obj"; then
            passed=$((passed + 1))
        else
            failed=$((failed + 1)); echo "FAIL: $name should load with finite normals: $output"
        fi
        continue
    fi
    if [[ $rc -eq 2 ]] && grep -qE -- "^bubble: error: $SCRATCH/$name: .*$pattern" <<<"$output" && [[ ! -e "$SCRATCH/$name.obj" ]]; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL: $name -> exit $rc, output: $output"
        echo "    (wanted /$pattern/)"
    fi
done < <(python3 "$(dirname "$0")/make_broken_gltf.py" "$SCENES" "$SCRATCH")
# The good scenes load, and --obj writes the limit surface.
for scene in "$SCENES"/*.gltf "$SCENES"/*.glb; do
    if "$BUBBLE" mesh "$scene" --obj "$SCRATCH/ok.obj" >"$SCRATCH/ok.json" 2>&1 && grep -q '"patches"' "$SCRATCH/ok.json" &&
        grep -q '^f ' "$SCRATCH/ok.obj"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1)); echo "FAIL: $scene"; cat "$SCRATCH/ok.json"
    fi
done
echo "$passed passed, $failed failed"
[[ $failed -eq 0 && $passed -gt 20 ]]
