#!/usr/bin/env bash
# The pipeline cache kept on disk: written at exit under $XDG_CACHE_HOME/bubble as Vulkan's
# header for this device, read by the next run, and ignored (then written afresh) when it is
# corrupt, truncated or another device's; a folder that cannot hold it costs the run nothing.
set -u
BUBBLE=${1:?usage: pipeline_cache_test.sh PATH_TO_BUBBLE}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

run=(env XDG_CACHE_HOME="$SCRATCH/cache" "$BUBBLE" simulate --steps 1 --resolution 16)
# header_ok FILE: Vulkan's version-one header (size at least 32, version 1), the vendor and
# device `bubble info` names for this device.
header_ok() {
    /usr/bin/env python3 - "$1" "$vendor" "$device" <<'PY'
import struct, sys
b = open(sys.argv[1], "rb").read()
size, version, vendor, device = struct.unpack_from("<4I", b)
sys.exit(0 if size >= 32 and version == 1 and vendor == int(sys.argv[2], 16) and device == int(sys.argv[3], 16) and len(b) >= size else 1)
PY
}

expect 0 '"nonfinite": 0' -- "${run[@]}"
cache=$(ls "$SCRATCH"/cache/bubble/pipelines-*.bin 2>/dev/null | head -1)
check "a cache file is written" test -n "$cache"
name=$(basename "${cache:-none}")
vendor=$(cut -d- -f2 <<<"$name")
device=$(cut -d- -f3 <<<"$name")
check "it holds Vulkan's header for this device" header_ok "$cache"
expect 0 '"nonfinite": 0' -- "${run[@]}"
check "the next run keeps it valid" header_ok "$cache"

# Corrupt, truncated, another device's: ignored without a word, and replaced by a good one.
for damage in 'b = b"not a cache" * 10' 'b = b[:10]' 'b = bytearray(b); struct.pack_into("<I", b, 8, 0xdead)' 'b = bytearray(b); b[16] ^= 0xff'; do
    /usr/bin/env python3 -c "import struct, sys; b = open(sys.argv[1], 'rb').read(); $damage; open(sys.argv[1], 'wb').write(bytes(b))" "$cache"
    output=$("${run[@]}" 2>&1)
    check "a damaged cache ($damage) is no error" test $? -eq 0
    check "and no message" bash -c '! grep -q "bubble: \(error\|warning\)" <<<"$1"' _ "$output"
    check "and a good cache replaces it" header_ok "$cache"
done

# A cache folder that is a file, or no cache folder at all: the run goes on.
touch "$SCRATCH/file"
expect 0 '"nonfinite": 0' -- env XDG_CACHE_HOME="$SCRATCH/file" "$BUBBLE" simulate --steps 1 --resolution 16
expect 0 '"nonfinite": 0' -- env -u XDG_CACHE_HOME -u HOME "$BUBBLE" simulate --steps 1 --resolution 16
finish
