#!/usr/bin/env python3
"""Writes the fuzzers' seed inputs, one folder per target, in the input encoding of
fuzz/fuzz_targets.h. Every seed is made here or comes from tests/data (octrace's own tiny
files); no third-party model goes into a seed, so none can reach the kept corpora.

Usage: fuzz/make_seeds.py OUTDIR
"""
import base64
import gzip
import json
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TEST_DATA = os.path.join(ROOT, "tests", "data")
SEP = b"\n#octrace-companion\n"
MESH_FORMATS = ["obj", "ply_ascii", "ply_binary", "ply_gzip", "gltf", "glb"]  # kMeshFormats order


def gz(data):
    return gzip.compress(data, compresslevel=9, mtime=0)


def test_file(name):
    with open(os.path.join(TEST_DATA, name), "rb") as f:
        return f.read()


# ---- OBJ + MTL
OBJ_TRI = b"""mtllib mesh.mtl
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
vt 0 0
vt 1 0
vt 0 1
vn 0 0 1
g front
usemtl glow
f 1/1/1 2/2/1 3/3/1
usemtl red
f 2//1 4//1 3//1
"""
MTL = b"""newmtl glow
Kd 0.5 0.5 0.5
Ke 4 4 4
newmtl red
Ka 0 0 0
Kd 0.63 0.065 0.05
Ks 0 0 0
Ns 10
d 1
illum 2
"""
OBJ_NEGATIVE = b"""o quad
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
f -4 -3 -2 -1
s 1
"""
OBJ_POLY = b"""v 0 0 0
v 2 0 0
v 3 1 0
v 2 2 0
v 0 2 0
v -1 1 0
f 1 2 3 4 5 6
l 1 4
p 2
"""


# ---- PLY
def ply_header(vertex_props, faces, face_list="list uchar int vertex_indices", extra=b""):
    h = b"comment octrace seed\n" + extra
    h += b"element vertex %d\n" % len(vertex_props[1])
    for p in vertex_props[0]:
        h += b"property " + p + b"\n"
    h += b"element face %d\n" % len(faces)
    h += b"property " + face_list.encode() + b"\n"
    return h + b"end_header\n"


TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
QUAD_V = [(0, 0, 0, 0, 0, 1, 255, 0, 0), (1, 0, 0, 0, 0, 1, 0, 255, 0), (1, 1, 0, 0, 0, 1, 0, 0, 255),
          (0, 1, 0, 0, 0, 1, 255, 255, 255)]


def ply_ascii_body():
    """Bodies after 'ply\\nformat ascii 1.0\\n'."""
    xyz = [b"float x", b"float y", b"float z"]
    tetra = ply_header((xyz, TETRA_V), TETRA_F)
    tetra += b"".join(b"%g %g %g\n" % v for v in TETRA_V)
    tetra += b"".join(b"3 %d %d %d\n" % f for f in TETRA_F)
    full = [b"float x", b"float y", b"float z", b"float nx", b"float ny", b"float nz", b"uchar red", b"uchar green",
            b"uchar blue"]
    quad = ply_header((full, QUAD_V), [(0, 1, 2, 3)], "list uchar uint vertex_index")
    quad += b"".join(b"%g %g %g %g %g %g %d %d %d\n" % v for v in QUAD_V)
    quad += b"4 0 1 2 3\n"
    doubles = ply_header(([b"double x", b"double y", b"double z"], TETRA_V), TETRA_F, extra=b"obj_info seed\n")
    doubles += b"".join(b"%g %g %g\n" % v for v in TETRA_V)
    doubles += b"".join(b"3 %d %d %d\n" % f for f in TETRA_F)
    return {"tetra": tetra, "quad_normals_colours": quad, "doubles": doubles}


