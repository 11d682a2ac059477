# `bubble info --pipelines` on RADV's null hardware (RADV_FORCE_FAMILY: compiles, cannot run):
# every pipeline built, no spills, and the ordinary device choice never picks that device.
# Skipped (77) where RADV is not installed. Usage: pipelines_test.sh PATH_TO_BUBBLE
set -u
BUBBLE=${1:?usage: $0 PATH_TO_BUBBLE}
SHADERS=$(cd "$(dirname "$0")/../../shaders" && pwd)
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
source "$(dirname "$0")/expect.sh"

if ! RADV_FORCE_FAMILY=navi21 "$BUBBLE" info 2>/dev/null | grep -q 'Null hardware (RADV NAVI21)'; then
    echo "skipped: no RADV null device (Debian package mesa-vulkan-drivers)"
    exit 77
fi

# With RADV_FORCE_FAMILY set, plain `info` neither crashes nor picks the device that cannot run.
expect 0 '^device: +llvmpipe' -- env -u BUBBLE_DEVICE RADV_FORCE_FAMILY=navi21 "$BUBBLE" info
expect 3 "cannot be used: no memory heaps" -- env RADV_FORCE_FAMILY=navi21 "$BUBBLE" info --device navi21
# The device profile in use, and a clear error for one that does not exist.
expect 0 '"name": "cpu"' -- "$BUBBLE" info --json --device llvmpipe
expect 0 '"column_rows": 1' -- "$BUBBLE" info --json --device llvmpipe --profile discrete
expect 2 "--profile: no profile 'bogus'; the profiles: cpu, discrete, integrated" -- "$BUBBLE" info --profile bogus
expect 2 "--profile: no profile 'bogus'" -- "$BUBBLE" simulate --steps 1 --resolution 16 --profile bogus
# lavapipe has no statistics: the pipelines are built and listed all the same.
expect 0 '"pipeline": "flow.advect.mode0"' -- "$BUBBLE" info --pipelines --json --device llvmpipe

# every_pipeline JSON [MAX_VGPRS]: each compute shader has its pipelines, each graphics pipeline a
# vertex and a fragment executable, every compute one a compute executable, nothing spills, and
# no flow kernel takes more than MAX_VGPRS VGPRs (where given).
every_pipeline() {
    python3 - "$1" "$SHADERS" "${2:-0}" <<'PY'
import json, os, sys
entries = json.load(open(sys.argv[1]))
shaders = sys.argv[2]
max_vgprs = int(sys.argv[3])
names = {e["pipeline"] for e in entries}
stages = {}
for e in entries: stages.setdefault(e["pipeline"], set()).add(e["stage"])
wanted = []
for folder, prefix in (("fluid", "flow."), ("burst", "burst."), ("subdiv", "subdiv.")):
    for f in sorted(os.listdir(os.path.join(shaders, folder))):
        if not f.endswith(".comp.glsl"): continue
        base = f[: -len(".comp.glsl")]
        if folder == "burst": base = base[len("burst_"):]
        if base == "multigrid_level":
            wanted += [prefix + "multigrid_%s_%s" % (k, p) for k in ("smooth", "restrict", "prolong") for p in ("whole", "interior", "ghosts")]
        else:
            wanted.append(prefix + base)
wanted += ["render." + p for p in ("sky", "sky_kept", "sky_single", "droplets", "tonemap", "tonemap_samples")]
wanted += ["render.film0.far", "render.film0.near"]
bad = [w for w in wanted if not any(n == w or n.startswith((w + ".", w + "_")) for n in names)]
for n, s in stages.items():
    want = {"compute"} if not n.startswith("render.") else {"vertex", "fragment"}
    if s != want: bad.append("%s has stages %s" % (n, sorted(s)))
for e in entries:
    for k in ("Spilled VGPRs", "Spilled SGPRs"):
        if e["statistics"].get(k, 0) != 0: bad.append("%s %s spills %s" % (e["pipeline"], e["stage"], e["statistics"][k]))
    if "VGPRs" not in e["statistics"]: bad.append("%s %s: no VGPRs statistic" % (e["pipeline"], e["stage"]))
    elif max_vgprs and e["pipeline"].startswith("flow.") and e["statistics"]["VGPRs"] > max_vgprs:
        bad.append("%s takes %d VGPRs, more than %d" % (e["pipeline"], e["statistics"]["VGPRs"], max_vgprs))
if bad:
    print("\n".join(bad)); sys.exit(1)
# The table docs/performance.md keeps: VGPRs per flow kernel.
for e in entries:
    if e["pipeline"].startswith("flow."): print("  %-42s %4d" % (e["pipeline"], e["statistics"]["VGPRs"]))
PY
}

# Under each device profile (--profile); with the GPU's (discrete) on RDNA2, no flow kernel above
# 128 VGPRs (several waves a SIMD).
for family in navi21 vega10; do
    for profile in cpu discrete; do
        run="$family, profile $profile"
        expect 0 '' -- env RADV_FORCE_FAMILY=$family BUBBLE_DEVICE= "$BUBBLE" info --pipelines --json --device $family --profile $profile
        RADV_FORCE_FAMILY=$family "$BUBBLE" info --pipelines --json --device $family --profile $profile >"$SCRATCH/$family.json" 2>"$SCRATCH/$family.err"
        max_vgprs=0
        if [[ $family == navi21 && $profile == discrete ]]; then max_vgprs=128; fi
        echo "$run: VGPRs per flow kernel"
        check "$run: every pipeline, no spills" every_pipeline "$SCRATCH/$family.json" $max_vgprs
        check "$run: no warnings" test ! -s "$SCRATCH/$family.err"
    done
done
finish
