#!/usr/bin/env python3
"""Writes the small mesh files that examples/mesh.rig and render's tests use.

Re-run from anywhere (Python 3, standard library only; the outputs are
committed, so this is only needed after changing the script):

    python3 examples/meshes/make_meshes.py

It writes, next to itself:

- stool.obj + stool.mtl: a stool, a seat box on four legs, as the groups
  `seat` (material `wood`, with normals, absolute indices) and `legs`
  (material `steel`, no normals, negative indices). Faces are quads. Each
  group is written in two pieces (seat, legs, seat again, legs again) so
  that a reader has to merge groups by name. Units: metres, Y up, the
  stool stands on y = 0 and its seat top is at y = 0.78.
- gem.glb: a square pyramid ("pyramid" mesh, material "ruby", flat normals)
  under a two-level hierarchy: node "stand" (translated (1, 0.5, -1),
  rotated 90 degrees about +Y) with child "gem" (translated (0, 0.25, 0),
  scaled (0.5, 1, 0.5)); and a KHR_lights_punctual spot light "gem_key"
  (40 cd, cone 20/30 degrees, range 10) on node "key_spot" (translated
  (0, 2, 3)) under node "lights" (translated (0, 1, 0)), rotated -45
  degrees about +X so that it sits at (0, 3, 3) and looks at the origin.
- lights.gltf: one triangle (no indices, no material, no normals) and the
  three light types: "sun" (directional, 3 lux, pointing straight down),
  "bulb" (point, 15 cd at (0, 2, 0)) and an unnamed spot light with the
  glTF default cone used by two nodes, at (2, 1, 0) and (-2, 1, 0). Its
  buffer is a base64 data: URI and it names no default scene.
"""

import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


# ----------------------------------------------------------------- OBJ ----

def box_corners(lo, hi):
    """The 8 corners of an axis-aligned box, in the order the faces use."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    return [
        (x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
        (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1),
    ]


# Quads, counter-clockwise seen from outside, with their outward normals.
BOX_FACES = [
    ((0, 3, 2, 1), (0, 0, -1)),
    ((4, 5, 6, 7), (0, 0, 1)),
    ((0, 4, 7, 3), (-1, 0, 0)),
    ((1, 2, 6, 5), (1, 0, 0)),
    ((0, 1, 5, 4), (0, -1, 0)),
    ((3, 7, 6, 2), (0, 1, 0)),
]


def fmt(values):
    return " ".join("%g" % v for v in values)


def write_stool():
    seat = box_corners((-0.4, 0.7, -0.4), (0.4, 0.78, 0.4))
    legs = [
        box_corners((x - 0.03, 0.0, z - 0.03), (x + 0.03, 0.7, z + 0.03))
        for x, z in [(-0.32, -0.32), (0.32, -0.32), (0.32, 0.32), (-0.32, 0.32)]
    ]
    lines = [
        "# A stool: written by make_meshes.py (see its header).",
        "mtllib stool.mtl",
        "",
        "g seat",
        "usemtl wood",
    ]
    lines += ["v " + fmt(p) for p in seat]
    lines += ["vn " + fmt(n) for _, n in BOX_FACES]
    # Absolute indices: the seat's 8 vertices are 1..8, its normals 1..6.
    seat_faces = [
        "f " + " ".join("%d//%d" % (i + 1, k + 1) for i in quad)
        for k, (quad, _) in enumerate(BOX_FACES)
    ]
    bottom = seat_faces.pop(4)  # the -y face, written in the second piece
    lines += seat_faces

    def leg_lines(leg):
        out = ["v " + fmt(p) for p in leg]
        # Negative indices: -8 is the first of the 8 vertices just written.
        out += ["f " + " ".join(str(i - 8) for i in quad) for quad, _ in BOX_FACES]
        return out

    lines += ["", "g legs", "usemtl steel"]
    for leg in legs[:2]:
        lines += leg_lines(leg)
    lines += ["", "g seat", "usemtl wood", bottom]
    lines += ["", "g legs", "usemtl steel"]
    for leg in legs[2:]:
        lines += leg_lines(leg)

    with open(os.path.join(HERE, "stool.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(HERE, "stool.mtl"), "w") as f:
        f.write(
            "# Materials of stool.obj: written by make_meshes.py.\n"
            "newmtl wood\n"
            "Kd 0.55 0.35 0.2\n"
            "\n"
            "newmtl steel\n"
            "Kd 0.15 0.15 0.17\n"
            "Ks 0.5 0.5 0.5\n"
        )


# ---------------------------------------------------------------- glTF ----

class Buffer:
    """Packs arrays into one binary buffer with views and accessors."""

    def __init__(self):
        self.data = bytearray()
        self.views = []
        self.accessors = []

    def add(self, fmt_char, type_, component_type, rows, target, with_bounds=False):
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        for row in rows:
            self.data += struct.pack("<%d%s" % (len(row), fmt_char), *row)
        self.views.append(
            {"buffer": 0, "byteOffset": offset, "byteLength": len(self.data) - offset,
             "target": target}
        )
        accessor = {
            "bufferView": len(self.views) - 1,
            "componentType": component_type,
            "count": len(rows),
            "type": type_,
        }
        if with_bounds:
            accessor["min"] = [min(r[i] for r in rows) for i in range(3)]
            accessor["max"] = [max(r[i] for r in rows) for i in range(3)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def vec3(self, rows, bounds=False):
        return self.add("f", "VEC3", 5126, rows, 34962, bounds)

    def u16(self, values):
        return self.add("H", "SCALAR", 5123, [(v,) for v in values], 34963)


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def quat_axis_angle(axis, degrees):
    half = math.radians(degrees) / 2
    s = math.sin(half)
    return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(half)]


def pyramid():
    """Flat-shaded square pyramid: base (+-1, 0, +-1), apex (0, 1, 0)."""
    apex = (0.0, 1.0, 0.0)
    sides = [
        ((-1, 0, 1), (1, 0, 1), (0, 1, 1)),
        ((1, 0, 1), (1, 0, -1), (1, 1, 0)),
        ((1, 0, -1), (-1, 0, -1), (0, 1, -1)),
        ((-1, 0, -1), (-1, 0, 1), (-1, 1, 0)),
    ]
    positions, normals, indices = [], [], []
    for a, b, n in sides:
        base = len(positions)
        positions += [tuple(map(float, a)), tuple(map(float, b)), apex]
        normals += [normalize(n)] * 3
        indices += [base, base + 1, base + 2]
    base = len(positions)
    positions += [(-1.0, 0.0, -1.0), (1.0, 0.0, -1.0), (1.0, 0.0, 1.0), (-1.0, 0.0, 1.0)]
    normals += [(0.0, -1.0, 0.0)] * 4
    indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, indices


def glb_bytes(doc, binary):
    """A GLB container: header, JSON chunk (space padded), BIN chunk."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    total = 12 + 8 + len(text) + 8 + len(binary)
    out = struct.pack("<4sII", b"glTF", 2, total)
    out += struct.pack("<I4s", len(text), b"JSON") + text
    out += struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return out


