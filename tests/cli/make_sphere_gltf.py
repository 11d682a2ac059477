#!/usr/bin/env python3
"""Writes a UV sphere of radius 1 as glTF: `SECTORS STACKS OUT`, quads (as triangle pairs)
between the stacks and a fan of triangles around each pole, about SECTORS x STACKS faces (88 x 91:
7700 patches). Next to the poles the rings may hold fewer vertices (see sizes below), a ring of
half the vertices of the next joined to it by three triangles a segment."""
import json
import math
import sys

from gltf_mesh import mesh_doc

sectors, stacks, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
if sectors < 3 or stacks < 5:
    sys.exit("a UV sphere needs 3 sectors and 5 stacks at least")

# Vertices of each ring j = 1 .. stacks - 1: SECTORS, but for the flow's limit of valence 32 the
# poles' fans hold fewer (SECTORS halved until 32 or less), each ring after twice the one before
# up to SECTORS.
sizes = [sectors] * (stacks - 1)
fan = sectors
while fan > 32 and fan % 2 == 0:
    fan //= 2
doublings = 0
while fan << doublings < sectors:
    doublings += 1
for k in range(doublings):
    sizes[k] = sizes[-1 - k] = fan << k
positions = [(0.0, 1.0, 0.0)]
first = []
for j, size in enumerate(sizes, start=1):
    polar = math.pi * j / stacks
    first.append(len(positions))
    for k in range(size):
        azimuth = 2 * math.pi * k / size
        positions.append((math.sin(polar) * math.cos(azimuth), math.cos(polar), math.sin(polar) * math.sin(azimuth)))
positions.append((0.0, -1.0, 0.0))
south = len(positions) - 1


def ring(j, k):  # vertex k of ring j (0-based)
    return first[j] + k % sizes[j]


indices = []
for k in range(sizes[0]):
    indices += [0, ring(0, k + 1), ring(0, k)]
for k in range(sizes[-1]):
    indices += [south, ring(len(sizes) - 1, k), ring(len(sizes) - 1, k + 1)]
for j in range(len(sizes) - 1):
    a, b = j, j + 1
    if sizes[a] == sizes[b]:
        for k in range(sizes[a]):
            p, q, r, s = ring(a, k), ring(a, k + 1), ring(b, k + 1), ring(b, k)
            indices += [p, q, r, p, r, s]
        continue
    small, large = (a, b) if sizes[a] < sizes[b] else (b, a)
    for k in range(sizes[small]):  # a segment of the smaller ring over two of the larger
        s0, s1, l0, l1, l2 = ring(small, k), ring(small, k + 1), ring(large, 2 * k), ring(large, 2 * k + 1), ring(large, 2 * k + 2)
        tris = [(s0, l1, l0), (s0, s1, l1), (s1, l2, l1)]
        if small > large:
            tris = [(x, z, y) for x, y, z in tris]
        for t in tris:
            indices += list(t)
json.dump(mesh_doc(positions, indices), open(out, "w"))
