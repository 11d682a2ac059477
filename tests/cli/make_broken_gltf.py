#!/usr/bin/env python3
"""Writes broken variants of scenes/cube.gltf into OUT_DIR and prints, per file, a line
`name<TAB>regex` with what `bubble mesh` must say about it (exit status 2); `OK` marks a good
variant of the cube, `LOADS` another mesh that must load and tessellate without NaN."""
import base64
import copy
import json
import math
import struct
import sys
from pathlib import Path

from gltf_mesh import mesh_doc

scenes = Path(sys.argv[1])
out = Path(sys.argv[2])
out.mkdir(parents=True, exist_ok=True)
cube = json.loads((scenes / "cube.gltf").read_text())
blob = bytearray(base64.b64decode(cube["buffers"][0]["uri"].split(",", 1)[1]))


def emit(name, expect, doc=None, raw=None, blob_override=None):
    path = out / name
    if raw is not None:
        path.write_bytes(raw)
    else:
        d = copy.deepcopy(doc)
        if blob_override is not None:
            d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bytes(blob_override)).decode()
            d["buffers"][0]["byteLength"] = len(blob_override)
        path.write_text(json.dumps(d))
    print(f"{name}\t{expect}")


def variant(mutate):
    d = copy.deepcopy(cube)
    mutate(d)
    return d


