#!/usr/bin/env bash
# Accepts the images the golden tests wrote (build/test-artifacts/golden/*.actual.png) as the new
# goldens in tests/golden/. Look at them first.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
shopt -s nullglob
approved=0
for actual in "$root"/build/test-artifacts/golden/*.actual.png; do
    name=$(basename "$actual" .actual.png)
    cp "$actual" "$root/tests/golden/$name.png"
    echo "approved tests/golden/$name.png"
    approved=$((approved + 1))
done
((approved)) || echo "nothing to approve: run the tests first (scripts/test.sh -R Golden)"
