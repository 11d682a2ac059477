#!/usr/bin/env python3
"""Writes a flat mesh of high valence as glTF: `disc N OUT` (N quads around one vertex, as
triangle pairs), `fan N OUT` (N triangles around one vertex), `star N OUT [INNER]` (an
N-pointed star polygon, inner corners at INNER of the outer radius, default 0.4, as one
FB_ngon_encoding n-gon: 2N quads around its face point once refined)."""
import json
import math
import sys

from gltf_mesh import mesh_doc

kind, count, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
inner = float(sys.argv[4]) if len(sys.argv) > 4 else 0.4


def ring(n, radius, phase=0.0):
    return [(radius * math.cos(2 * math.pi * (k + phase) / n), radius * math.sin(2 * math.pi * (k + phase) / n), 0.0)
            for k in range(n)]


ngon = False
if kind == "disc":
    positions = [(0.0, 0.0, 0.0)] + ring(count, 0.6) + ring(count, 1.0, 0.5)
    indices = []
    for k in range(count):
        p, q, p2 = 1 + k, 1 + count + k, 1 + (k + 1) % count
        indices += [0, p, q, 0, q, p2]
elif kind == "fan":
    positions = [(0.0, 0.0, 0.0)] + ring(count, 1.0)
    indices = [i for k in range(count) for i in (0, 1 + k, 1 + (k + 1) % count)]
elif kind == "star":
    positions = [(r * math.cos(math.pi * k / count), r * math.sin(math.pi * k / count), 0.0)
                 for k in range(2 * count) for r in [1.0 if k % 2 == 0 else inner]]
    indices = [i for k in range(1, 2 * count - 1) for i in (0, k, k + 1)]  # FB_ngon_encoding's fan
    ngon = True
else:
    sys.exit(f"unknown kind {kind}: disc, fan or star")

doc = mesh_doc(positions, indices)
if ngon:
    doc["meshes"][0]["primitives"][0]["extensions"] = {"FB_ngon_encoding": {}}
    doc["extensionsUsed"] = ["FB_ngon_encoding"]
json.dump(doc, open(out, "w"))
