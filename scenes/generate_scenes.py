#!/usr/bin/env python3
"""Writes the glTF scenes in this folder (python3 generate_scenes.py). Standard library only.

Each scene exercises a different part of the loader and the surface: split seam vertices,
triangle pairs in and out of order, strips, several primitives, node transforms, n-gons via
FB_ngon_encoding, extraordinary vertices, genus 1, and an open boundary.
"""
import base64
import json
import math
import random
import struct
from pathlib import Path

HERE = Path(__file__).resolve().parent


class Builder:
    def __init__(self):
        self.blob = bytearray()
        self.gltf = {"asset": {"version": "2.0", "generator": "bubble scenes/generate_scenes.py"},
                     "buffers": [], "bufferViews": [], "accessors": [], "meshes": [], "nodes": [],
                     "scenes": [{"nodes": []}], "scene": 0}

    def _view(self, data, target):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.gltf["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data),
                                         "target": target})
        self.blob += data
        return len(self.gltf["bufferViews"]) - 1

    def positions(self, points):
        data = b"".join(struct.pack("<3f", *p) for p in points)
        view = self._view(data, 34962)
        lo = [min(p[i] for p in points) for i in range(3)]
        hi = [max(p[i] for p in points) for i in range(3)]
        self.gltf["accessors"].append({"bufferView": view, "componentType": 5126, "count": len(points),
                                       "type": "VEC3", "min": lo, "max": hi})
        return len(self.gltf["accessors"]) - 1

    def normals(self, normals):
        view = self._view(b"".join(struct.pack("<3f", *n) for n in normals), 34962)
        self.gltf["accessors"].append({"bufferView": view, "componentType": 5126, "count": len(normals),
                                       "type": "VEC3"})
        return len(self.gltf["accessors"]) - 1

    def indices(self, indices):
        wide = max(indices) > 65535
        data = b"".join(struct.pack("<I" if wide else "<H", i) for i in indices)
        view = self._view(data, 34963)
        self.gltf["accessors"].append({"bufferView": view, "componentType": 5125 if wide else 5123,
                                       "count": len(indices), "type": "SCALAR"})
        return len(self.gltf["accessors"]) - 1

    def mesh(self, name, primitives):
        self.gltf["meshes"].append({"name": name, "primitives": primitives})
        return len(self.gltf["meshes"]) - 1

    def node(self, mesh, **transform):
        self.gltf["nodes"].append(dict(mesh=mesh, **transform))
        self.gltf["scenes"][0]["nodes"].append(len(self.gltf["nodes"]) - 1)

    def write_gltf(self, name):
        out = dict(self.gltf)
        out["buffers"] = [{"byteLength": len(self.blob),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()}]
        (HERE / name).write_text(json.dumps(out, indent=1) + "\n")

    def write_glb(self, name):
        out = dict(self.gltf)
        out["buffers"] = [{"byteLength": len(self.blob)}]
        js = json.dumps(out).encode()
        js += b" " * (-len(js) % 4)
        blob = bytes(self.blob) + b"\0" * (-len(self.blob) % 4)
        body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(blob), 0x004E4942) + blob
        (HERE / name).write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def quads_to_triangles(quads, style, rng=None):
    """Triangulate quads as exporters do: 'pairs' (in order), 'alternate' (other diagonal on odd
    quads), 'fan'; shuffled when rng is given."""
    tris = []
    for k, (a, b, c, d) in enumerate(quads):
        if style == "alternate" and k % 2:
            tris += [(b, c, d), (b, d, a)]
        else:
            tris += [(a, b, c), (a, c, d)]
    if rng:
        rng.shuffle(tris)
    return [i for t in tris for i in t]


def cube(path_gltf, path_glb):
    """The seed's cube: six quads, eight valence-3 vertices. Vertices are split per face with
    their normals, as Blender exports them, so the loader must weld them."""
    b = Builder()
    faces = [((1, 0, 0), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1)), ((0, 1, 0), (0, 0, 1)),
             ((0, -1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 0)), ((0, 0, -1), (0, 1, 0))]
    points, normals, quads = [], [], []
    for n, t in faces:
        s = (n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0])  # n x t
        base = len(points)
        for (i, j) in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            points.append(tuple(n[k] + i * t[k] + j * s[k] for k in range(3)))
            normals.append(n)
        quads.append((base, base + 1, base + 2, base + 3))
    prim = {"attributes": {"POSITION": b.positions(points), "NORMAL": b.normals(normals)},
            "indices": b.indices(quads_to_triangles(quads, "pairs")), "mode": 4}
    b.node(b.mesh("cube", [prim]))
    b.write_gltf(path_gltf)
    b.write_glb(path_glb)


