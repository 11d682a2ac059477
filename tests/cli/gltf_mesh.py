"""The glTF document of one triangle mesh, shared by the test scripts that write meshes."""
import base64
import struct


def mesh_doc(positions, indices):
    """A one-primitive glTF of float positions and 32-bit triangle indices."""
    pos = b"".join(struct.pack("<3f", *p) for p in positions)
    idx = b"".join(struct.pack("<I", i) for i in indices)
    data = pos + idx
    return {"asset": {"version": "2.0"},
            "buffers": [{"byteLength": len(data),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                            {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
                           "min": [min(p[k] for p in positions) for k in range(3)],
                           "max": [max(p[k] for p in positions) for k in range(3)]},
                          {"bufferView": 1, "componentType": 5125, "count": len(indices), "type": "SCALAR"}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
            "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
