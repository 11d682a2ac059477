# The set-up every faults script shares (sourced): the binary, the scenes, a scratch folder
# removed on exit, the expect/check helpers, and `scene` to write a variant of the cube.
set -u
BUBBLE=${1:?usage: $0 PATH_TO_BUBBLE SCENES_DIR}
SCENES=${2:?}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

no_temporaries() { ! ls -A "$1" | grep -q '\.tmp'; }

# scene VARIANT.gltf 'python expression editing d (the cube's JSON)': a variant of the cube.
scene() {
    /usr/bin/env python3 - "$SCENES/cube.gltf" "$SCRATCH/$1" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(d, open(sys.argv[2], "w"))
EOF
}

