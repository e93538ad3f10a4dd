#!/usr/bin/env python3
"""Writes the bad input files of tests/data/bad (README.md there lists what each must give).
The files are committed; this script documents how each was made and remakes them.

Usage: python3 tests/data/bad/generate.py
"""
import gzip
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
CAMERA = '"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]}'


def write(name, data):
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def ply_header(fmt, vertices, faces, index_type="int"):
    return ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "element face %d\nproperty list uchar %s vertex_indices\nend_header\n" % (fmt, vertices, faces, index_type)).encode()


CUBE_V = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
CUBE_F = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4),
          (1, 5, 7), (1, 7, 3)]


def cube_ascii_ply():
    body = "".join("%g %g %g\n" % v for v in CUBE_V) + "".join("3 %d %d %d\n" % f for f in CUBE_F)
    return ply_header("ascii", len(CUBE_V), len(CUBE_F)) + body.encode()


def cube_binary_ply(faces=CUBE_F):
    body = b"".join(struct.pack("<3f", *v) for v in CUBE_V) + b"".join(struct.pack("<B3i", 3, *f) for f in faces)
    return ply_header("binary_little_endian", len(CUBE_V), len(faces)) + body


def gltf_parts(indices=(0, 1, 2), count=3, byte_length=None, uri="triangle.bin"):
    ib = struct.pack("<3H", *indices) + b"\0\0"
    pb = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    data = ib + pb
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],
           "buffers": [{"byteLength": len(data) if byte_length is None else byte_length}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 6},
                           {"buffer": 0, "byteOffset": 8, "byteLength": 36}],
           "accessors": [{"bufferView": 0, "componentType": 5123, "count": 3, "type": "SCALAR"},
                         {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3",
                          "min": [0, 0, 0], "max": [1, 1, 0]}]}
    if uri is not None:
        doc["buffers"][0]["uri"] = uri
    return doc, data