prim = lambda d: d["meshes"][0]["primitives"][0]
pos_acc = cube["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
idx_acc = cube["meshes"][0]["primitives"][0]["indices"]
idx_view = cube["accessors"][idx_acc]["bufferView"]

emit("not_json.gltf", r"not a readable glTF file", raw=b"{ this is not json")
emit("empty.gltf", r"the file is empty", raw=b"")
emit("bad_glb.glb", r"not a readable glTF file", raw=b"glTF\x02\x00\x00\x00\x10\x00\x00\x00garbage!")
emit("truncated.glb", r"not a readable glTF file", raw=(scenes / "cube.glb").read_bytes()[:200])
emit("missing_buffer.gltf", r"not a readable glTF file",
     variant(lambda d: d["buffers"][0].update(uri="no_such_file.bin")))
emit("accessor_index.gltf", r"meshes\[0\]\.primitives\[0\]\.attributes\.POSITION: accessor 99 does not exist",
     variant(lambda d: prim(d)["attributes"].update(POSITION=99)))
emit("bufferview_index.gltf", rf"accessors\[{pos_acc}\]: bufferView 42 does not exist",
     variant(lambda d: d["accessors"][pos_acc].update(bufferView=42)))
emit("accessor_past_view.gltf", rf"accessors\[{pos_acc}\]: reads past the end of bufferViews",
     variant(lambda d: d["accessors"][pos_acc].update(count=d["accessors"][pos_acc]["count"] + 5)))
emit("huge_count.gltf", rf"accessors\[{pos_acc}\]: reads past the end",
     variant(lambda d: d["accessors"][pos_acc].update(count=2**62)))
emit("view_past_buffer.gltf", r"bufferViews\[[0-9]+\]: bytes .* run past the end of buffer 0",
     variant(lambda d: d["bufferViews"][idx_view].update(byteLength=10**6)))
emit("wrong_type.gltf", rf"accessors\[{pos_acc}\]: type VEC2 cannot be used",
     variant(lambda d: d["accessors"][pos_acc].update(type="VEC2")))
emit("wrong_component.gltf", rf"accessors\[{idx_acc}\]: component type 5126 cannot be used",
     variant(lambda d: d["accessors"][idx_acc].update(componentType=5126)))
emit("bad_stride.gltf", r"byteStride 8 does not fit 12-byte elements",
     variant(lambda d: d["bufferViews"][d["accessors"][pos_acc]["bufferView"]].update(byteStride=8)))
emit("misaligned.gltf", rf"accessors\[{pos_acc}\]: byteOffset 2 is not aligned",
     variant(lambda d: d["accessors"][pos_acc].update(byteOffset=2)))
emit("no_position.gltf", r"meshes\[0\]\.primitives\[0\]: has no POSITION attribute",
     variant(lambda d: prim(d)["attributes"].pop("POSITION")))
emit("points.gltf", r"meshes\[0\]\.primitives\[0\]: mode 0 \(points or lines\) is not a surface",
     variant(lambda d: prim(d).update(mode=0)))
emit("lines.gltf", r"mode 1 \(points or lines\)", variant(lambda d: prim(d).update(mode=1)))
emit("node_mesh.gltf", r"nodes\[0\]: mesh 3 does not exist", variant(lambda d: d["nodes"][0].update(mesh=3)))
emit("node_cycle.gltf", r"nodes\[0\]: is reached twice", variant(lambda d: d["nodes"][0].update(children=[0])))
emit("bad_scene.gltf", r"default scene 4 does not exist", variant(lambda d: d.update(scene=4)))
emit("huge_scene_index.gltf", r"default scene 1000000 does not exist", variant(lambda d: d.update(scene=1000000)))
emit("uri_dot.gltf", r"'.*/\.' is a directory", variant(lambda d: d["buffers"][0].update(uri=".")))
emit("uri_parent.gltf", r"lies outside the scene's folder .*--allow-outside-uris",
     variant(lambda d: d["buffers"][0].update(uri="../../../../etc/passwd")))
# tinygltf resolves an absolute URI under the scene's folder: it cannot reach /etc either.
emit("uri_absolute.gltf", r"not a readable glTF file: File not found : /etc/passwd",
     variant(lambda d: d["buffers"][0].update(uri="/etc/passwd")))
emit("draco_required.gltf", r"extensionsRequired: bubble does not support the required extension KHR_draco_mesh_compression",
     variant(lambda d: d.update(extensionsUsed=["KHR_draco_mesh_compression"], extensionsRequired=["KHR_draco_mesh_compression"])))
emit("tiny_scale.gltf", r"the mesh is .* scene units across.*1e-4 to 1e5",
     variant(lambda d: d["nodes"][0].update(scale=[1e-38] * 3)))
emit("huge_scale.gltf", r"the mesh is .* scene units across", variant(lambda d: d["nodes"][0].update(scale=[3e38] * 3)))

# Data-level problems: edit the buffer itself.
view = cube["bufferViews"][cube["accessors"][pos_acc]["bufferView"]]
nan_blob = bytearray(blob)
struct.pack_into("<f", nan_blob, view["byteOffset"] + 12 * 5 + 4, float("nan"))
emit("nan_position.gltf", r"attributes\.POSITION: vertex 5 is not finite", cube, blob_override=nan_blob)
iview = cube["bufferViews"][idx_view]
bad_index = bytearray(blob)
struct.pack_into("<H", bad_index, iview["byteOffset"] + 2 * 7, 812)
emit("index_range.gltf", r"meshes\[0\]\.primitives\[0\]\.indices: index 812 out of range for 24 vertices", cube,
     blob_override=bad_index)
degenerate = bytearray(blob)
struct.pack_into("<HHH", degenerate, iview["byteOffset"], 0, 0, 1)
emit("degenerate.gltf", r"triangle 0 is degenerate", cube, blob_override=degenerate)
repeated = bytearray(blob)
first = struct.unpack_from("<HHH", repeated, iview["byteOffset"])
struct.pack_into("<HHH", repeated, iview["byteOffset"] + 6, first[1], first[2], first[0])
emit("repeated.gltf", r"triangle 1 repeats an earlier triangle", cube, blob_override=repeated)
emit("whole_triangles.gltf", r"indices do not make whole triangles",
     variant(lambda d: d["accessors"][idx_acc].update(count=d["accessors"][idx_acc]["count"] - 1)))


def book(d):
    """A third face on one edge of the cube: a non-manifold edge."""
    d["meshes"].append({"primitives": [{"attributes": {"POSITION": pos_acc}, "indices": idx_acc, "mode": 4}]})
    d["nodes"].append({"mesh": 1, "rotation": [0.0, 0.0, 0.7071068, 0.7071068], "translation": [0.0, 2.0, 0.0]})
    d["scenes"][0]["nodes"].append(1)


emit("non_manifold.gltf", r"the surface is not a manifold", variant(book))


def disc(valence):
    """A flat disc of `valence` quads (as triangle pairs) around one vertex."""
    pos = [(0.0, 0.0, 0.0)]
    pos += [(0.6 * math.cos(2 * math.pi * k / valence), 0.6 * math.sin(2 * math.pi * k / valence), 0.0) for k in range(valence)]
    pos += [(math.cos(2 * math.pi * (k + 0.5) / valence), math.sin(2 * math.pi * (k + 0.5) / valence), 0.0)
            for k in range(valence)]
    idx = []
    for k in range(valence):
        p, q, p2 = 1 + k, 1 + valence + k, 1 + (k + 1) % valence
        idx += [0, p, q, 0, q, p2]
    return mesh_doc(pos, idx)


# A triangle whose corners are collinear: bad input at load, not an abort in the grid build.
emit("collinear.gltf", r"face 0 \(vertices 0, 1, 2\) has no area: its corners are collinear",
     mesh_doc([(0, 0, 0), (1, 0, 0), (2, 0, 0)], [0, 1, 2]))
# High valence: must load and tessellate with finite normals.
for valence in (3, 16, 32):
    emit(f"valence_{valence}.gltf", "LOADS", disc(valence))

# Good variants (expect "OK"): the same cube with 8-bit indices, and with no indices at all.
view_pos = cube["bufferViews"][cube["accessors"][pos_acc]["bufferView"]]
iview = cube["bufferViews"][idx_view]
count = cube["accessors"][idx_acc]["count"]
indices = struct.unpack_from(f"<{count}H", blob, iview["byteOffset"])
u8 = bytearray(blob) + bytes(indices)
d = copy.deepcopy(cube)
d["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": count})
d["accessors"][idx_acc].update(bufferView=len(d["bufferViews"]) - 1, componentType=5121)
emit("u8_indices.gltf", "OK", d, blob_override=u8)
points = [struct.unpack_from("<3f", blob, view_pos["byteOffset"] + 12 * i) for i in indices]
flat = b"".join(struct.pack("<3f", *p) for p in points)
d = copy.deepcopy(cube)
d["bufferViews"] = [{"buffer": 0, "byteOffset": 0, "byteLength": len(flat)}]
d["accessors"] = [{"bufferView": 0, "componentType": 5126, "count": len(points), "type": "VEC3"}]
d["meshes"][0]["primitives"][0] = {"attributes": {"POSITION": 0}, "mode": 4}
emit("non_indexed.gltf", "OK", d, blob_override=bytearray(flat))
# Images do not matter to geometry: one whose URI names a folder is neither read nor a crash.
emit("image_uri_dot.gltf", "OK", variant(lambda d: d.update(images=[{"uri": "."}])))

