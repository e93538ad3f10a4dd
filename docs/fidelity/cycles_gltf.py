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
# Spheres are fine smooth 256x128 UV spheres (cycles_scene.py makes exact point-cloud spheres
# of non-glass ones; these carry PBR materials, transmission included). Anything else is refused.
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
    p.add_argument("--material", choices=["principled", "spec"], default="principled",
                   help="principled: Blender's Principled BSDF as made; spec: rebuilt as glTF's BSDF (spec_material)")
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


# --- the spec graph (--material spec) -----------------------------------------------------
#
# Each Principled BSDF rebuilt as a node graph of glTF 2.0's BSDF (Appendix B) with
# KHR_materials_clearcoat, from the same inputs (what the importer linked to the Principled
# node: textures, normal maps, texture transforms; or its values):
#   dielectric = (1 - E_s(n.v, roughness)) Lambert(base colour) + specular
#                specular: GGX (single scattering) with Schlick's Fresnel of F0 from ior
#                on v.h, as Appendix B has it: a Glossy BSDF (F = 1) weighted by
#                E_s / E_1 (n.v, roughness), so that its directional albedo is E_s, the
#                Schlick lobe's (exactly so for a smooth lobe, where the weight is
#                Schlick's F of n.v). Blender's Principled specular uses the exact
#                Fresnel instead, up to 25 % above Schlick's at ior 1.5 (cos 0.5: 0.089
#                against 0.070).
#   metal      = GGX with F from F0 = base colour (a Principled node with metallic 1, its
#                distribution --distribution: MULTI_GGX compensates as octrace's metals do)
#   material   = mix(dielectric, metal, metallic)
#   coated     = mix(material, GGX(clearcoat roughness, clearcoat normal, F = 1),
#                    clearcoat x (0.04 + 0.96 (1 - n_c.v)^5))    (KHR_materials_clearcoat's fresnel_coat)
#   then emission added, alpha as a mix with Transparent.
# Appendix B's fresnel_mix weights the diffuse by 1 - F(v.h), which depends on the light
# direction; a Cycles closure's weight cannot, so the base is weighted by 1 - E_s(n.v), the
# share of the light from v that the specular lobe does not reflect (E_s: its directional
# albedo, tabulated below; "albedo scaling", how Khronos' sample viewer and three.js apply
# fresnel_mix to image-based light). Transmission has no translation here.

SPEC_LUT = 64  # E_s's table: n.v and roughness from 0 to 1 in 64 steps each


def fresnel_schlick(c, ior):
    """Schlick's Fresnel of F0 = ((ior - 1) / (ior + 1))^2, glTF's, c > 0."""
    f0 = ((ior - 1.0) / (ior + 1.0)) ** 2
    return f0 + (1.0 - f0) * (1.0 - c) ** 5


def specular_albedo_table(ior, n=SPEC_LUT, strata=64):
    """[roughness][mu] -> (E_s, E_1): the directional albedos of a GGX lobe (alpha =
    roughness^2, Smith G1(o) G1(i), as Cycles' Glossy BSDF) with Schlick's F of ior on v.h
    and with F = 1, by visible-normal sampling (Heitz 2018) on strata x strata midpoints:
    E = mean of F G1(i)."""
    u1, u2 = numpy.meshgrid((numpy.arange(strata) + 0.5) / strata, (numpy.arange(strata) + 0.5) / strata)
    u1, u2 = u1.ravel(), u2.ravel()
    table = numpy.zeros((n, n, 2))
    for a_i in range(n):
        alpha = max((a_i / (n - 1)) ** 2, 1e-4)
        for m_i in range(n):
            mu = max(m_i / (n - 1), 1e-3)
            v = numpy.array([math.sqrt(1.0 - mu * mu), 0.0, mu])
            vh = numpy.array([alpha * v[0], 0.0, v[2]])
            vh /= numpy.linalg.norm(vh)
            t1 = numpy.array([0.0, 1.0, 0.0]) if vh[2] > 0.9999 else numpy.cross([0.0, 0.0, 1.0], vh)
            t1 /= numpy.linalg.norm(t1)
            t2 = numpy.cross(vh, t1)
            r, phi = numpy.sqrt(u1), 2.0 * math.pi * u2
            s = 0.5 * (1.0 + vh[2])
            p1 = r * numpy.cos(phi)
            p2 = (1.0 - s) * numpy.sqrt(numpy.maximum(0.0, 1.0 - p1 * p1)) + s * r * numpy.sin(phi)
            p3 = numpy.sqrt(numpy.maximum(0.0, 1.0 - p1 * p1 - p2 * p2))
            nh = p1[:, None] * t1 + p2[:, None] * t2 + p3[:, None] * vh
            h = numpy.stack([alpha * nh[:, 0], alpha * nh[:, 1], numpy.maximum(nh[:, 2], 1e-7)], axis=1)
            h /= numpy.linalg.norm(h, axis=1)[:, None]
            vdh = h @ v
            wi_z = 2.0 * vdh * h[:, 2] - mu
            ok = (wi_z > 0.0) & (vdh > 0.0)
            c2 = numpy.clip(wi_z, 1e-7, 1.0) ** 2
            g1i = 2.0 / (1.0 + numpy.sqrt(1.0 + alpha * alpha * (1.0 - c2) / c2))
            f = fresnel_schlick(numpy.clip(vdh, 0.0, 1.0), ior)
            table[a_i, m_i, 0] = numpy.where(ok, f * g1i, 0.0).mean()
            table[a_i, m_i, 1] = numpy.where(ok, g1i, 0.0).mean()
    return table


