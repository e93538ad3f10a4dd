# Renders a fidelity scene (docs/fidelity/scenes/*.json: octrace's scene format with "pbr"
# materials, glTF meshes and an "environment") with Blender Cycles, for fidelity.py.
#
#   blender -b --factory-startup -P cycles_gltf.py -- SCENE.json OUT.exr
#           [--spp N] [--width W] [--height H] [--max-depth D] [--seed S] [--threads T]
#           [--distribution MULTI_GGX|GGX] [--expect-bounds x0,y0,z0,x1,y1,z1]
#
# The render settings are those of src/bench/cycles_scene.py, which documents and tests
# their equivalence with octrace: CPU, box pixel filter of 1 px, no clamping, no adaptive
# sampling, no denoising, caustics on, every bounce limit = max_depth - 1 (octrace's
# max_depth counts scattering events, a Cycles limit B allows B + 1), the Standard view,
# 32-bit float EXR. Here the film is transparent and the Environment pass is on, so the
# multilayer EXR holds ViewLayer.Combined (the model alone, alpha = the share of camera
# rays that hit it: the metric's mask) and ViewLayer.Env (the environment the camera sees
# directly); Combined.RGB + Env.RGB is the opaque picture.
#
# Geometry stays in octrace's coordinates (y up): the camera is taken as it is, and the
# glTF importer's conversion to Blender's z up, (x, y, z) -> (x, -z, y), is undone on the
# imported objects before the scene's transform. The environment follows octrace's
# convention: a direction d maps to u = 0.5 + atan2(d.x, -d.z) / 2pi, v = acos(d.y) / pi
# (v from the top), and rotate_deg turns the map about +y counter-clockwise seen from
# above. Cycles' equirectangular lookup of a vector E is u = 0.5 - atan2(E.y, E.x) / 2pi,
# v = acos(E.z) / pi from the top, so E = (-d.z, -d.x, d.y) reproduces it; a rotation r
# looks up Ry(-r) d. fidelity.py --check-world verifies both renderers against this.
#
# Materials: "pbr" becomes a Principled BSDF (base colour and alpha by alpha_mode: opaque
# ignores it, mask keeps 1 at or above alpha_cutoff and 0 below, blend uses it; metallic, roughness,
# IOR and Specular = F0 / 0.08 for it, transmission, clearcoat, emission x strength;
# normal_scale is accepted, there being no normal texture to scale); textures are refused. A
# mesh without "material" keeps what Blender's glTF importer made of its file's materials
# (textures, normal maps, KHR_texture_transform, KHR_materials_*). Every Principled BSDF
# gets --distribution (default MULTI_GGX: octrace's GGX compensates the energy lost to
# multiple scattering, as Cycles' Multiscatter GGX does). Imported lights are removed.
# Spheres are fine smooth UV spheres, as in cycles_scene.py. Anything else is refused.
# --expect-bounds fails the render unless the imported meshes' vertices span that box
# (fidelity.py passes the box of the glTF accessors' bounds, in octrace's coordinates).
# It prints one line "cycles_seconds: S", the render's wall time (scene set-up excluded).
import json
import math
import os
import sys

import numpy

numpy.bool = bool  # Debian's numpy 1.24 dropped the alias Blender 3.4's glTF importer uses

import bpy  # noqa: E402
from mathutils import Matrix, Vector  # noqa: E402

# The bench's Cycles translation (src/bench/cycles_scene.py): render settings, camera,
# transforms, errors and the timed render are its, so both compare octrace alike.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src", "bench"))
import cycles_scene as base  # noqa: E402

base.PROG = "cycles_gltf.py"
fail = base.fail
transform_matrix = base.transform_matrix

GLTF_TO_BLENDER = Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))
OCTRACE_TO_CYCLES_ENV = Matrix(((0, 0, -1), (-1, 0, 0), (0, 1, 0)))
PBR_FIELDS = {"type", "base_color", "metallic", "roughness", "ior", "transmission", "clearcoat",
              "clearcoat_roughness", "emission", "emission_strength", "alpha_mode", "alpha_cutoff", "normal_scale"}


