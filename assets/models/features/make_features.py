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

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from gltf_parts import Buffer, box, image, png, write  # noqa: E402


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
        image("checker", checker()),
        image("occlusion", occlusion()),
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
        "buffers": [buf.gltf_buffer()],
        "bufferViews": buf.views,
        "accessors": buf.accessors,
    }
    write(os.path.join(os.path.dirname(os.path.abspath(__file__)), "Features.gltf"), gltf)


if __name__ == "__main__":
    main()