_spec_lut_images = {}


def spec_lut_image(ior):
    key = round(ior, 4)
    if key not in _spec_lut_images:
        table = specular_albedo_table(ior)
        image = bpy.data.images.new(f"spec_albedo_ior{key}", SPEC_LUT, SPEC_LUT, float_buffer=True)
        image.colorspace_settings.name = "Non-Color"
        # R: E_s (the diffuse base's weight is 1 - R); G: E_s / E_1 (the Glossy lobe's weight).
        e_s, e_1 = table[..., 0].reshape(-1), table[..., 1].reshape(-1)
        rgba = numpy.ones((e_s.size, 4))
        rgba[:, 0] = e_s
        rgba[:, 1] = numpy.where(e_1 > 1e-9, e_s / numpy.maximum(e_1, 1e-9), fresnel_schlick(1e-3, ior))
        rgba[:, 2] = 0.0
        image.pixels.foreach_set(rgba.astype(numpy.float32).ravel())
        image.pack()
        _spec_lut_images[key] = image
    return _spec_lut_images[key]


class Graph:
    """Helpers to wire a material's node tree."""

    def __init__(self, tree):
        self.nodes, self.links = tree.nodes, tree.links

    def node(self, kind, **props):
        n = self.nodes.new(kind)
        for k, v in props.items():
            setattr(n, k, v)
        return n

    def feed(self, socket, value):
        """value: an output socket to link from, or a constant."""
        if isinstance(value, bpy.types.NodeSocket):
            self.links.new(value, socket)
        elif value is not None:
            socket.default_value = value

    def math(self, op, a, b=None, c=None, clamp=False):
        n = self.node("ShaderNodeMath", operation=op, use_clamp=clamp)
        for i, v in enumerate((a, b, c)):
            self.feed(n.inputs[i], v)
        return n.outputs[0]

    def facing_cos(self, normal):
        """|n.v| about a normal (an output socket, or None for the shading normal)."""
        lw = self.node("ShaderNodeLayerWeight")
        lw.inputs["Blend"].default_value = 0.5
        self.feed(lw.inputs["Normal"], normal)
        return self.math("SUBTRACT", 1.0, lw.outputs["Facing"], clamp=True)


def principled_inputs(p):
    """Each input of a Principled node: the socket linked to it, or its value."""
    out = {}
    for s in p.inputs:
        if s.is_linked:
            out[s.name] = s.links[0].from_socket
        elif hasattr(s, "default_value"):
            v = s.default_value
            out[s.name] = tuple(v) if hasattr(v, "__len__") else v
        else:
            out[s.name] = None  # an unlinked Normal: the shading normal
    return out


def single_lobe_principled(g, distribution, base_color, metallic, roughness, specular, normal):
    p = g.node("ShaderNodeBsdfPrincipled", distribution=distribution)
    g.feed(p.inputs["Base Color"], base_color)
    p.inputs["Metallic"].default_value = metallic
    g.feed(p.inputs["Roughness"], roughness)
    p.inputs["Specular"].default_value = specular
    p.inputs["Specular Tint"].default_value = 0.0
    p.inputs["Sheen"].default_value = 0.0
    p.inputs["Clearcoat"].default_value = 0.0
    p.inputs["Subsurface"].default_value = 0.0
    p.inputs["Transmission"].default_value = 0.0
    g.feed(p.inputs["Normal"], normal)
    return p.outputs["BSDF"]


