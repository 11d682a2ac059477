#!/usr/bin/env python3
"""How alive and how fine a film looks, measured the way a viewer sees it.

For each scene: two frames one simulated second apart after WARMUP seconds (320x240,
--background none, so the film's pixels are those with alpha), and the share of film pixels
whose colour changes by more than 2/255; then `simulate` for SETTLE seconds at the scene's
default resolution, its `thickness_gradient_nm_per_mm`, and how much more the thickness changes
over two cells than over one (about 2 for a pattern the grid resolves, about 1 for cell noise).

    scripts/film_liveliness.py BUBBLE SCENE... [--warmup 10] [--settle 30] [--json OUT]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from collections import defaultdict


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"film_liveliness: {' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
    return result.stdout


def rgba(path):
    """The frame's pixels as bytes, RGBA, 8 bits (ImageMagick decodes the PNG)."""
    return subprocess.run(["convert", path, "-depth", "8", "rgba:-"], capture_output=True, check=True).stdout


def changed_share(first, second):
    film = changed = 0
    for k in range(0, len(first), 4):
        if first[k + 3] == 0 and second[k + 3] == 0:
            continue
        film += 1
        if max(abs(first[k + c] - second[k + c]) for c in range(3)) > 2:
            changed += 1
    return changed / film if film else 0.0


def resolved_ratio(cells_csv):
    """Mean |h(i+2) - h(i)| over mean |h(i+1) - h(i)| along both directions of every patch."""
    grid = defaultdict(dict)
    with open(cells_csv) as f:
        for row in csv.DictReader(f):
            grid[int(row["patch"])][(int(row["i"]), int(row["j"]))] = float(row["thickness_nm"])
    one = two = 0.0
    for cells in grid.values():
        for (i, j), h in cells.items():
            for di, dj in ((1, 0), (0, 1)):
                near, far = cells.get((i + di, j + dj)), cells.get((i + 2 * di, j + 2 * dj))
                if near is not None and far is not None:
                    one += abs(near - h)
                    two += abs(far - h)
    return two / one if one > 0 else math.nan


def measure(bubble, scene, warmup, settle, scratch):
    stats_path = os.path.join(scratch, "dt.json")
    run([bubble, "simulate", scene, "--steps", "1", "--resolution", "16", "--stats", stats_path])
    dt = json.load(open(stats_path))["dt_s"]
    pattern = os.path.join(scratch, "frame_%d.png")
    run([bubble, "render", scene, "--size", "320x240", "--background", "none", "--frames", "2",
         "--prewarm", str(round(warmup / dt)), "--steps-per-frame", str(round(1.0 / dt)), "--out", pattern])
    share = changed_share(rgba(pattern % 0), rgba(pattern % 1))
    cells_path = os.path.join(scratch, "cells.csv")
    run([bubble, "simulate", scene, "--steps", str(round(settle / dt)), "--stats", stats_path, "--dump-cells", cells_path])
    stats = json.load(open(stats_path))
    return {
        "scene": os.path.basename(scene),
        "changed_pixels_per_second": share,
        "thickness_gradient_nm_per_mm": stats["thickness_gradient_nm_per_mm"],
        "two_cell_over_one_cell": resolved_ratio(cells_path),
        "resolution": stats["resolution"],
        "thickness_min_nm": stats["thickness_min_nm"],
        "thickness_max_nm": stats["thickness_max_nm"],
        "enstrophy": stats["enstrophy"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bubble")
    parser.add_argument("scenes", nargs="+")
    parser.add_argument("--warmup", type=float, default=10.0, help="simulated seconds before the two frames")
    parser.add_argument("--settle", type=float, default=30.0, help="simulated seconds before the gradient")
    parser.add_argument("--json", help="write the figures here too")
    args = parser.parse_args()
    results = []
    with tempfile.TemporaryDirectory() as scratch:
        for scene in args.scenes:
            r = measure(args.bubble, scene, args.warmup, args.settle, scratch)
            results.append(r)
            print(f"{r['scene']:>24}: {100 * r['changed_pixels_per_second']:5.1f}% of film pixels change a second, "
                  f"{r['thickness_gradient_nm_per_mm']:6.1f} nm/mm at {r['resolution']} cells a side "
                  f"(two cells / one: {r['two_cell_over_one_cell']:.2f}), "
                  f"{r['thickness_min_nm']:.0f}-{r['thickness_max_nm']:.0f} nm", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
