#!/usr/bin/env python3
"""docs/scene-format.md's table of extras.bubble keys is the loader's: every key the loader reads
is in it, every key in it is read (a scene setting them all loads without an unknown-key warning).

    scene_keys_test.py BUBBLE SOURCE_DIR
"""
import json
import pathlib
import re
import subprocess
import sys
import tempfile

bubble, source = sys.argv[1], pathlib.Path(sys.argv[2])
doc = (source / "docs/scene-format.md").read_text()
table = dict(re.findall(r"^\| `(\w+)` \| ([^|]+) \|", doc, re.M))
loader = (source / "renderer/scene/scene_settings.cpp").read_text()
physics = (source / "renderer/scene/scene_settings.h").read_text()
read = set(re.findall(r'key == "(\w+)"', loader)) | set(re.findall(r'\{"(\w+)", &FluidParams::', physics))
failures = [f"the loader reads extras.bubble.{k}, docs/scene-format.md does not list it" for k in sorted(read - set(table))]
failures += [f"docs/scene-format.md lists {k}, the loader does not read it" for k in sorted(set(table) - read)]


def example(key, value):
    """A value in the documented range: its lower end (a film of some thickness)."""
    if key == "thickness_max_nm":
        return 1000.0
    if key == "model":
        return "stam"
    if value.startswith("true or false"):
        return True
    if value.startswith("[x, y, z]"):
        return [0.0, 0.0, 0.0]
    if m := re.match(r"(\S+) to ", value):
        return float(m.group(1))
    return None


with tempfile.TemporaryDirectory() as scratch:
    gltf = json.loads((source / "scenes/cube.gltf").read_text())
    settings = {k: example(k, v) for k, v in table.items() if example(k, v) is not None}
    if "resolution" in settings:
        settings["resolution"] = int(settings["resolution"])
    gltf["scenes"][gltf.get("scene", 0)].setdefault("extras", {})["bubble"] = settings
    scene = pathlib.Path(scratch) / "all_keys.gltf"
    scene.write_text(json.dumps(gltf))
    run = subprocess.run([bubble, "simulate", str(scene), "--steps", "1"], capture_output=True, text=True)
    if run.returncode != 0 or "not a bubble setting" in run.stderr:
        failures.append(f"a scene with every documented key ({sorted(settings)}) did not load cleanly "
                        f"(exit {run.returncode}): {run.stderr.strip()}")

for failure in failures:
    print("FAIL:", failure)
print(f"{len(table)} documented keys, {len(read)} read by the loader, {len(failures)} problems")
sys.exit(1 if failures else 0)
