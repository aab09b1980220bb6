#!/usr/bin/env python3
"""Writes two self-contained glTF files, made for bevy_phong's tests of the
metallic-roughness texture (issue 33):

- MetalRoughGrid.gltf: after Khronos's MetalRoughSpheres (whose files are too
  large to keep here): a 5 x 5 grid of spheres of one material, metalness
  falling from 1 (top row) to 0 (bottom row) and roughness rising from 0
  (left column) to 1 (right column), both read from the material's
  metallicRoughnessTexture (each sphere's UVs at the middle of its cell of
  the texture), its baseColorTexture gold; metallicFactor and
  roughnessFactor left at glTF's default 1.
- TexturedProps.gltf: four props as exporters write them, each material with
  a baseColorTexture and a metallicRoughnessTexture and metallicFactor left
  at 1, the texture's blue channel making leather, wood and plastic
  non-metal: a leather ball, a wooden crate, a plastic box with a white
  stripe, and a brass sphere with a band of dirt (non-metal) round it.

Standard library only; run from anywhere: python3 make_metal_rough.py
(the output is deterministic, so a re-run changes nothing).
"""

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from gltf_parts import Buffer, box, image, png, write  # noqa: E402


def sphere(radius, sectors=32, stacks=16):
    """A UV sphere about the origin: positions, normals, UVs, indices
    (counter-clockwise seen from outside)."""
    positions, normals, uvs, indices = [], [], [], []
    for j in range(stacks + 1):
        phi = math.pi * j / stacks
        for i in range(sectors + 1):
            theta = 2.0 * math.pi * i / sectors
            n = [math.sin(phi) * math.cos(theta), math.cos(phi), -math.sin(phi) * math.sin(theta)]
            positions.append([radius * c for c in n])
            normals.append(n)
            uvs.append([i / sectors, j / stacks])
    for j in range(stacks):
        for i in range(sectors):
            a = j * (sectors + 1) + i
            b = a + sectors + 1
            indices += [a, b, a + 1, a + 1, b, b + 1]
    return positions, normals, uvs, indices


def primitive(buf, geometry, material):
    positions, normals, uvs, indices = geometry
    return {
        "attributes": {
            "POSITION": buf.floats("VEC3", positions, True),
            "NORMAL": buf.floats("VEC3", normals),
            "TEXCOORD_0": buf.floats("VEC2", uvs),
        },
        "indices": buf.indices(indices),
        "material": material,
    }


HERE = os.path.dirname(os.path.abspath(__file__))


