#!/usr/bin/env bash
# Set-up and build, then the main job: the viewer on the default scene, or with no display
# a headless render into out/. Extra arguments go to `bubble`.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
cd "$root"
exec "$root/build/bubble" "$@"
