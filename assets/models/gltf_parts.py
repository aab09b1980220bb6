"""What bevy_phong's glTF generators share (`features/make_features.py`,
`metal_rough/make_metal_rough.py`): PNG images, one binary buffer with its
views and accessors, a box, and the file's writing. Standard library only.
"""

import base64
import json
import os
import struct
import zlib


def png(width, height, rgba_rows):
    """An RGBA8 PNG of `height` rows of `width` (r, g, b, a) tuples."""

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + bytes(c for px in row for c in px) for row in rgba_rows)
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 9))
        + chunk(b"IEND", b"")
    )


def image(name, data):
    """A glTF image of the PNG bytes `data`, as a `data:` URI."""
    return {"name": name, "uri": "data:image/png;base64," + base64.b64encode(data).decode()}


class Buffer:
    """One binary buffer and its views and accessors."""

    def __init__(self):
        self.data = bytearray()
        self.views = []
        self.accessors = []

    def add(self, fmt, values, component, kind, count, target, minmax=False):
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        self.data += struct.pack("<" + fmt * (len(values)), *values)
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(self.data) - offset}
        if target:
            view["target"] = target
        self.views.append(view)
        accessor = {"bufferView": len(self.views) - 1, "componentType": component, "count": count, "type": kind}
        if minmax:
            n = {"VEC3": 3, "VEC2": 2, "VEC4": 4}[kind]
            columns = [values[i::n] for i in range(n)]
            accessor["min"] = [min(c) for c in columns]
            accessor["max"] = [max(c) for c in columns]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def floats(self, kind, vectors, minmax=False):
        flat = [c for v in vectors for c in v]
        return self.add("f", flat, 5126, kind, len(vectors), 34962, minmax)

    def indices(self, values):
        return self.add("H", values, 5123, "SCALAR", len(values), 34963)

    def gltf_buffer(self):
        """The glTF buffer of the data, as a `data:` URI."""
        return {
            "byteLength": len(self.data),
            "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.data)).decode(),
        }


def box(size):
    """24 vertices (4 per face) and 36 indices of an axis-aligned box:
    positions, normals, face UVs."""
    h = [s / 2 for s in size]
    faces = [
        ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
        ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
        ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
        ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ]
    positions, normals, uvs, indices = [], [], [], []
    for n, u, v in faces:
        base = len(positions)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = [h[i] * (n[i] + su * u[i] + sv * v[i]) for i in range(3)]
            positions.append(p)
            normals.append(list(n))
            uvs.append([(su + 1) / 2, (1 - sv) / 2])
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, uvs, indices


def write(out, gltf):
    """Writes `gltf` as JSON to the path `out` (indented by one, a newline
    at the end) and says how large it came out."""
    with open(out, "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")
    print(f"{out}: {os.path.getsize(out)} bytes")