# Deep nesting: refused before anything recurses (was: a stack overflow in the JSON conversion).
emit("deep_brackets.gltf", r"nests arrays and objects deeper than 64 levels", raw=b"[" * 40000)
deep = json.dumps(variant(lambda d: d.update(extras="DEEP"))).replace('"DEEP"', "[" * 20000 + "]" * 20000)
emit("deep_extras.gltf", r"nests arrays and objects deeper than 64 levels", raw=deep.encode())
chunk = b"[" * 20000 + b"]" * 20000
emit("deep_chunk.glb", r"nests arrays and objects deeper than 64 levels",
     raw=struct.pack("<4sII", b"glTF", 2, 20 + len(chunk)) + struct.pack("<I4s", len(chunk), b"JSON") + chunk)
# Huge, negative and fractional indices: refused by their JSON path (was: wrapped modulo 2^32).
emit("index_wraps_position.gltf", r"meshes\[0\]\.primitives\[0\]\.attributes\.POSITION: index 4294967296 is out of range",
     variant(lambda d: prim(d)["attributes"].update(POSITION=pos_acc + 2**32)))
emit("index_wraps_mesh.gltf", r"nodes\[0\]\.mesh: index 4294967296 is out of range", variant(lambda d: d["nodes"][0].update(mesh=2**32)))
for name, value, message in (("2_31", 2**31, "index 2147483648 is out of range"), ("2_32_1", 2**32 + 1, "index 4294967297 is out of range"),
                             ("negative", -2, "index -2 is negative"), ("1e10", 1e10, r"index 10000000000\.0 is out of range"),
                             ("fraction", 0.5, r"0\.5 is not a whole number"), ("string", "0", r'must be an index \(a whole number\), not "0"')):
    emit(f"scene_index_{name}.gltf", "scene: " + message, variant(lambda d: d.update(scene=value)))
emit("index_children_huge.gltf", r"nodes\[0\]\.children\[0\]: index 18446744073709551615 is out of range",
     variant(lambda d: d["nodes"][0].update(children=[2**64 - 1])))
