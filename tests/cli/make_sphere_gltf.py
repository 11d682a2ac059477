#!/usr/bin/env python3
"""Writes a UV sphere of radius 1 as glTF, as Blender and bevy make it: `SECTORS STACKS OUT`,
quads (as triangle pairs) between the stacks and a fan of triangles around each pole, SECTORS x
STACKS faces (88 x 91: about 8000, thousands of patches)."""
import json
import math
import sys

from gltf_mesh import mesh_doc

sectors, stacks, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
if sectors < 3 or stacks < 3:
    sys.exit("a UV sphere needs 3 sectors and 3 stacks at least")

positions = [(0.0, 1.0, 0.0)]
for j in range(1, stacks):
    polar = math.pi * j / stacks
    for k in range(sectors):
        azimuth = 2 * math.pi * k / sectors
        positions.append((math.sin(polar) * math.cos(azimuth), math.cos(polar), math.sin(polar) * math.sin(azimuth)))
positions.append((0.0, -1.0, 0.0))
south = len(positions) - 1


def ring(j, k):  # vertex k of ring j (1 .. stacks - 1)
    return 1 + (j - 1) * sectors + k % sectors


indices = []
for k in range(sectors):
    indices += [0, ring(1, k + 1), ring(1, k)]
    indices += [south, ring(stacks - 1, k), ring(stacks - 1, k + 1)]
for j in range(1, stacks - 1):
    for k in range(sectors):
        a, b, c, d = ring(j, k), ring(j, k + 1), ring(j + 1, k + 1), ring(j + 1, k)
        indices += [a, b, c, a, c, d]
json.dump(mesh_doc(positions, indices), open(out, "w"))
