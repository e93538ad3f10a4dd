# Renders an octrace scene file with Blender Cycles, set up to estimate what octrace does:
# CPU, box pixel filter of 1 px, no clamping, no adaptive sampling, no denoising, caustics on,
# every bounce limit = max_depth - 1 (see setup_render), emission from the front side only, the Standard view,
# 32-bit float EXR out. Quads, spheres (exact point-cloud spheres, which Cycles 3.4 does not
# sample as lights; glass ones fine smooth meshes), OBJ/PLY meshes with the
# scene's transform, diffuse (Lambert), mirror and smooth glass materials, a constant
# background and a pinhole camera are translated; anything else is refused.
#
#   blender -b --factory-startup -P cycles_scene.py -- SCENE.json OUT.exr
#           [--spp N] [--width W] [--height H] [--max-depth D] [--seed S] [--threads T]
#
# It prints one line "cycles_seconds: S", the render's wall time (scene set-up excluded).
# Embedded into octrace, which writes it out and runs it for `octrace bench --cycles`.
import argparse
import gzip
import json
import math
import os
import shutil
import sys
import tempfile
import time

import bpy
from mathutils import Matrix, Vector


def strip_comments(text):
    """The scene format allows // comments outside strings."""
    out, i, in_string = [], 0, False
    while i < len(text):
        c = text[i]
        if in_string:
            out.append(c)
            if c == "\\":
                out.append(text[i + 1])
                i += 1
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
            out.append(c)
        elif text.startswith("//", i):
            while i < len(text) and text[i] != "\n":
                i += 1
            continue
        else:
            out.append(c)
        i += 1
    return "".join(out)


PROG = "cycles_scene.py"  # what errors are prefixed with (a script that imports this sets its own)


def fail(what):
    print(PROG + ": error: " + what, file=sys.stderr)
    sys.exit(1)


def arg_parser():
    """The arguments after Blender's "--": the scene, the output, and the render's integers."""
    p = argparse.ArgumentParser(prog=PROG)
    p.add_argument("scene")
    p.add_argument("out")
    for name in ("spp", "width", "height", "max_depth", "seed", "threads"):
        p.add_argument("--" + name.replace("_", "-"), type=int)
    return p


def script_argv():
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


def parse_args():
    return arg_parser().parse_args(script_argv())


def setup_render(scene, r, args):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = args.spp or r.get("spp", 1000)
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = args.seed if args.seed is not None else r.get("seed", 0)
    depth = args.max_depth if args.max_depth is not None else r.get("max_depth", 8)
    if depth < 1:
        fail("max_depth 0 (emission only) has no Cycles setting")
    # octrace's max_depth counts scattering events; Cycles' bounce limit B allows B + 1 of
    # them (B = 0 is direct light): a closed emitting box of albedo 0.5 gives 1.875 with
    # B = 2, octrace's answer for max_depth 3.
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = depth - 1
    c.transparent_max_bounces = depth - 1
    c.volume_bounces = 0
    c.caustics_reflective = c.caustics_refractive = True
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    scene.render.resolution_x = args.width or r.get("width", 600)
    scene.render.resolution_y = args.height or r.get("height", 600)
    scene.render.resolution_percentage = 100
    if args.threads:
        scene.render.threads_mode = "FIXED"
        scene.render.threads = args.threads
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.film_transparent = False
    s = scene.render.image_settings
    s.file_format = "OPEN_EXR"
    s.color_depth = "32"
    s.exr_codec = "ZIP"


def setup_camera(scene, cam):
    pos = Vector(cam["position"])
    forward = (Vector(cam["look_at"]) - pos).normalized()
    right = forward.cross(Vector(cam.get("up", [0, 1, 0]))).normalized()
    up = right.cross(forward)
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(cam.get("fov_y", 39.3))
    data.clip_start = max(cam.get("near_clip", 0.0), 1e-6)
    data.clip_end = 1e8
    obj = bpy.data.objects.new("camera", data)
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0], m[row][1], m[row][2], m[row][3] = right[row], up[row], -forward[row], pos[row]
    obj.matrix_world = m
    scene.collection.objects.link(obj)
    scene.camera = obj