def glb(doc, data):
    j = json.dumps(doc).encode()
    j += b" " * (-len(j) % 4)
    data += b"\0" * (-len(data) % 4)
    chunks = struct.pack("<II", len(j), 0x4E4F534A) + j + struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def main():
    # ---- meshes: malformed, truncated, out of range
    ascii_cube = cube_ascii_ply()
    write("truncated_ascii.ply", ascii_cube[: len(ascii_cube) - 40])
    binary_cube = cube_binary_ply()
    write("truncated_binary.ply", binary_cube[: len(binary_cube) - 30])
    write("truncated.ply.gz", gzip.compress(ascii_cube, mtime=0)[:60])
    damaged = bytearray(gzip.compress(ascii_cube, mtime=0))
    damaged[-6] ^= 0xFF  # the CRC-32 of the trailer
    write("bad_crc.ply.gz", bytes(damaged))
    write("empty.ply.gz", b"")
    write("index_out_of_range_binary.ply", cube_binary_ply(CUBE_F[:-1] + [(1, 7, 1000)]))
    write("negative_index_binary.ply", cube_binary_ply(CUBE_F[:-1] + [(1, 7, -5)]))
    write("huge_face_count.ply", ply_header("binary_little_endian", 3, 4000000000)
          + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2))
    write("huge_vertex_count.ply", ply_header("ascii", 2000000000, 1) + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    write("header_only.ply", b"ply\nformat ascii 1.0\nend_header\n")
    write("negative_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n")
    write("zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    write("truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\nf 2 4 ")
    write("binary_garbage.obj", bytes((i * 7919 + 13) % 256 for i in range(2048)))
    write("points_and_lines_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\nl 1 2\nl 2 3\n")
    write("comments_only.obj", "# nothing but a comment\n# and another\n")
    write("missing_mtl.obj", "mtllib no_such_file.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl nothing\nf 1 2 3\n")
    write("unknown_format.xyz", "this is no mesh format at all\n")
    doc, data = gltf_parts()
    write("malformed.gltf", json.dumps(doc)[:-30])
    write("missing_buffer.gltf", json.dumps(gltf_parts(uri="no_such_buffer.bin")[0]))
    doc, data = gltf_parts(uri="short.bin", byte_length=44)
    write("short.bin", data[:20])
    write("buffer_too_short.gltf", json.dumps(doc))
    doc, data = gltf_parts(indices=(0, 1, 40000), uri="bad_index.bin")
    write("bad_index.bin", data)
    write("index_out_of_range.gltf", json.dumps(doc))
    doc, data = gltf_parts(count=3000, uri="bad_count.bin")
    write("bad_count.bin", data)
    write("accessor_past_buffer.gltf", json.dumps(doc))
    write("deep_nesting.gltf", '{"asset": {"version": "2.0"}, "extras": ' + "[" * 3000 + "]" * 3000 + "}")
    good_glb = glb(*gltf_parts(uri=None))
    write("truncated.glb", good_glb[: len(good_glb) // 2])
    write("bad_magic.glb", b"glTX" + good_glb[4:])
    write("chunk_past_end.glb", good_glb[:12] + struct.pack("<I", 0x7FFFFFF0) + good_glb[16:])
    write("empty.glb", b"")
    # ---- meshes that load: what rendering can go on with, with a warning and a count
    write("nan_inf.ply", ply_header("ascii", 6, 2) + b"nan 0 0\n1 0 0\n0 1 0\ninf 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n3 3 4 5\n")
    write("huge_coordinates.obj", "v 0 0 0\nv 3e38 0 0\nv 0 3e38 0\nv 1e39 0 0\nv 0 1 0\nv 0 0 1\n"
          "v -2 -2 0\nv -1 -2 0\nv -2 -1 0\nf 1 2 3\nf 4 5 6\nf 7 8 9\n")
    write("zero_area.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 4\nf 4 4 4\n")
    write("mixed_degenerate.obj", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nv 5 5 5\nv 6 6 6\nv 7 7 7\n"
          "f 1 2 3\nf 4 5 6\nf 1 1 1\n")
    write("duplicate_triangles.obj", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\n"
          "f 1 2 3\nf 1 2 3\nf 2 3 1\nf 4 5 6\nf 1 3 2\n")
    # ---- scenes
    scenes = {
        "empty_file.json": "",
        "malformed.json": '{\n  "camera": {"position": [0, 0, 3],\n    "look_at": [0 0 0]}\n}\n',
        "truncated.json": '{\n  %s,\n  "objects": [{"type": "sphere", "center": [0, 0' % CAMERA,
        "binary_garbage.json": bytes((i * 31 + 7) % 256 for i in range(512)),
        "nan_literal.json": '{"camera": {"position": [0, 0, NaN], "look_at": [0, 0, 0]}}',
        "number_overflow.json": '{"camera": {"position": [0, 0, 1e400], "look_at": [0, 0, 0]}}',
        "deep_nesting.json": '{"camera": ' + "[" * 2000 + "]" * 2000 + "}",
        "not_an_object.json": "[1, 2, 3]",
        "unknown_field.json": '{%s,\n "objects": [], "lights": []}' % CAMERA,
        # A key with an escaped newline (the scene fuzzer found it): the error must stay one line.
        "field_with_newline.json": '{%s,\n "r\\nder": {"width": 64}}' % CAMERA,
        "repeated_field.json": '{%s,\n "camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]}}' % CAMERA,
        "wrong_type.json": '{%s,\n "render": {"width": "wide"}}' % CAMERA,
        "unknown_material.json": '{%s, "materials": {"m": {}},\n "objects": [{"type": "sphere", "center": [0, 0, 0], '
                                 '"radius": 1, "material": "gold"}]}' % CAMERA,
        "unknown_object_type.json": '{%s,\n "objects": [{"type": "cone"}]}' % CAMERA,
        "no_camera.json": '{"objects": []}',
        "camera_at_target.json": '{"camera": {"position": [1, 2, 3], "look_at": [1, 2, 3]}}',
        "camera_up_parallel.json": '{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 0, 5]}}',
        "camera_up_zero.json": '{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 0, 0]}}',
        "camera_far_away.json": '{"camera": {"position": [1e30, 1e30, 1e30], "look_at": [-1e30, -1e30, -1e30], '
                                '"up": [1e30, 1e30, 0]}}',
        "fov_zero.json": '{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 0}}',
        "fov_180.json": '{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 180}}',
        "width_zero.json": '{%s,\n "render": {"width": 0}}' % CAMERA,
        "width_huge.json": '{%s,\n "render": {"width": 1000000, "height": 10}}' % CAMERA,
        "pixels_too_many.json": '{%s,\n "render": {"width": 32768, "height": 32768}}' % CAMERA,
        "spp_zero.json": '{%s,\n "render": {"spp": 0}}' % CAMERA,
        "spp_negative.json": '{%s,\n "render": {"spp": -4}}' % CAMERA,
        "spp_huge.json": '{%s,\n "render": {"spp": 100000000000000}}' % CAMERA,
        "spp_fraction.json": '{%s,\n "render": {"spp": 2.5}}' % CAMERA,
        "max_depth_huge.json": '{%s,\n "render": {"max_depth": 100000}}' % CAMERA,
        "seed_negative.json": '{%s,\n "render": {"seed": -1}}' % CAMERA,
        "sphere_radius_zero.json": '{%s, "materials": {"m": {}},\n "objects": [{"type": "sphere", "center": [0, 0, 0], '
                                   '"radius": 0, "material": "m"}]}' % CAMERA,
        "quad_degenerate.json": '{%s, "materials": {"m": {}},\n "objects": [{"type": "quad", "origin": [0, 0, 0], '
                                '"edge_u": [1, 0, 0], "edge_v": [2, 0, 0], "material": "m"}]}' % CAMERA,
        "albedo_out_of_range.json": '{%s, "materials": {"m": {"albedo": [2, 0, 0]}}}' % CAMERA,
        "emission_negative.json": '{%s, "materials": {"m": {"emission": [-1, 0, 0]}}}' % CAMERA,
        "ior_on_diffuse.json": '{%s, "materials": {"m": {"ior": 1.5}}}' % CAMERA,
        "scale_zero.json": '{%s, "objects": [{"type": "mesh", "file": "../light_triangle.obj", '
                           '"transform": {"scale": 0}}]}' % CAMERA,
        "mesh_missing.json": '{%s, "objects": [{"type": "mesh", "file": "no_such_mesh.obj"}]}' % CAMERA,
        "mesh_is_folder.json": '{%s, "objects": [{"type": "mesh", "file": "."}]}' % CAMERA,
        "mesh_empty_name.json": '{%s, "objects": [{"type": "mesh", "file": ""}]}' % CAMERA,
        "objects_not_array.json": '{%s, "objects": {"type": "sphere"}}' % CAMERA,
        # Scenes that render, with a warning and a count.
        "empty_scene.json": '{%s}' % CAMERA,
        "camera_looking_away.json": '{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 10]}, '
                                    '"materials": {"m": {"emission": [1, 1, 1]}},\n "objects": [{"type": "sphere", '
                                    '"center": [0, 0, 0], "radius": 1, "material": "m"}]}',
        "near_clip_past_everything.json": '{"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "near_clip": 100}, '
                                          '"materials": {"m": {"emission": [1, 1, 1]}},\n "objects": [{"type": '
                                          '"sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]}',
        "no_light.json": '{%s, "materials": {"m": {}},\n "objects": [{"type": "sphere", "center": [0, 0, 0], '
                         '"radius": 1, "material": "m"}]}' % CAMERA,
        "scale_overflow.json": '{%s, "background": [1, 1, 1], "objects": [{"type": "mesh", '
                               '"file": "../light_triangle.obj", "transform": {"scale": 1e30}}]}' % CAMERA,
        "huge_sphere.json": '{%s, "materials": {"m": {"emission": [1, 1, 1]}},\n "objects": [{"type": "sphere", '
                            '"center": [0, 0, 0], "radius": 1e30, "material": "m"}]}' % CAMERA,
        "far_apart.json": '{%s, "materials": {"m": {"emission": [1, 1, 1]}},\n "objects": [{"type": "sphere", '
                          '"center": [0, 0, 0], "radius": 1, "material": "m"}, {"type": "sphere", "center": '
                          '[1e30, 0, 0], "radius": 1e-30, "material": "m"}]}' % CAMERA,
    }
    for name, text in scenes.items():
        write(name, text)
    # ---- checkpoints (for --resume and merge)
    header = struct.pack("<8s6I4Qd", b"OTCKPT01", 16, 16, 1, 8, 0, 0, 0, 0, 0, 0, 0.0)
    write("truncated.ckpt", header + b"\0" * 100)
    write("huge_size_header.ckpt", struct.pack("<8s6I4Qd", b"OTCKPT01", 32768, 32768, 1, 8, 0, 0, 0, 0, 0, 0, 0.0))
    write("zero_size.ckpt", struct.pack("<8s6I4Qd", b"OTCKPT01", 0, 16, 1, 8, 0, 0, 0, 0, 0, 0, 0.0))
    write("garbage.ckpt", b"not a checkpoint at all\n")


if __name__ == "__main__":
    main()