def spec_material(mat, p, distribution):
    """Replaces the Principled node p of mat by the spec graph (see above)."""
    x = principled_inputs(p)
    if isinstance(x["Transmission"], bpy.types.NodeSocket) or x["Transmission"] > 0.0:
        fail(f"material {mat.name}: transmission has no translation in the spec graph")
    if not isinstance(x["IOR"], float):
        fail(f"material {mat.name}: a textured IOR has no translation in the spec graph")
    ior = max(x["IOR"], 1.0 + 1e-4)
    consumers = [link.to_socket for link in p.outputs["BSDF"].links]
    mat.node_tree.nodes.remove(p)
    g = Graph(mat.node_tree)
    rough = g.math("ADD", x["Roughness"], 0.0, clamp=True)
    # The diffuse base: Lambert of base colour x (1 - E_s(n.v, roughness)).
    lut = g.node("ShaderNodeTexImage", image=spec_lut_image(ior), interpolation="Linear", extension="EXTEND")
    scale, half = (SPEC_LUT - 1.0) / SPEC_LUT, 0.5 / SPEC_LUT  # texel centres hold the nodes
    uv = g.node("ShaderNodeCombineXYZ")
    g.feed(uv.inputs["X"], g.math("MULTIPLY_ADD", g.facing_cos(x["Normal"]), scale, half))
    g.feed(uv.inputs["Y"], g.math("MULTIPLY_ADD", rough, scale, half))
    g.links.new(uv.outputs["Vector"], lut.inputs["Vector"])
    albedo = g.node("ShaderNodeSeparateRGB")
    g.links.new(lut.outputs["Color"], albedo.inputs["Image"])
    weight = g.math("SUBTRACT", 1.0, albedo.outputs["R"], clamp=True)
    tint = g.node("ShaderNodeMixRGB", blend_type="MULTIPLY")
    tint.inputs["Fac"].default_value = 1.0
    g.feed(tint.inputs["Color1"], x["Base Color"])
    g.feed(tint.inputs["Color2"], weight)
    diffuse = g.node("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Roughness"].default_value = 0.0  # Lambert
    g.links.new(tint.outputs["Color"], diffuse.inputs["Color"])
    g.feed(diffuse.inputs["Normal"], x["Normal"])
    glossy = g.node("ShaderNodeBsdfGlossy", distribution="GGX")
    g.feed(glossy.inputs["Roughness"], rough)
    g.feed(glossy.inputs["Normal"], x["Normal"])
    grey = g.node("ShaderNodeCombineRGB")
    for k in "RGB":
        g.links.new(albedo.outputs["G"], grey.inputs[k])
    g.links.new(grey.outputs["Image"], glossy.inputs["Color"])
    spec = glossy.outputs["BSDF"]
    dielectric = g.node("ShaderNodeAddShader")
    g.links.new(diffuse.outputs["BSDF"], dielectric.inputs[0])
    g.links.new(spec, dielectric.inputs[1])
    metal = single_lobe_principled(g, distribution, x["Base Color"], 1.0, rough, 0.5, x["Normal"])
    body = g.node("ShaderNodeMixShader")
    g.feed(body.inputs["Fac"], g.math("ADD", x["Metallic"], 0.0, clamp=True))
    g.links.new(dielectric.outputs["Shader"], body.inputs[1])
    g.links.new(metal, body.inputs[2])
    out = body.outputs["Shader"]
    if isinstance(x["Clearcoat"], bpy.types.NodeSocket) or x["Clearcoat"] > 0.0:
        coat = g.node("ShaderNodeBsdfGlossy", distribution="GGX")
        coat.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        g.feed(coat.inputs["Roughness"], x["Clearcoat Roughness"])
        g.feed(coat.inputs["Normal"], x["Clearcoat Normal"])
        m5 = g.math("POWER", g.math("SUBTRACT", 1.0, g.facing_cos(x["Clearcoat Normal"])), 5.0)
        fresnel = g.math("MULTIPLY_ADD", m5, 0.96, 0.04)
        coated = g.node("ShaderNodeMixShader")
        g.feed(coated.inputs["Fac"], g.math("MULTIPLY", x["Clearcoat"], fresnel, clamp=True))
        g.links.new(out, coated.inputs[1])
        g.links.new(coat.outputs["BSDF"], coated.inputs[2])
        out = coated.outputs["Shader"]
    emission = g.node("ShaderNodeEmission")
    g.feed(emission.inputs["Color"], x["Emission"])
    g.feed(emission.inputs["Strength"], x["Emission Strength"])
    lit = g.node("ShaderNodeAddShader")
    g.links.new(out, lit.inputs[0])
    g.links.new(emission.outputs["Emission"], lit.inputs[1])
    out = lit.outputs["Shader"]
    if isinstance(x["Alpha"], bpy.types.NodeSocket) or x["Alpha"] < 1.0:
        cut = g.node("ShaderNodeMixShader")
        g.feed(cut.inputs["Fac"], x["Alpha"])
        g.links.new(g.node("ShaderNodeBsdfTransparent").outputs["BSDF"], cut.inputs[1])
        g.links.new(out, cut.inputs[2])
        out = cut.outputs["Shader"]
    for socket in consumers:
        g.links.new(out, socket)


def rebuild_as_spec(distribution):
    for mat in list(bpy.data.materials):
        if not mat.node_tree:
            continue
        for p in [n for n in mat.node_tree.nodes if n.type == "BSDF_PRINCIPLED"]:
            spec_material(mat, p, distribution)
    print(f"cycles_gltf.py: materials rebuilt as the spec graph ({len(_spec_lut_images)} albedo table(s))")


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
    if args.material == "spec":
        rebuild_as_spec(args.distribution)
    bpy.context.view_layer.update()
    if args.expect_bounds:
        check_bounds(args.expect_bounds)
    return scene


def main():
    args = parse_args()
    base.render(build_scene(args.scene, args), args.out)


main()