def make_material(name, m):
    kind = m.get("type", "diffuse")
    albedo = m.get("albedo", [1.0] * 3 if kind == "glass" else [0.8] * 3)
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    if kind == "diffuse":
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Roughness"].default_value = 0.0
    elif kind == "mirror":
        bsdf = nodes.new("ShaderNodeBsdfGlossy")
        bsdf.distribution = "SHARP"
    elif kind == "glass":
        bsdf = nodes.new("ShaderNodeBsdfGlass")
        bsdf.distribution = "SHARP"
        bsdf.inputs["IOR"].default_value = m.get("ior", 1.5)
    else:
        fail(f"material {name}: type {kind} has no Cycles translation")
    bsdf.inputs["Color"].default_value = (*albedo, 1.0)
    shader = bsdf.outputs[0]
    emission = m.get("emission", [0.0, 0.0, 0.0])
    if max(emission) > 0.0:
        # Emission from the front side only: the back face scatters but does not emit.
        em = nodes.new("ShaderNodeEmission")
        em.inputs["Color"].default_value = (*emission, 1.0)
        em.inputs["Strength"].default_value = 1.0
        add = nodes.new("ShaderNodeAddShader")
        links.new(bsdf.outputs[0], add.inputs[0])
        links.new(em.outputs[0], add.inputs[1])
        geo = nodes.new("ShaderNodeNewGeometry")
        mix = nodes.new("ShaderNodeMixShader")
        links.new(geo.outputs["Backfacing"], mix.inputs[0])
        links.new(add.outputs[0], mix.inputs[1])
        links.new(bsdf.outputs[0], mix.inputs[2])
        shader = mix.outputs[0]
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(shader, out.inputs["Surface"])
    return mat


def transform_matrix(t):
    s = t.get("scale", 1.0)
    s = [s] * 3 if isinstance(s, (int, float)) else s
    rx, ry, rz = (math.radians(a) for a in t.get("rotate_deg", [0, 0, 0]))
    return (Matrix.Translation(Vector(t.get("translate", [0, 0, 0]))) @ Matrix.Rotation(rz, 4, "Z") @
            Matrix.Rotation(ry, 4, "Y") @ Matrix.Rotation(rx, 4, "X") @ Matrix.Diagonal((*s, 1.0)))


def add_mesh_object(scene, name, verts, faces, material):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], faces)
    mesh.materials.append(material)
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    return obj


def sphere_node_group():
    """Geometry nodes that turn an object's one vertex into a sphere of the object's radius."""
    tree = bpy.data.node_groups.get("octrace.sphere")
    if tree:
        return tree
    tree = bpy.data.node_groups.new("octrace.sphere", "GeometryNodeTree")
    tree.inputs.new("NodeSocketGeometry", "Geometry")
    tree.inputs.new("NodeSocketFloat", "Radius")
    tree.inputs.new("NodeSocketMaterial", "Material")
    tree.outputs.new("NodeSocketGeometry", "Geometry")
    group_in, group_out = tree.nodes.new("NodeGroupInput"), tree.nodes.new("NodeGroupOutput")
    points = tree.nodes.new("GeometryNodeMeshToPoints")
    material = tree.nodes.new("GeometryNodeSetMaterial")
    tree.links.new(group_in.outputs["Geometry"], points.inputs["Mesh"])
    tree.links.new(group_in.outputs["Radius"], points.inputs["Radius"])
    tree.links.new(points.outputs["Points"], material.inputs["Geometry"])
    tree.links.new(group_in.outputs["Material"], material.inputs["Material"])
    tree.links.new(material.outputs["Geometry"], group_out.inputs["Geometry"])
    return tree


def add_sphere(scene, name, o, material, glass):
    """A sphere as an exact point-cloud sphere: a mesh's facets would move the rim of a large
    sphere cut by a wall, such as smallpt's light, by more than its depth. Cycles culls a
    point's back face, though, so a glass sphere, which rays cross, is a 256x128 smooth UV
    sphere (its facets stray 0.007 % of its radius)."""
    if glass:
        bpy.ops.mesh.primitive_uv_sphere_add(segments=256, ring_count=128, radius=o["radius"], location=o["center"])
        bpy.ops.object.shade_smooth()
        bpy.context.active_object.data.materials.append(material)
        return
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([Vector(o["center"])], [], [])
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    modifier = obj.modifiers.new("sphere", "NODES")
    tree = sphere_node_group()
    modifier.node_group = tree
    modifier[tree.inputs["Radius"].identifier] = float(o["radius"])
    modifier[tree.inputs["Material"].identifier] = material


