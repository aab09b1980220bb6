#!/usr/bin/env python3
"""Writes Features.gltf: a small self-contained glTF scene, made for
bevy_phong's tests and the room, that uses what issue 23 maps:

- "ColouredBox": a box whose corners carry vertex colours (COLOR_0), on a
  white material (baseColor x COLOR_0);
- "MorphingBox": a box with one morph target (its top face raised by 0.6,
  the side normals tilted), drawn at the mesh's default weight 0.75;
- "Floor": a plane with a base-colour checker moved by KHR_texture_transform
  (offset, rotation, scale) and an ambient-occlusion map on TEXCOORD_1
  (strength 0.8);
- "Pane": a double-sided alphaMode BLEND pane (alpha 0.45) in front;
- "Camera": a perspective camera framing them (`render ... --camera 0`).

Standard library only; run from anywhere: python3 make_features.py
(the output is deterministic, so a re-run changes nothing).
"""

import base64
import json
import math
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


# The maps are fine enough that bilinear filtering between two texels
# never spans much of a byte: GPUs weigh texels with a few bits of
# sub-texel precision, and the tests compare the GPU with exact weights.


def checker():
    """64 x 64 texels, 4 x 4 squares of warm white and terracotta (sRGB)."""
    light, dark = (236, 226, 208, 255), (178, 92, 62, 255)
    return png(64, 64, [[light if (x // 16 + y // 16) % 2 == 0 else dark for x in range(64)] for y in range(64)])


def occlusion():
    """64 x 64 linear texels: red 1 at the rim falling to 0.25 in a ring
    round the middle (a soft contact shadow), green and blue the same."""
    rows = []
    for y in range(64):
        row = []
        for x in range(64):
            d = math.hypot(x + 0.5 - 32.0, y + 0.5 - 32.0) / 32.0
            ring = math.exp(-((d - 0.45) / 0.18) ** 2)
            v = round(255 * (1.0 - 0.75 * ring))
            row.append((v, v, v, 255))
        rows.append(row)
    return png(64, 64, rows)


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


def main():
    buf = Buffer()
    meshes = []

    # The coloured box: each corner its own colour (by position), linear.
    positions, normals, uvs, indices = box((1.0, 1.0, 1.0))
    colors = [[0.25 + 0.7 * (p[0] + 0.5), 0.25 + 0.7 * (p[1] + 0.5), 0.25 + 0.7 * (p[2] + 0.5), 1.0] for p in positions]
    meshes.append(
        {
            "name": "ColouredBox",
            "primitives": [
                {
                    "attributes": {
                        "POSITION": buf.floats("VEC3", positions, True),
                        "NORMAL": buf.floats("VEC3", normals),
                        "TEXCOORD_0": buf.floats("VEC2", uvs),
                        "COLOR_0": buf.floats("VEC4", colors),
                    },
                    "indices": buf.indices(indices),
                    "material": 0,
                }
            ],
        }
    )

    # The morphing box: the target raises the top face by 0.6 and draws it
    # in to 0.7 of its width (a taller, tapered box), and tilts the side
    # normals up as the tapered sides face: the top edge moves in by
    # 0.3 * 0.4 = 0.12 over a height of 1.4, a normal of (1.4, 0.12) / |.|,
    # about the unit normal plus (0, 0.0857).
    positions, normals, uvs, indices = box((0.8, 0.8, 0.8))
    raise_top = [[-0.3 * p[0], 0.6, -0.3 * p[2]] if p[1] > 0 else [0.0, 0.0, 0.0] for p in positions]
    lean = [[0.0, 0.12 / 1.4 if abs(n[1]) < 0.5 else 0.0, 0.0] for n in normals]
    meshes.append(
        {
            "name": "MorphingBox",
            "primitives": [
                {
                    "attributes": {
                        "POSITION": buf.floats("VEC3", positions, True),
                        "NORMAL": buf.floats("VEC3", normals),
                        "TEXCOORD_0": buf.floats("VEC2", uvs),
                    },
                    "targets": [
                        {
                            # A target's POSITION needs its bounds: those
                            # of the displacements.
                            "POSITION": buf.floats("VEC3", raise_top, True),
                            "NORMAL": buf.floats("VEC3", lean),
                        }
                    ],
                    "indices": buf.indices(indices),
                    "material": 1,
                }
            ],
            "weights": [0.75],
            "extras": {"targetNames": ["Taper"]},
        }
    )

    # The floor: a 6 x 6 plane of 4 x 4 quads; TEXCOORD_0 tiles the
    # checker, TEXCOORD_1 spans the plane once (the occlusion map; both go
    # through the material's one UV transform, the base colour's, as Bevy's
    # loader keeps it).
    n = 4
    positions, normals, uv0, uv1, indices = [], [], [], [], []
    for j in range(n + 1):
        for i in range(n + 1):
            x, z = -3.0 + 6.0 * i / n, -3.0 + 6.0 * j / n
            positions.append([x, 0.0, z])
            normals.append([0.0, 1.0, 0.0])
            uv0.append([1.5 * i / n, 1.5 * j / n])
            uv1.append([i / n, j / n])
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            indices += [a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2]
    meshes.append(
        {
            "name": "Floor",
            "primitives": [
                {
                    "attributes": {
                        "POSITION": buf.floats("VEC3", positions, True),
                        "NORMAL": buf.floats("VEC3", normals),
                        "TEXCOORD_0": buf.floats("VEC2", uv0),
                        "TEXCOORD_1": buf.floats("VEC2", uv1),
                    },
                    "indices": buf.indices(indices),
                    "material": 2,
                }
            ],
        }
    )

    # The pane: a 1.6 x 1.2 quad facing +Z.
    positions = [[-0.8, -0.6, 0.0], [0.8, -0.6, 0.0], [0.8, 0.6, 0.0], [-0.8, 0.6, 0.0]]
    meshes.append(
        {
            "name": "Pane",
            "primitives": [
                {
                    "attributes": {
                        "POSITION": buf.floats("VEC3", positions, True),
                        "NORMAL": buf.floats("VEC3", [[0.0, 0.0, 1.0]] * 4),
                    },
                    "indices": buf.indices([0, 1, 2, 0, 2, 3]),
                    "material": 3,
                }
            ],
        }
    )

    images = [
        {"name": "checker", "uri": "data:image/png;base64," + base64.b64encode(checker()).decode()},
        {"name": "occlusion", "uri": "data:image/png;base64," + base64.b64encode(occlusion()).decode()},
    ]
    materials = [
        {
            "name": "VertexColoured",
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5},
        },
        {
            "name": "Morphed",
            "pbrMetallicRoughness": {"baseColorFactor": [0.35, 0.55, 0.85, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.35},
        },
        {
            "name": "FloorOccluded",
            "pbrMetallicRoughness": {
                "baseColorTexture": {
                    "index": 0,
                    "extensions": {
                        "KHR_texture_transform": {"offset": [0.25, 0.1], "rotation": 0.3, "scale": [1.2, 0.9]}
                    },
                },
                "metallicFactor": 0.0,
                "roughnessFactor": 0.8,
            },
            "occlusionTexture": {"index": 1, "texCoord": 1, "strength": 0.8},
        },
        {
            "name": "Glass",
            "pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.6, 0.9, 0.45], "metallicFactor": 0.0, "roughnessFactor": 0.2},
            "alphaMode": "BLEND",
            "doubleSided": True,
        },
    ]
    # A camera looking at the middle from the front right and above: its
    # node's rotation turns -Z (a glTF camera's view) towards the target.
    eye, target = (0.6, 2.6, 5.2), (0.0, 0.4, 0.0)
    forward = [target[i] - eye[i] for i in range(3)]
    yaw = math.atan2(-forward[0], -forward[2])
    pitch = math.atan2(forward[1], math.hypot(forward[0], forward[2]))
    qy = (0.0, math.sin(yaw / 2), 0.0, math.cos(yaw / 2))
    qx = (math.sin(pitch / 2), 0.0, 0.0, math.cos(pitch / 2))
    # qy * qx (yaw, then pitch about the turned X axis), as (x, y, z, w).
    camera_rotation = [
        round(qy[3] * qx[0], 7),
        round(qy[1] * qx[3], 7),
        round(-qy[1] * qx[0], 7),
        round(qy[3] * qx[3], 7),
    ]

    gltf = {
        "asset": {"version": "2.0", "generator": "bevy_phong assets/models/features/make_features.py"},
        "extensionsUsed": ["KHR_texture_transform"],
        "scene": 0,
        "scenes": [{"name": "Features", "nodes": [0, 1, 2, 3, 4]}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1, "aspectRatio": 1.7778}}],
        "nodes": [
            {"name": "ColouredBox", "mesh": 0, "translation": [-1.3, 0.5, 0.0], "rotation": [0.0, 0.2588190, 0.0, 0.9659258]},
            {"name": "MorphingBox", "mesh": 1, "translation": [1.2, 0.4, -0.3]},
            {"name": "Floor", "mesh": 2},
            {"name": "Pane", "mesh": 3, "translation": [0.2, 0.75, 1.4], "rotation": [0.0, -0.1305262, 0.0, 0.9914449]},
            {"name": "Camera", "camera": 0, "translation": list(eye), "rotation": camera_rotation},
        ],
        "meshes": meshes,
        "materials": materials,
        "textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 1}],
        "samplers": [
            {"magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 10497},
            {"magFilter": 9729, "minFilter": 9729, "wrapS": 33071, "wrapT": 33071},
        ],
        "images": images,
        "buffers": [
            {"byteLength": len(buf.data), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buf.data)).decode()}
        ],
        "bufferViews": buf.views,
        "accessors": buf.accessors,
    }
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "Features.gltf")
    with open(out, "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")
    print(f"{out}: {os.path.getsize(out)} bytes")


if __name__ == "__main__":
    main()
