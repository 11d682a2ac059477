#!/usr/bin/env bash
# Set-up and build, then every test through CTest. The validation layer is on in all of them;
# the window test starts its own Xvfb.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
export BUBBLE_TEST_ARTIFACTS="$root/build/test-artifacts"
# The real binary in the CLI and window tests runs where the GPU tests do: lavapipe, unless
# BUBBLE_TEST_DEVICE names another device.
export BUBBLE_DEVICE="${BUBBLE_TEST_DEVICE:-llvmpipe}"
ctest --test-dir "$root/build" --output-on-failure "$@"