def import_file(path):
    """Imports a mesh file in octrace's own coordinates (no axis conversion)."""
    ext = path.lower()
    if ext.endswith(".ply.gz"):
        tmp = os.path.join(tempfile.mkdtemp(), "mesh.ply")
        with gzip.open(path, "rb") as src, open(tmp, "wb") as dst:
            shutil.copyfileobj(src, dst)
        path, ext = tmp, ".ply"
    before = set(bpy.data.objects)
    if ext.endswith(".obj"):
        bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
    elif ext.endswith(".ply"):
        bpy.ops.import_mesh.ply(filepath=path, axis_forward="Y", axis_up="Z")
    else:
        fail(f"{path}: only OBJ and PLY meshes have a Cycles translation")
    return [o for o in bpy.data.objects if o not in before and o.type == "MESH"]


def file_material(slot_material):
    """A mesh file's own material as octrace reads it: diffuse Kd, emission Ke."""
    principled = next((n for n in slot_material.node_tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    if principled is None:
        return make_material(slot_material.name + ".octrace", {})
    kd = list(principled.inputs["Base Color"].default_value)[:3]
    ke = list(principled.inputs["Emission"].default_value)[:3]
    strength = principled.inputs["Emission Strength"].default_value
    return make_material(slot_material.name + ".octrace", {"albedo": kd, "emission": [strength * e for e in ke]})


def shade_as_octrace(mesh):
    """Vertex normals from the file shade smoothly, as in octrace; without them, flat.
    Blender keeps custom normals relative to each corner's smooth fan, and the importer
    makes faces without smoothing groups flat, so the normals are read out before the
    faces turn smooth and set again after: left as they were, they would be read in the
    new fans and bend by 30 degrees at the median (the deer's)."""
    if not mesh.has_custom_normals:
        for p in mesh.polygons:
            p.use_smooth = False
        return
    mesh.use_auto_smooth = True
    mesh.calc_normals_split()
    normals = [tuple(loop.normal) for loop in mesh.loops]
    mesh.auto_smooth_angle = math.pi
    for p in mesh.polygons:
        p.use_smooth = True
    mesh.normals_split_custom_set(normals)


def add_mesh_file(scene_dir, o, materials):
    m = transform_matrix(o.get("transform", {}))
    for obj in import_file(os.path.join(scene_dir, o["file"])):
        obj.matrix_world = m @ obj.matrix_world
        mesh = obj.data
        if o.get("material"):
            mesh.materials.clear()
            mesh.materials.append(materials[o["material"]])
        else:
            for i, slot in enumerate(mesh.materials):
                mesh.materials[i] = file_material(slot) if slot else make_material("default", {})
        shade_as_octrace(mesh)


def build_scene(path, args):
    with open(path) as f:
        s = json.loads(strip_comments(f.read()))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    setup_render(scene, s.get("render", {}), args)
    setup_camera(scene, s["camera"])
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*s.get("background", [0, 0, 0]), 1.0)
    bg.inputs["Strength"].default_value = 1.0
    scene.world = world
    materials = {name: make_material(name, m) for name, m in s.get("materials", {}).items()}
    scene_dir = os.path.dirname(os.path.abspath(path))
    for i, o in enumerate(s.get("objects", [])):
        kind = o.get("type")
        if kind == "quad":
            p0, u, v = Vector(o["origin"]), Vector(o["edge_u"]), Vector(o["edge_v"])
            add_mesh_object(scene, f"quad{i}", [p0, p0 + u, p0 + u + v, p0 + v], [(0, 1, 2, 3)], materials[o["material"]])
        elif kind == "sphere":
            glass = s.get("materials", {}).get(o["material"], {}).get("type") == "glass"
            add_sphere(scene, f"sphere{i}", o, materials[o["material"]], glass)
        elif kind == "mesh":
            add_mesh_file(scene_dir, o, materials)
        else:
            fail(f"{path}: objects[{i}]: type {kind} has no Cycles translation")
    return scene


def render(scene, out):
    """Renders the scene to `out` and prints Cycles' own seconds (the bench reads them)."""
    scene.render.filepath = os.path.abspath(out)
    start = time.time()
    bpy.ops.render.render(write_still=True)
    print(f"cycles_seconds: {time.time() - start:.3f}")


def main():
    args = parse_args()
    render(build_scene(args.scene, args), args.out)


# docs/fidelity/cycles_gltf.py imports this file for its render settings, camera and transforms.
if __name__ == "__main__":
    main()