def sphere_quads(n):
    """Every cube face split into n x n quads, projected onto the unit sphere: points, quads."""
    index = {}
    points, quads = [], []

    def vertex(p):
        key = tuple(round(c, 6) for c in p)
        if key not in index:
            r = math.sqrt(sum(c * c for c in p))
            index[key] = len(points)
            points.append(tuple(c / r for c in p))
        return index[key]

    for axis in range(3):
        for sign in (-1, 1):
            for i in range(n):
                for j in range(n):
                    def at(a, c):
                        p = [0.0, 0.0, 0.0]
                        p[axis] = sign
                        p[(axis + 1) % 3] = -1 + 2 * a / n
                        p[(axis + 2) % 3] = -1 + 2 * c / n
                        return vertex(p)
                    q = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1))
                    quads.append(q if sign > 0 else q[::-1])
    return points, quads


def film_studio(b):
    """The scene format's film and light: a soap-film material (KHR_materials_iridescence), a
    sun (KHR_lights_punctual) and a perspective camera, for nodes studio_view places."""
    b.gltf["materials"] = [{"name": "soap film", "extensions": {"KHR_materials_iridescence": {
        "iridescenceFactor": 1.0, "iridescenceIor": 1.34,
        "iridescenceThicknessMinimum": 250.0, "iridescenceThicknessMaximum": 1100.0}}}]
    b.gltf["extensionsUsed"] = ["KHR_materials_iridescence", "KHR_lights_punctual"]
    b.gltf["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": 1.5}]}}
    b.gltf["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.05}}]


def studio_view(b, camera_at, tilt_degrees):
    """The camera's node at `camera_at` looking along -z, tilted down by `tilt_degrees`, and the
    sun's from the upper left behind it (the light points along its local -z)."""
    tilt = math.radians(-tilt_degrees)
    b.gltf["nodes"].append({"camera": 0, "translation": camera_at,
                            "rotation": [math.sin(tilt / 2), 0.0, 0.0, math.cos(tilt / 2)]})
    b.gltf["scenes"][0]["nodes"].append(len(b.gltf["nodes"]) - 1)
    q = (-0.3, 0.3, 0.0, 0.905)
    norm = math.sqrt(sum(c * c for c in q))
    b.gltf["nodes"].append({"rotation": [c / norm for c in q], "extensions": {"KHR_lights_punctual": {"light": 0}}})
    b.gltf["scenes"][0]["nodes"].append(len(b.gltf["nodes"]) - 1)


def grid_sphere(path, n=3, seed=1):
    """A rounder bubble: every cube face split into n x n quads, projected onto the unit
    sphere; triangles with mixed diagonals, in shuffled order."""
    points, quads = sphere_quads(n)
    b = Builder()
    # The scene format: the film's material, a camera, a sun and bubble's settings in the
    # scene's extras.
    film_studio(b)
    prim = {"attributes": {"POSITION": b.positions(points)},
            "indices": b.indices(quads_to_triangles(quads, "alternate", random.Random(seed))), "mode": 4,
            "material": 0}
    b.node(b.mesh("bubble", [prim]), scale=[1.2, 1.2, 1.2])
    studio_view(b, [0.0, 0.6, 4.5], 8)  # 4.5 units out along +z, a little above
    # The chemomechanical film in SI units: a 5 cm bubble (radius 1.2 units), less surfactant than
    # the default (a decay length of about 15 cm: colour bands from top to bottom), spread evenly
    # (so the uneven initial film keeps its pattern for the air to swirl), slow evaporation so the
    # top thins towards black within minutes, the default air flow.
    b.gltf["scenes"][0]["extras"] = {"bubble": {"resolution": 32, "model": "chemomechanical", "metres_per_unit": 0.042,
                                                "surfactant": 2e-7, "uniform_surfactant": True,
                                                "evaporation": 6.0, "air_flow": 0.03,
                                                "dt": 0.0166667, "seed": 5, "exposure": 1.1}}
    b.write_gltf(path)


def bubbles(path, n=3):
    """Three round bubbles of different sizes side by side, each a node of its own (a film with
    its own volume, surfactant and burst); the small one thinner and with less surfactant."""
    points, quads = sphere_quads(n)
    b = Builder()
    film_studio(b)
    prim = {"attributes": {"POSITION": b.positions(points)},
            "indices": b.indices(quads_to_triangles(quads, "alternate")), "mode": 4, "material": 0}
    mesh = b.mesh("bubble", [prim])
    for name, radius, x, extras in (("large", 1.0, -1.3, None),
                                    ("medium", 0.7, 0.85, {"thickness_min_nm": 300.0, "thickness_max_nm": 800.0}),
                                    ("small", 0.45, 2.25, {"thickness_min_nm": 150.0, "thickness_max_nm": 600.0,
                                                           "surfactant": 1e-7})):
        b.node(mesh, name=name, translation=[x, 0.0, 0.0], scale=[radius] * 3)
        if extras:
            b.gltf["nodes"][-1]["extras"] = {"bubble": extras}
    studio_view(b, [0.45, 0.5, 6.0], 5)  # 6 units out along +z from the middle of the three
    b.gltf["scenes"][0]["extras"] = {"bubble": {"resolution": 32, "model": "chemomechanical", "metres_per_unit": 0.042,
                                                "surfactant": 2e-7, "uniform_surfactant": True, "air_flow": 0.03,
                                                "dt": 0.0166667, "seed": 5, "exposure": 1.1}}
    b.write_gltf(path)


def torus(path, major=12, minor=8, R=1.0, r=0.45):
    """Genus 1: one triangle strip per ring of quads (several primitives sharing one POSITION
    accessor), placed by a rotated node."""
    points = []
    for i in range(major):
        for j in range(minor):
            u, v = 2 * math.pi * i / major, 2 * math.pi * j / minor
            points.append(((R + r * math.cos(v)) * math.cos(u), r * math.sin(v), (R + r * math.cos(v)) * math.sin(u)))
    b = Builder()
    pos = b.positions(points)
    prims = []
    for j in range(minor):
        strip = []
        for i in range(major + 1):
            strip += [(i % major) * minor + (j + 1) % minor, (i % major) * minor + j]
        prims.append({"attributes": {"POSITION": pos}, "indices": b.indices(strip), "mode": 5})
    s = math.sin(math.radians(20) / 2)
    b.node(b.mesh("torus", prims), rotation=[s, 0.0, 0.0, math.cos(math.radians(20) / 2)])
    b.write_gltf(path)


def icosahedron(path):
    """Twenty triangles and twelve valence-5 vertices, given whole through FB_ngon_encoding:
    the base mesh is not all quads, so one uniform Catmull-Clark step makes it so."""
    t = (1 + math.sqrt(5)) / 2
    points = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
              (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    points = [tuple(c / math.sqrt(1 + t * t) for c in p) for p in points]
    tris = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
            (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
            (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    # FB_ngon_encoding: each polygon's triangles start with a vertex that differs from the
    # previous polygon's, so order the triangles accordingly.
    ordered, last = [], None
    remaining = tris[:]
    while remaining:
        pick = next(k for k, tr in enumerate(remaining) if tr[0] != last) if last is not None else 0
        tr = remaining.pop(pick)
        ordered.append(tr)
        last = tr[0]
    b = Builder()
    prim = {"attributes": {"POSITION": b.positions(points)}, "indices": b.indices([i for tr in ordered for i in tr]),
            "mode": 4, "extensions": {"FB_ngon_encoding": {}}}
    b.gltf["extensionsUsed"] = ["FB_ngon_encoding"]
    b.node(b.mesh("icosahedron", [prim]))
    b.write_gltf(path)


def ring_film(path, segments=8):
    """An open film spanning a ring frame: a 2 x 2 grid in the middle and a ring of quads out
    to a circle of radius 1. Its boundary (8 edges) is a wall for the flow."""
    points = [(x * 0.5, y * 0.5, 0.0) for y in (-1, 0, 1) for x in (-1, 0, 1)]
    quads = [(0, 1, 4, 3), (1, 2, 5, 4), (3, 4, 7, 6), (4, 5, 8, 7)]
    square = [0, 1, 2, 5, 8, 7, 6, 3]  # around the inner square, counter-clockwise
    outer = []
    for k in range(segments):
        x, y = points[square[k]][:2]
        a = math.atan2(y, x)
        outer.append(len(points))
        points.append((math.cos(a), math.sin(a), 0.0))
    for k in range(segments):
        a, b_ = square[k], square[(k + 1) % segments]
        quads.append((a, outer[k], outer[(k + 1) % segments], b_))
    b = Builder()
    prim = {"attributes": {"POSITION": b.positions(points)}, "indices": b.indices(quads_to_triangles(quads, "fan")),
            "mode": 4}
    b.node(b.mesh("film", [prim]), translation=[0.0, 0.2, 0.0])
    b.write_gltf(path)


if __name__ == "__main__":
    cube("cube.gltf", "cube.glb")
    grid_sphere("bubble.gltf")
    bubbles("bubbles.gltf")
    torus("torus.gltf")
    icosahedron("icosahedron.gltf")
    ring_film("ring_film.gltf")