def parse_args():
    p = base.arg_parser()
    p.add_argument("--distribution", choices=["MULTI_GGX", "GGX"], default="MULTI_GGX")
    p.add_argument("--expect-bounds", help="x0,y0,z0,x1,y1,z1: the box the imported meshes must fill")
    return p.parse_args(base.script_argv())


def setup_render(scene, r, args):
    """The bench's settings (cycles_scene.py), with a transparent film and the Environment
    pass: the film's alpha is the model's mask, and the two passes add to the picture."""
    base.setup_render(scene, r, args)
    scene.render.film_transparent = True
    scene.view_layers[0].use_pass_environment = True
    scene.render.image_settings.file_format = "OPEN_EXR_MULTILAYER"


def setup_camera(scene, cam):
    """The bench's camera, plus the thin lens: Cycles' aperture radius is focal length /
    (2 f-stop), the focal length in metres."""
    base.setup_camera(scene, cam)
    aperture = cam.get("aperture_radius", 0.0)
    if aperture > 0.0:
        data = scene.camera.data
        data.dof.use_dof = True
        data.dof.focus_distance = cam.get(
            "focus_distance", (Vector(cam["look_at"]) - Vector(cam["position"])).length)
        data.dof.aperture_fstop = data.lens * 1e-3 / (2.0 * aperture)
        data.dof.aperture_blades = 0


def environment_rotation(rotate_deg):
    """The Mapping node's Euler angles for octrace's convention (see the head comment)."""
    undo = Matrix.Rotation(math.radians(-rotate_deg), 3, "Y")
    return (OCTRACE_TO_CYCLES_ENV @ undo).to_euler("XYZ")


def setup_world(scene, scene_dir, s):
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    bg = nodes["Background"]
    env = s.get("environment")
    if env is None:
        bg.inputs["Color"].default_value = (*s.get("background", [0, 0, 0]), 1.0)
        bg.inputs["Strength"].default_value = 1.0
    else:
        path = os.path.join(scene_dir, env["file"])
        try:
            image = bpy.data.images.load(path, check_existing=True)
        except RuntimeError as e:
            fail(f"{path}: environment: {e}")
        tex = nodes.new("ShaderNodeTexEnvironment")
        tex.image = image
        tex.projection = "EQUIRECTANGULAR"
        coords = nodes.new("ShaderNodeTexCoord")
        mapping = nodes.new("ShaderNodeMapping")
        mapping.vector_type = "POINT"
        mapping.inputs["Rotation"].default_value = environment_rotation(env.get("rotate_deg", 0.0))
        links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
        links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
        links.new(tex.outputs["Color"], bg.inputs["Color"])
        bg.inputs["Strength"].default_value = env.get("intensity", 1.0)
        world.cycles_visibility.camera = env.get("visible", True)
    scene.world = world


def make_material(name, m):
    if m.get("type") != "pbr":
        fail(f"materials.{name}: type {m.get('type')} has no translation here (only \"pbr\")")
    unknown = set(m) - PBR_FIELDS
    if unknown:
        fail(f"materials.{name}: {sorted(unknown)[0]} (textures and other fields) has no translation here")
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    p = mat.node_tree.nodes["Principled BSDF"]
    color = list(m.get("base_color", [1.0, 1.0, 1.0]))
    p.inputs["Base Color"].default_value = (*color[:3], 1.0)
    alpha, mode = color[3] if len(color) > 3 else 1.0, m.get("alpha_mode", "opaque")
    if mode == "opaque":
        alpha = 1.0
    elif mode == "mask":
        alpha = 1.0 if alpha >= m.get("alpha_cutoff", 0.5) else 0.0
    elif mode != "blend":
        fail(f"materials.{name}.alpha_mode: unknown mode {mode}")
    p.inputs["Alpha"].default_value = alpha
    p.inputs["Metallic"].default_value = m.get("metallic", 1.0)
    p.inputs["Roughness"].default_value = m.get("roughness", 1.0)
    ior = m.get("ior", 1.5)
    p.inputs["IOR"].default_value = ior
    p.inputs["Specular"].default_value = ((ior - 1.0) / (ior + 1.0)) ** 2 / 0.08
    p.inputs["Transmission"].default_value = m.get("transmission", 0.0)
    p.inputs["Clearcoat"].default_value = m.get("clearcoat", 0.0)
    p.inputs["Clearcoat Roughness"].default_value = m.get("clearcoat_roughness", 0.0)
    p.inputs["Emission"].default_value = (*m.get("emission", [0.0, 0.0, 0.0]), 1.0)
    p.inputs["Emission Strength"].default_value = m.get("emission_strength", 1.0)
    return mat


