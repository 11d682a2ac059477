#!/usr/bin/env bash
# The viewer in a real X window under Xvfb: it presents frames, a screenshot of the X screen
# shows the bubble (sky above, ground below, structure in between), the swapchain follows a
# resize, a mouse drag stirs, the panel pauses and hides, B + click bursts, and R, S and Q work.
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

(cd "$SCRATCH" && exec "$BUBBLE" view --validate --size 800x600) >"$SCRATCH/viewer.log" 2>&1 &
VIEWER_PID=$!
if ! wait_for_line "$SCRATCH/viewer.log" "presented 10 frames at 800x600" 120; then
    echo "FAIL: the viewer did not present frames"; cat "$SCRATCH/viewer.log"; exit 1
fi
passed=$((passed + 1))
screenshot "$SCRATCH/shot1.png"
# Without a window manager the window sits at the origin: bright sky above the horizon, the
# dark tiled ground below it, the bubble in the middle (its colours vary), black outside.
brightness() { "$CONVERT" "$1" -crop "$4x$4+$2+$3" -colorspace gray -format "%[fx:int(255*mean)]" info:; }
spread() { "$CONVERT" "$1" -crop "$4x$4+$2+$3" -format "%[fx:int(255*standard_deviation)]" info:; }
expect_range() { # expect_range VALUE LOW HIGH WHAT
    if (($1 >= $2 && $1 <= $3)); then passed=$((passed + 1)); else
        failed=$((failed + 1)); echo "FAIL: $4: $1 not in [$2, $3]"; fi
}
expect_range "$(brightness "$SCRATCH/shot1.png" 20 20 40)" 200 255 "sky at the top"
expect_range "$(brightness "$SCRATCH/shot1.png" 20 540 40)" 10 130 "ground at the bottom"
expect_range "$(spread "$SCRATCH/shot1.png" 330 230 140)" 12 255 "structure in the bubble"
expect_pixel "$SCRATCH/shot1.png" 1000 650 0 0 0 0 "outside the window"

# Stir with a real drag across the bubble; the viewer keeps going.
xdotool mousemove 380 300 mousedown 1 mousemove 420 280 sleep 0.3 mousemove 460 260 sleep 0.3 mousemove 500 250 mouseup 1
# Resize from outside, as a window manager would: the swapchain must follow.
window=$(xdotool search --sync --name '^bubble' | head -1)
xdotool windowsize "$window" 400 300
# A loaded machine may take a while to present at the new size: wait for the sky to show.
for _ in $(seq 1 30); do
    sleep 1
    screenshot "$SCRATCH/shot2.png"
    (($("$CONVERT" "$SCRATCH/shot2.png" -crop 20x20+10+10 -colorspace gray -format "%[fx:int(255*mean)]" info:) >= 200)) && break
done
expect_range "$(brightness "$SCRATCH/shot2.png" 10 10 20)" 200 255 "sky after resize"
expect_range "$(brightness "$SCRATCH/shot2.png" 10 270 20)" 10 130 "ground after resize"
expect_pixel "$SCRATCH/shot2.png" 600 450 0 0 0 0 "the old area is gone after resize"

# The parameter panel sits at the top right: its "paused" box pauses the flow (the title
# says so), and H hides the panel.
screenshot "$SCRATCH/panel_shown.png"
xdotool mousemove 122 78 click 1
for _ in $(seq 1 100); do xdotool getwindowname "$window" | grep -q "(paused)" && break; sleep 0.1; done
xdotool getwindowname "$window" | grep -q "(paused)" && passed=$((passed + 1)) ||
    { failed=$((failed + 1)); echo "FAIL: the panel's paused box did not pause: $(xdotool getwindowname "$window")"; }
xdotool key --window "$window" h
sleep 2
screenshot "$SCRATCH/panel_hidden.png"
panel_change=$("$CONVERT" "$SCRATCH/panel_shown.png" "$SCRATCH/panel_hidden.png" -crop 200x100+180+90 -compose difference \
    -composite -colorspace gray -format "%[fx:int(255*mean)]" info:)
expect_range "$panel_change" 8 255 "H hides the panel"

# B and a click on the film burst it there (the title says so, even paused); R brings a fresh
# bubble back.
xdotool key --window "$window" b
xdotool mousemove 200 150 click 1
wait_for_line "$SCRATCH/viewer.log" "the film bursts at" 30 && passed=$((passed + 1)) ||
    { failed=$((failed + 1)); echo "FAIL: B + click did not burst the film"; }
for _ in $(seq 1 100); do xdotool getwindowname "$window" | grep -q "bursting" && break; sleep 0.1; done
xdotool getwindowname "$window" | grep -q "bursting" && passed=$((passed + 1)) ||
    { failed=$((failed + 1)); echo "FAIL: the title does not say bursting: $(xdotool getwindowname "$window")"; }
xdotool key --window "$window" r
for _ in $(seq 1 100); do xdotool getwindowname "$window" | grep -qv "bursting" && break; sleep 0.1; done
xdotool getwindowname "$window" | grep -qv "bursting" && passed=$((passed + 1)) ||
    { failed=$((failed + 1)); echo "FAIL: R did not bring the bubble back: $(xdotool getwindowname "$window")"; }

# S saves a screenshot; Q quits cleanly.
xdotool key --window "$window" s
wait_for_line "$SCRATCH/viewer.log" "saved out/screenshot_0.png" 60 && [[ -s "$SCRATCH/out/screenshot_0.png" ]] &&
    passed=$((passed + 1)) ||
    { failed=$((failed + 1)); echo "FAIL: S saved no screenshot"; }
xdotool key --window "$window" q
for _ in $(seq 1 200); do kill -0 "$VIEWER_PID" 2>/dev/null || break; sleep 0.1; done
if wait "$VIEWER_PID"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: the viewer did not exit cleanly on Q"; cat "$SCRATCH/viewer.log"; fi
VIEWER_PID=
if grep -q "validation error" "$SCRATCH/viewer.log"; then
    failed=$((failed + 1)); echo "FAIL: validation errors:"; cat "$SCRATCH/viewer.log"
else passed=$((passed + 1)); fi

# Scripted: --frames N --screenshot FILE renders the same view offscreen.
"$BUBBLE" view --validate --size 320x240 --frames 5 --screenshot "$SCRATCH/scripted.png" >/dev/null 2>&1 &&
    [[ -s "$SCRATCH/scripted.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL: --screenshot"; }

# --screenshot-ui: the window as it is, the panel over the top right (the offscreen screenshot
# has the sky there).
"$BUBBLE" view --validate --size 320x240 --frames 5 --screenshot-ui --screenshot "$SCRATCH/scripted_ui.png" >/dev/null 2>&1 &&
    [[ -s "$SCRATCH/scripted_ui.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL: --screenshot-ui"; }
panel_shown=$("$CONVERT" "$SCRATCH/scripted.png" "$SCRATCH/scripted_ui.png" -crop 80x60+230+10 -compose difference \
    -composite -colorspace gray -format "%[fx:int(255*mean)]" info:)
expect_range "$panel_shown" 8 255 "--screenshot-ui shows the panel"

# Keep the screenshots where people can look at them.
if [[ -n ${BUBBLE_TEST_ARTIFACTS:-} ]]; then mkdir -p "$BUBBLE_TEST_ARTIFACTS" && cp "$SCRATCH"/*.png "$BUBBLE_TEST_ARTIFACTS/"; fi
echo "$passed passed, $failed failed"
((failed == 0))