def write_scene(name, nodes, meshes, materials, textures, sampler, images, buf):
    """Writes `NAME.gltf` beside this script: one scene `name` of every node,
    one sampler, the buffer `buf`."""
    gltf = {
        "asset": {"version": "2.0", "generator": "bevy_phong assets/models/metal_rough/make_metal_rough.py"},
        "scene": 0,
        "scenes": [{"name": name, "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "textures": textures,
        "samplers": [sampler],
        "images": images,
        "buffers": [buf.gltf_buffer()],
        "bufferViews": buf.views,
        "accessors": buf.accessors,
    }
    write(os.path.join(HERE, f"{name}.gltf"), gltf)

# The grid: CELLS x CELLS spheres, each texture cell CELL texels wide (a
# sphere's UV at the middle of its cell reads one texel value exactly, with
# any filtering).
CELLS = 5
CELL = 8
GOLD = (204, 177, 29, 255)


def grid_metal_rough():
    """Roughness (green) k / 4 by column, metalness (blue) 1 - k / 4 by row
    (top row 1): bytes round(255 k / 4) = 0, 64, 128, 191, 255."""
    size = CELLS * CELL
    level = lambda k: round(255 * k / (CELLS - 1))
    return png(size, size, [[(0, level(x // CELL), level(CELLS - 1 - y // CELL), 255) for x in range(size)] for y in range(size)])


def grid_base_color():
    size = CELLS * CELL
    return png(size, size, [[GOLD] * size for _ in range(size)])


def make_grid():
    buf = Buffer()
    nodes, meshes = [], []
    spacing, radius = 1.0, 0.42
    # One sphere's positions, normals and indices, shared by every
    # primitive; each its own UVs (its cell's middle).
    positions, normals, _, indices = sphere(radius, sectors=24, stacks=16)
    shared = {
        "POSITION": buf.floats("VEC3", positions, True),
        "NORMAL": buf.floats("VEC3", normals),
    }
    shared_indices = buf.indices(indices)
    for row in range(CELLS):
        for column in range(CELLS):
            uv = ((column * CELL + CELL / 2) / (CELLS * CELL), (row * CELL + CELL / 2) / (CELLS * CELL))
            attributes = dict(shared, TEXCOORD_0=buf.floats("VEC2", [list(uv)] * len(positions)))
            meshes.append(
                {
                    "name": f"Sphere_m{row}_r{column}",
                    "primitives": [{"attributes": attributes, "indices": shared_indices, "material": 0}],
                }
            )
            x = (column - (CELLS - 1) / 2) * spacing
            y = ((CELLS - 1) / 2 - row) * spacing
            nodes.append({"name": f"Sphere_m{row}_r{column}", "mesh": len(meshes) - 1, "translation": [x, y, 0.0]})
    write_scene(
        "MetalRoughGrid",
        nodes,
        meshes,
        [
            {
                "name": "MetalRough",
                "pbrMetallicRoughness": {
                    "baseColorTexture": {"index": 0},
                    "metallicRoughnessTexture": {"index": 1},
                },
            }
        ],
        [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}],
        {"magFilter": 9729, "minFilter": 9729, "wrapS": 33071, "wrapT": 33071},
        [image("gold", grid_base_color()), image("metal_rough", grid_metal_rough())],
        buf,
    )


# The props' textures: 32 x 32, patterns in blocks of 4 texels or more (so
# that bilinear filtering between two texels never spans much of a byte).
SIZE = 32


def texture(pixel):
    return png(SIZE, SIZE, [[pixel(x, y) for x in range(SIZE)] for y in range(SIZE)])


def leather(x, y):
    # Brown panels, darker seams every 16 texels.
    seam = x % 16 < 4 or y % 16 < 4
    return (92, 52, 30, 255) if seam else (140, 84, 48, 255)


def leather_mr(x, y):
    # Rough (0.75), the seams rougher (0.9); no metal.
    return (0, 230 if (x % 16 < 4 or y % 16 < 4) else 191, 0, 255)


def wood(x, y):
    # Planks: light and dark grain in bands 8 texels wide.
    return (176, 128, 78, 255) if (y // 8) % 2 == 0 else (150, 104, 60, 255)


def wood_mr(x, y):
    # Rough (0.85) with smoother varnished bands (0.6); no metal.
    return (0, 217 if (y // 8) % 2 == 0 else 153, 0, 255)


def plastic(x, y):
    # Red with a white stripe across the middle.
    return (236, 236, 236, 255) if 12 <= y < 20 else (200, 30, 36, 255)


def plastic_mr(x, y):
    # Smooth (0.35), the stripe 0.5; no metal.
    return (0, 128 if 12 <= y < 20 else 89, 0, 255)


def brass(x, y):
    # Brass, a band of dark dirt round the middle.
    return (96, 84, 64, 255) if 12 <= y < 20 else (222, 186, 96, 255)


def brass_mr(x, y):
    # Metal, roughness 0.3; the dirt band non-metal, rough (0.8).
    return (0, 204, 0, 255) if 12 <= y < 20 else (0, 77, 255, 255)


def make_props():
    buf = Buffer()
    props = [
        ("LeatherBall", "Leather", sphere(0.5), (-1.8, 0.5, 0.0)),
        ("WoodenCrate", "Wood", box((0.9, 0.9, 0.9)), (-0.6, 0.45, 0.0)),
        ("PlasticBox", "Plastic", box((0.8, 0.8, 0.8)), (0.6, 0.4, 0.0)),
        ("BrassSphere", "Brass", sphere(0.5), (1.8, 0.5, 0.0)),
    ]
    maps = [(leather, leather_mr), (wood, wood_mr), (plastic, plastic_mr), (brass, brass_mr)]
    meshes, nodes, materials, images, textures = [], [], [], [], []
    for k, ((node, material, geometry, at), (base, mr)) in enumerate(zip(props, maps)):
        meshes.append({"name": node, "primitives": [primitive(buf, geometry, k)]})
        # A turn about Y so that the boxes show two faces.
        turn = 0.3 if material in ("Wood", "Plastic") else 0.0
        nodes.append(
            {"name": node, "mesh": k, "translation": list(at), "rotation": [0.0, math.sin(turn / 2), 0.0, math.cos(turn / 2)]}
        )
        images += [image(f"{material}_base", texture(base)), image(f"{material}_metal_rough", texture(mr))]
        textures += [{"source": 2 * k, "sampler": 0}, {"source": 2 * k + 1, "sampler": 0}]
        materials.append(
            {
                "name": material,
                "pbrMetallicRoughness": {
                    "baseColorTexture": {"index": 2 * k},
                    "metallicRoughnessTexture": {"index": 2 * k + 1},
                },
            }
        )
    write_scene(
        "TexturedProps",
        nodes,
        meshes,
        materials,
        textures,
        {"magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 10497},
        images,
        buf,
    )


if __name__ == "__main__":
    make_grid()
    make_props()