def add_sphere(o, material):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=256, ring_count=128, radius=o["radius"], location=o["center"])
    obj = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    obj.data.materials.append(material)


def add_gltf(scene_dir, i, o, materials):
    path = os.path.join(scene_dir, o["file"])
    if not path.lower().endswith((".gltf", ".glb")):
        fail(f"{path}: objects[{i}]: only glTF meshes have a translation here")
    before = set(bpy.data.objects)
    try:
        bpy.ops.import_scene.gltf(filepath=path)
    except RuntimeError as e:
        fail(f"{path}: objects[{i}]: glTF import failed: {e}")
    new = [obj for obj in bpy.data.objects if obj not in before]
    for obj in [obj for obj in new if obj.type == "LIGHT"]:
        bpy.data.objects.remove(obj)
    new = [obj for obj in bpy.data.objects if obj not in before]
    for obj in [obj for obj in new if obj.type == "MESH"]:
        obj.data.name = "gltf." + obj.data.name
    m = transform_matrix(o.get("transform", {})) @ GLTF_TO_BLENDER.inverted()
    for obj in [obj for obj in new if obj.parent is None]:
        obj.matrix_world = m @ obj.matrix_world
    if o.get("material"):
        if o["material"] not in materials:
            fail(f"objects[{i}].material: unknown material {o['material']}")
        for obj in [obj for obj in new if obj.type == "MESH"]:
            obj.data.materials.clear()
            obj.data.materials.append(materials[o["material"]])


def check_bounds(expect):
    """Fails unless the imported meshes' vertices span the box expected in octrace's coordinates."""
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for obj in [o for o in bpy.data.objects if o.type == "MESH" and o.data.name.startswith("gltf.")]:
        for v in obj.data.vertices:
            p = obj.matrix_world @ v.co
            lo, hi = [min(a, b) for a, b in zip(lo, p)], [max(a, b) for a, b in zip(hi, p)]
    want = [float(x) for x in expect.split(",")]
    size = max(want[3 + k] - want[k] for k in range(3))
    got = lo + hi
    if any(abs(g - w) > 1e-3 * size for g, w in zip(got, want)):
        fail(f"the imported glTF spans {[round(x, 4) for x in got]}, not the expected {want}: wrong axes")
    print(f"cycles_gltf.py: imported bounds {[round(x, 4) for x in got]} as expected")


def set_distribution(name):
    for mat in bpy.data.materials:
        for node in mat.node_tree.nodes if mat.node_tree else []:
            if node.type == "BSDF_PRINCIPLED":
                node.distribution = name


def build_scene(path, args):
    with open(path) as f:
        s = json.load(f)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    setup_render(scene, s.get("render", {}), args)
    setup_camera(scene, s["camera"])
    scene_dir = os.path.dirname(os.path.abspath(path))
    setup_world(scene, scene_dir, s)
    materials = {name: make_material(name, m) for name, m in s.get("materials", {}).items()}
    for i, o in enumerate(s.get("objects", [])):
        kind = o.get("type")
        if kind == "sphere":
            if o.get("material") not in materials:
                fail(f"{path}: objects[{i}].material: unknown material {o.get('material')}")
            add_sphere(o, materials[o["material"]])
        elif kind == "mesh":
            add_gltf(scene_dir, i, o, materials)
        else:
            fail(f"{path}: objects[{i}]: type {kind} has no translation here")
    set_distribution(args.distribution)
    bpy.context.view_layer.update()
    if args.expect_bounds:
        check_bounds(args.expect_bounds)
    return scene


def main():
    args = parse_args()
    base.render(build_scene(args.scene, args), args.out)


main()
