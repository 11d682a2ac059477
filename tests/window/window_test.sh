#!/usr/bin/env bash
# The viewer in a real X window under Xvfb: it presents frames, a screenshot of the X screen
# shows the test card, and after the window is resized the swapchain follows.
set -u
BUBBLE=${1:?usage: window_test.sh PATH_TO_BUBBLE}
# ImageMagick's own convert (some machines put a stand-in earlier on PATH).
CONVERT=/usr/bin/convert
[[ -x $CONVERT ]] || CONVERT=$(command -v convert || true)
[[ -n $CONVERT ]] || { echo "SKIP: ImageMagick convert is not installed"; exit 77; }
for tool in xvfb-run xwd xdotool; do
    command -v "$tool" >/dev/null || { echo "SKIP: $tool is not installed"; exit 77; }
done
if [[ -z "${BUBBLE_IN_XVFB:-}" ]]; then
    # -br: a black root window, so whatever is not the viewer reads as black.
    exec env BUBBLE_IN_XVFB=1 xvfb-run -a -s "-screen 0 1280x720x24 -br" bash "$0" "$@"
fi

SCRATCH=$(mktemp -d)
VIEWER_PID=
cleanup() { [[ -n $VIEWER_PID ]] && kill "$VIEWER_PID" 2>/dev/null; rm -rf "$SCRATCH"; }
trap cleanup EXIT
failed=0
passed=0

wait_for_line() { # wait_for_line FILE PATTERN SECONDS
    for _ in $(seq 1 $(($3 * 10))); do
        grep -qE "$2" "$1" && return 0
        sleep 0.1
    done
    return 1
}

screenshot() { xwd -root -silent | "$CONVERT" xwd:- "$1"; }

# pixel FILE X Y -> "R G B" (0-255)
pixel() { "$CONVERT" "$1" -format "%[fx:int(255*p{$2,$3}.r)] %[fx:int(255*p{$2,$3}.g)] %[fx:int(255*p{$2,$3}.b)]" info:; }

expect_pixel() { # expect_pixel FILE X Y R G B TOLERANCE WHAT
    local got
    read -r -a got <<<"$(pixel "$1" "$2" "$3")"
    local ok=1
    for i in 0 1 2; do
        want=$(eval echo "\${$((4 + i))}")
        local diff=$((got[i] - want))
        ((diff < 0)) && diff=$((-diff))
        ((diff > $7)) && ok=0
    done
    if ((ok)); then passed=$((passed + 1)); else
        failed=$((failed + 1))
        echo "FAIL: $8: pixel ($2,$3) is ${got[*]}, want $4 $5 $6 (+-$7)"
    fi
}

"$BUBBLE" view --validate --size 800x600 >"$SCRATCH/viewer.log" 2>&1 &
VIEWER_PID=$!
if ! wait_for_line "$SCRATCH/viewer.log" "presented 10 frames at 800x600" 60; then
    echo "FAIL: the viewer did not present frames"; cat "$SCRATCH/viewer.log"; exit 1
fi
passed=$((passed + 1))
screenshot "$SCRATCH/shot1.png"
# Without a window manager the window sits at the origin. The triangle's centroid mixes red,
# green and blue equally (linear 1/3 -> sRGB 156) whatever its angle; the top-left corner is sky.
expect_pixel "$SCRATCH/shot1.png" 400 300 156 156 156 6 "triangle centre"
expect_pixel "$SCRATCH/shot1.png" 3 3 124 160 218 10 "sky at the top"
expect_pixel "$SCRATCH/shot1.png" 1000 650 0 0 0 0 "outside the window"

# Resize from outside, as a window manager would: the swapchain must follow.
window=$(xdotool search --sync --name '^bubble$' | head -1)
xdotool windowsize "$window" 400 300
sleep 2
screenshot "$SCRATCH/shot2.png"
expect_pixel "$SCRATCH/shot2.png" 200 150 156 156 156 6 "triangle centre after resize"
expect_pixel "$SCRATCH/shot2.png" 600 450 0 0 0 0 "the old area is gone after resize"

# Quit with a key; the viewer exits cleanly.
xdotool key --window "$window" q
for _ in $(seq 1 100); do kill -0 "$VIEWER_PID" 2>/dev/null || break; sleep 0.1; done
if wait "$VIEWER_PID"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: the viewer did not exit cleanly on Q"; fi
VIEWER_PID=
if grep -q "validation error" "$SCRATCH/viewer.log"; then
    failed=$((failed + 1)); echo "FAIL: validation errors:"; cat "$SCRATCH/viewer.log"
else passed=$((passed + 1)); fi

# Keep the screenshots where people can look at them.
if [[ -n ${BUBBLE_TEST_ARTIFACTS:-} ]]; then mkdir -p "$BUBBLE_TEST_ARTIFACTS" && cp "$SCRATCH"/shot*.png "$BUBBLE_TEST_ARTIFACTS/"; fi
echo "$passed passed, $failed failed"
((failed == 0))