def write_gem():
    positions, normals, indices = pyramid()
    buf = Buffer()
    pos = buf.vec3(positions, bounds=True)
    nrm = buf.vec3(normals)
    idx = buf.u16(indices)
    doc = {
        "asset": {"version": "2.0", "generator": "lightrig make_meshes.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {
            "KHR_lights_punctual": {
                "lights": [
                    {
                        "name": "gem_key",
                        "type": "spot",
                        "color": [1.0, 0.9, 0.8],
                        "intensity": 40.0,
                        "range": 10.0,
                        "spot": {
                            "innerConeAngle": math.radians(20),
                            "outerConeAngle": math.radians(30),
                        },
                    }
                ]
            }
        },
        "scene": 0,
        "scenes": [{"name": "gem_scene", "nodes": [0, 2]}],
        "nodes": [
            {"name": "stand", "translation": [1.0, 0.5, -1.0],
             "rotation": quat_axis_angle((0, 1, 0), 90), "children": [1]},
            {"name": "gem", "translation": [0.0, 0.25, 0.0], "scale": [0.5, 1.0, 0.5],
             "mesh": 0},
            {"name": "lights", "translation": [0.0, 1.0, 0.0], "children": [3]},
            {"name": "key_spot", "translation": [0.0, 2.0, 3.0],
             "rotation": quat_axis_angle((1, 0, 0), -45),
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
        ],
        "meshes": [
            {"name": "pyramid",
             "primitives": [{"attributes": {"POSITION": pos, "NORMAL": nrm},
                             "indices": idx, "material": 0}]}
        ],
        "materials": [
            {"name": "ruby",
             "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.15, 1.0],
                                      "metallicFactor": 0.0, "roughnessFactor": 0.5}}
        ],
        "accessors": buf.accessors,
        "bufferViews": buf.views,
        "buffers": [{"byteLength": len(buf.data)}],
    }
    with open(os.path.join(HERE, "gem.glb"), "wb") as f:
        f.write(glb_bytes(doc, buf.data))


def write_lights():
    buf = Buffer()
    pos = buf.vec3([(-1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.0, 0.0, -1.0)], bounds=True)
    uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(buf.data)).decode()
    doc = {
        "asset": {"version": "2.0", "generator": "lightrig make_meshes.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {
            "KHR_lights_punctual": {
                "lights": [
                    {"name": "sun", "type": "directional", "intensity": 3.0,
                     "color": [1.0, 0.95, 0.9]},
                    {"name": "bulb", "type": "point", "intensity": 15.0},
                    {"type": "spot", "spot": {}},
                ]
            }
        },
        "scenes": [{"nodes": [0, 1, 2, 3, 4]}],
        "nodes": [
            {"name": "floor_tri", "mesh": 0},
            {"name": "sun_node", "rotation": quat_axis_angle((1, 0, 0), -90),
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "bulb_node", "translation": [0.0, 2.0, 0.0],
             "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "spot_a", "translation": [2.0, 1.0, 0.0],
             "extensions": {"KHR_lights_punctual": {"light": 2}}},
            {"name": "spot_b", "translation": [-2.0, 1.0, 0.0],
             "extensions": {"KHR_lights_punctual": {"light": 2}}},
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos}}]}],
        "accessors": buf.accessors,
        "bufferViews": [dict(v, target=34962) for v in buf.views],
        "buffers": [{"byteLength": len(buf.data), "uri": uri}],
    }
    with open(os.path.join(HERE, "lights.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    write_stool()
    write_gem()
    write_lights()
    print("wrote stool.obj, stool.mtl, gem.glb and lights.gltf in", HERE)