def ply_binary_body(big):
    """Bodies after the format line; the first byte picks the byte order."""
    e = ">" if big else "<"
    xyz = [b"float x", b"float y", b"float z"]
    tetra = ply_header((xyz, TETRA_V), TETRA_F)
    tetra += b"".join(struct.pack(e + "3f", *v) for v in TETRA_V)
    tetra += b"".join(struct.pack(e + "B3i", 3, *f) for f in TETRA_F)
    full = [b"float x", b"float y", b"float z", b"float nx", b"float ny", b"float nz", b"uchar red", b"uchar green",
            b"uchar blue"]
    quad = ply_header((full, QUAD_V), [(0, 1, 2, 3)], "list uchar uint vertex_index")
    quad += b"".join(struct.pack(e + "6f3B", *v) for v in QUAD_V)
    quad += struct.pack(e + "B4I", 4, 0, 1, 2, 3)
    shorts = ply_header(([b"double x", b"double y", b"double z"], TETRA_V), TETRA_F, "list uchar ushort vertex_indices")
    shorts += b"".join(struct.pack(e + "3d", *v) for v in TETRA_V)
    shorts += b"".join(struct.pack(e + "B3H", 3, *f) for f in TETRA_F)
    prefix = b"\x01" if big else b"\x00"
    return {k: prefix + v for k, v in {"tetra": tetra, "quad_normals_colours": quad, "doubles_ushort": shorts}.items()}


def full_ply(ascii_or_binary_body, binary=False, big=False):
    if not binary:
        return b"ply\nformat ascii 1.0\n" + ascii_or_binary_body
    fmt = b"binary_big_endian" if big else b"binary_little_endian"
    return b"ply\nformat " + fmt + b" 1.0\n" + ascii_or_binary_body[1:]


# ---- glTF and GLB
def triangle_buffers(quad=False, normals=False):
    if quad:
        pos = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
        idx = [0, 1, 2, 0, 2, 3]
    else:
        pos = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
        idx = [0, 1, 2]
    ib = struct.pack("<%dH" % len(idx), *idx)
    ib += b"\0" * (-len(ib) % 4)
    pb = b"".join(struct.pack("<3f", *p) for p in pos)
    nb = b"".join(struct.pack("<3f", 0, 0, 1) for _ in pos) if normals else b""
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(idx) * 2, "target": 34963},
             {"buffer": 0, "byteOffset": len(ib), "byteLength": len(pb), "target": 34962}]
    accessors = [{"bufferView": 0, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
                 {"bufferView": 1, "componentType": 5126, "count": len(pos), "type": "VEC3", "min": [0, 0, 0],
                  "max": [1, 1, 0]}]
    attributes = {"POSITION": 1}
    if normals:
        views.append({"buffer": 0, "byteOffset": len(ib) + len(pb), "byteLength": len(nb), "target": 34962})
        accessors.append({"bufferView": 2, "componentType": 5126, "count": len(pos), "type": "VEC3"})
        attributes["NORMAL"] = 2
    return ib + pb + nb, views, accessors, attributes


def gltf_doc(binary, uri, quad=False, normals=False, emissive=False, node_transform=False):
    data, views, accessors, attributes = triangle_buffers(quad, normals)
    material = {"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.2, 1.0]}}
    if emissive:
        material["emissiveFactor"] = [1.0, 0.9, 0.8]
        material["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": 5.0}}
    node = {"mesh": 0}
    if node_transform:
        node.update({"translation": [1, 2, 3], "rotation": [0, 0.7071068, 0, 0.7071068], "scale": [2, 2, 2]})
    buffer = {"byteLength": len(data)}
    if uri is not None:
        buffer["uri"] = uri
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [node],
           "meshes": [{"primitives": [{"attributes": attributes, "indices": 0, "material": 0}]}],
           "materials": [material], "buffers": [buffer], "bufferViews": views, "accessors": accessors}
    if emissive:
        doc["extensionsUsed"] = ["KHR_materials_emissive_strength"]
    return json.dumps(doc, separators=(",", ":")).encode(), data


def gltf_seeds():
    seeds = {}
    j, data = gltf_doc(False, "mesh.bin")
    seeds["triangle_bin"] = j + SEP + data
    j, data = gltf_doc(False, "mesh.bin", quad=True, normals=True, emissive=True, node_transform=True)
    seeds["quad_normals_emissive_bin"] = j + SEP + data
    _, data = gltf_doc(False, None)
    j, _ = gltf_doc(False, "data:application/octet-stream;base64," + base64.b64encode(data).decode())
    seeds["triangle_data_uri"] = j
    return seeds


def glb(json_bytes, data):
    json_bytes += b" " * (-len(json_bytes) % 4)
    data += b"\0" * (-len(data) % 4)
    chunks = struct.pack("<II", len(json_bytes), 0x4E4F534A) + json_bytes + struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def glb_seeds():
    seeds = {}
    j, data = gltf_doc(True, None)
    seeds["triangle"] = glb(j, data)
    j, data = gltf_doc(True, None, quad=True, normals=True, emissive=True, node_transform=True)
    seeds["quad_normals_emissive"] = glb(j, data)
    return seeds


