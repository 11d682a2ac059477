#!/usr/bin/env python3
"""scenes/cube.gltf (or another scene of one mesh) with a morph target that stretches it along y, and an animation "stretch"
whose weight goes 0 -> 1 -> 0 over two seconds (LINEAR).

    make_animated_gltf.py SCENES_DIR OUT.gltf [SCENE.gltf]
"""
import base64
import json
import struct
import sys

doc = json.load(open(f"{sys.argv[1]}/{sys.argv[3] if len(sys.argv) > 3 else 'cube.gltf'}"))
positions = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
uri = doc["buffers"][0]["uri"]
data = base64.b64decode(uri.split(",", 1)[1])
view = doc["bufferViews"][positions["bufferView"]]
start = view.get("byteOffset", 0) + positions.get("byteOffset", 0)
xyz = [struct.unpack_from("<3f", data, start + 12 * v) for v in range(positions["count"])]


def add(values, fmt, count, type_):
    raw = b"".join(struct.pack(fmt, *v) for v in values)
    doc["buffers"].append({"byteLength": len(raw), "uri": "data:application/octet-stream;base64," + base64.b64encode(raw).decode()})
    doc["bufferViews"].append({"buffer": len(doc["buffers"]) - 1, "byteLength": len(raw)})
    doc["accessors"].append({"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": count, "type": type_})
    return len(doc["accessors"]) - 1


target = add([(0.0, y, 0.0) for _, y, _ in xyz], "<3f", len(xyz), "VEC3")  # y doubles at weight 1
doc["accessors"][target]["min"] = [0, min(y for _, y, _ in xyz), 0]
doc["accessors"][target]["max"] = [0, max(y for _, y, _ in xyz), 0]
doc["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": target}]
doc["meshes"][0]["weights"] = [0.0]
times = add([(0.0,), (1.0,), (2.0,)], "<f", 3, "SCALAR")
doc["accessors"][times]["min"], doc["accessors"][times]["max"] = [0.0], [2.0]
weights = add([(0.0,), (1.0,), (0.0,)], "<f", 3, "SCALAR")
doc["animations"] = [{"name": "stretch", "samplers": [{"input": times, "output": weights, "interpolation": "LINEAR"}],
                      "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]
json.dump(doc, open(sys.argv[2], "w"))
