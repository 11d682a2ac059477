#!/usr/bin/env bash
# Installs whatever in scripts/deps.txt is missing (Debian 12, as root or through sudo),
# then configures and builds bubble (optimised, with debug info) into build/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

mapfile -t packages < <(grep -vE '^[[:space:]]*(#|$)' "$root/scripts/deps.txt")
# Node.js and npm from Debian, unless a Node.js with npm is there already (NodeSource's nodejs
# package brings npm and conflicts with Debian's).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
missing=()
for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
    sudo=()
    if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
    echo "bubble setup: installing ${missing[*]}"
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq "${missing[@]}"
fi

# The web tools' npm packages, as package-lock.json pins them (again when it changes).
web="$root/tools/web"
if [[ ! -f "$web/node_modules/.bubble-lock" ]] || ! cmp -s "$web/package-lock.json" "$web/node_modules/.bubble-lock"; then
    echo "bubble setup: installing the web tools' npm packages"
    npm ci --prefix "$web" --no-audit --no-fund --loglevel=error
    cp "$web/package-lock.json" "$web/node_modules/.bubble-lock"
fi

cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$root/build" -j"$(nproc)"