# ---- scenes (mesh files: the fixtures of fuzz_targets.cpp, beside the scene)
def scene_seeds():
    full = b"""{
  // every field the format has
  "camera": {"position": [0, 1, 3.5], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov_y": 39.3, "near_clip": 0.01},
  "render": {"width": 64, "height": 48, "spp": 4, "max_depth": 8, "seed": 7},
  "background": [0.1, 0.1, 0.2],
  "materials": {
    "white": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
    "light": {"emission": [15, 15, 15]},
    "chrome": {"type": "mirror", "albedo": [0.9, 0.9, 0.9]},
    "water": {"type": "glass", "ior": 1.33, "emission": [0, 0, 0]}
  },
  "objects": [
    {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "chrome"},
    {"type": "quad", "origin": [-1, 0, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "material": "white"},
    {"type": "quad", "origin": [-0.25, 1.99, -0.25], "edge_u": [0.5, 0, 0], "edge_v": [0, 0, 0.5], "material": "light"},
    {"type": "mesh", "file": "tri.obj", "transform": {"scale": [1, 2, 1], "rotate_deg": [0, 45, 0], "translate": [0.5, 0, 0]}},
    {"type": "mesh", "file": "tetra.ply", "material": "water", "transform": {"scale": 0.5}},
    {"type": "mesh", "file": "tetra.ply.gz"}
  ]
}
"""
    minimal = b'{"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]}}'
    mesh_only = b'{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]}, "objects": [{"type": "mesh", "file": "tri.obj"}]}'
    spheres = b"""{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 90},
 "materials": {"m": {"emission": [1, 1, 1]}},
 "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
             {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
             {"type": "sphere", "center": [1e3, 0, 0], "radius": 1e-3, "material": "m"}]}"""
    return {"full": full, "minimal": minimal, "mesh_only": mesh_only, "spheres": spheres}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    ascii_bodies = ply_ascii_body()
    binary_bodies = {**ply_binary_body(False), **{k + "_be": v for k, v in ply_binary_body(True).items()}}
    seeds = {
        "scene_json": scene_seeds(),
        "obj": {"triangles_mtl": OBJ_TRI + SEP + MTL, "negative_indices": OBJ_NEGATIVE, "polygon_lines_points": OBJ_POLY,
                **{n[:-4]: test_file(n) for n in ["quad_face.obj", "light_triangle.obj", "nan_inf.obj",
                                                  "index_out_of_range.obj", "garbage.obj"]}},
        "ply_ascii": ascii_bodies,
        "ply_binary": binary_bodies,
        "ply_gzip": {**{"ascii_" + k: gz(full_ply(v)) for k, v in ascii_bodies.items()},
                     **{"binary_" + k: gz(full_ply(v, True, k.endswith("_be"))) for k, v in binary_bodies.items()},
                     "tetra_binary_testdata": test_file("tetra_binary.ply.gz")},
        "gltf": gltf_seeds(),
        "glb": glb_seeds(),
    }
    tetra_ascii = full_ply(ascii_bodies["tetra"])
    seeds["gunzip"] = {
        "tetra": gz(tetra_ascii),
        "empty": gz(b""),
        "stored": gzip.compress(tetra_ascii, compresslevel=0, mtime=0),
        "two_members": gz(b"first\n") + gz(b"second\n"),
        # FTEXT | FHCRC | FEXTRA | FNAME | FCOMMENT header fields
        "header_fields": b"\x1f\x8b\x08\x1f\0\0\0\0\0\x03" + b"\x04\0ab\0\0" + b"name\0" + b"comment\0" + b"\0\0"
                         + gz(b"x")[10:],
        "testdata": test_file("tetra_binary.ply.gz"),
    }
    seeds["load_mesh"] = {}
    for i, fmt in enumerate(MESH_FORMATS):
        for name, data in seeds[fmt].items():
            seeds["load_mesh"][fmt + "_" + name] = bytes([i]) + data
    for target, files in seeds.items():
        d = os.path.join(out, target)
        os.makedirs(d, exist_ok=True)
        for name, data in files.items():
            with open(os.path.join(d, "seed-" + name), "wb") as f:
                f.write(data)
    print("make_seeds: %d seeds for %d targets in %s" % (sum(len(v) for v in seeds.values()), len(seeds), out))


if __name__ == "__main__":
    main()
