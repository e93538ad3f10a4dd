// The one definition of every GPU data layout (std430), read by C++ and by GLSL.
// C++ includes it as a header (types from GLM); the shaders include it through the
// embedded-source preprocessor. Rules that keep std430 and C++ equal: a vec3 is always
// followed by a 4-byte scalar, and every struct with a vec3 is a multiple of 16 bytes.
// tests/layout_test.cpp compares every offset and stride below with what the driver reports.
#ifndef OCTRACE_LAYOUT_H
#define OCTRACE_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace ot::gpu {
using glm::uvec2;
using glm::uvec4;
using glm::vec3;
using glm::vec4;
using uint = std::uint32_t;
#endif

// Shader storage buffer binding points (OT_BINDING_PARAMS: a uniform buffer).
#define OT_BINDING_PARAMS 0
#define OT_BINDING_TRIANGLES 1
#define OT_BINDING_NORMALS 2
#define OT_BINDING_SPHERES 3
#define OT_BINDING_MATERIALS 4
#define OT_BINDING_LIGHTS 5
#define OT_BINDING_NODES 6
#define OT_BINDING_INDICES 7
#define OT_BINDING_ACCUM 8
#define OT_BINDING_COUNTERS 9
#define OT_BINDING_RAYS 10
#define OT_BINDING_HITS 11
#define OT_BINDING_IDS 12
#define OT_BINDING_AOV 17         // after the material bindings (13-16) below
#define OT_BINDING_ATTRIBUTES 18  // TriangleAttributes per triangle (scenes with PBR materials)
#define OT_BINDING_PBR 19         // PbrMaterial per material (scenes with PBR materials)

// Texture units of the buffer-texture views of the traversal's data (OT_TEXEL_FETCH): the
// triangle, primitive-index and node buffers, read as 32-bit unsigned texels (RGBA for
// Triangle, BvhNode and OctreeNode, R for indices).
#define OT_UNIT_TRIANGLES 8
#define OT_UNIT_INDICES 9
#define OT_UNIT_NODES 10

// FrameParams.flags
#define OT_FLAG_OBJECT_IDS 1u  // pathtrace.comp writes the object each pixel's camera ray hit
#define OT_FLAG_ENV_HIDDEN 2u  // camera rays that miss see `background`, not the environment

// pathtrace.comp's u_adaptive (adaptive sampling; adaptive.comp has the buffers' layout):
// off; every pixel, summing its even samples apart too; only the pixels adaptive.comp
// marked active (the tile's other lanes idle); the pixels of adaptive.comp's list.
#define OT_ADAPTIVE_OFF 0u
#define OT_ADAPTIVE_HALF 1u
#define OT_ADAPTIVE_MASK 2u
#define OT_ADAPTIVE_LIST 3u

#define OT_NO_PRIM 0xFFFFFFFFu
#define OT_NO_OBJECT 0xFFFFFFFFu
#define OT_OCTREE_INTERIOR 0xFFFFFF00u
// The most primitives in the octree's root list (accel.h; FrameParams.accel_root_list).
#define OT_ROOT_LIST_MAX 16
#define OT_BVH_INTERIOR 0xFFFFFFFFu
// The most words the traversals' stacks have (shift_stack.glsl); a kernel uses its tree's
// height + 1 of them, so these bound the trees' heights (static_asserts in the builds).
#define OT_OCTREE_STACK_WORDS 32
#define OT_BVH_STACK_WORDS 64

#define OT_MAT_DIFFUSE 0u
#define OT_MAT_MIRROR 1u
#define OT_MAT_GLASS 2u
#define OT_MAT_PBR 3u  // glTF metallic-roughness: PbrMaterial at the same index (OT_BINDING_PBR)

#define OT_TRI_HAS_NORMALS 1u

// Counter slots (uint each, summed per work group, then one atomic per group).
#define OT_COUNTER_RAYS 0
#define OT_COUNTER_RAYS_HIT 1
#define OT_COUNTER_BAD_SAMPLES 2
#define OT_COUNTER_TRUNCATED 3  // invocations whose loops the driver cut short (see intersect.glsl)
#define OT_COUNTER_COUNT 4

// Triangle for Moeller-Trumbore: v0 and the edges e1 = v1 - v0, e2 = v2 - v0.
// A degenerate triangle is stored with e1 = e2 = 0, which no ray can hit.
struct Triangle {
  vec3 v0;
  uint material;
  vec3 e1;
  uint object;
  vec3 e2;
  uint flags;  // OT_TRI_HAS_NORMALS
};

// Vertex normals of a triangle, each octahedron-encoded into two snorm16 (packSnorm2x16).
struct TriangleNormals {
  uint n0;
  uint n1;
  uint n2;
  uint pad;
};

struct Sphere {
  vec3 center;
  float radius;
  uint material;
  uint object;
  uint pad0;
  uint pad1;
};

struct Material {
  vec3 albedo;
  uint type;  // OT_MAT_*
  vec3 emission;
  float ior;
};

// Emissive primitive; cdf is the inclusive running sum of power (area x luminance) / total.
struct Light {
  uint prim;
  float cdf;
};

// Octree node: a leaf holds count primitives from prim_indices[first], ascending; an
// interior node has count = OT_OCTREE_INTERIOR | mask, its 8 children at
// nodes[first .. first + 7] with first = 8 g + 1 (the root is node 0, then groups of 8),
// child i covering the octant (i & 4 ? upper x : lower x, i & 2 ? y, i & 1 ? z), and bit
// i of mask set unless child i is an empty leaf. box_lo and box_hi bound the part of the
// node's cell that its primitives occupy (see OT_OCTREE_BOX_BITS): for a leaf its
// primitives clipped to the cell, for an interior node the union of its children's boxes.
struct OctreeNode {
  uint first;
  uint count;
  uint box_lo;
  uint box_hi;
};

// A node's content box, per axis in units of 1/1024 of its cell: box_lo holds the lower
// corner (x in bits 0-9, y in 10-19, z in 20-29) as k / 1024, box_hi the upper as (k + 1) / 1024.
#define OT_OCTREE_BOX_BITS 10u

// BVH node: a leaf holds count primitives from prim_indices[first], ascending; an interior node has
// count == OT_BVH_INTERIOR and its children at nodes[first] and nodes[first + 1].
struct BvhNode {
  vec3 bmin;
  uint first;
  vec3 bmax;
  uint count;
};

// Everything a dispatch needs besides the geometry (the kernels read it as a std140 uniform
// block, whose offsets for these members are the std430 ones); camera axes are pre-scaled so that
// a pixel at NDC (x, y) in [-1, 1] looks along forward + x * right + y * up.
struct FrameParams {
  vec3 cam_position;
  float near_clip;
  vec3 cam_forward;
  uint image_width;
  vec3 cam_right;
  uint image_height;
  vec3 cam_up;
  uint max_depth;
  vec3 background;
  uint seed;
  vec3 accel_min;
  uint num_triangles;
  vec3 accel_max;
  uint num_spheres;
  uint num_lights;
  float light_power;
  uint selected_object;
  uint flags;
  uint accel_root_count;                        // the octree's root list (accel.h): accel_root_list[0 .. count)
  float aperture_radius;                        // thin lens (camera.glsl); 0: a pinhole
  float focus_distance;                         // along the view axis
  float pixel_spread;                           // the angle one pixel subtends at the image centre (ray cones)
  uvec4 accel_root_list[OT_ROOT_LIST_MAX / 4];  // primitive ids, four to an element
};

// A ray of the ray-casting kernel, and its answer.
struct RayQuery {
  vec3 origin;
  float tmin;
  vec3 dir;
  float tmax;
};

struct HitRecord {
  float t;
  uint prim;
  float u;
  float v;
};

// ---- Materials, environment light and textures (pbr.glsl, environment.glsl, texture.glsl),
// not bound by any program yet.
#define OT_BINDING_ENVIRONMENT 13  // EnvironmentParams, then env_data[] (environment_buffer.glsl)
#define OT_BINDING_TEXELS 14       // packed RGBA8 texels of every texture and mip level
#define OT_BINDING_TEXTURES 15     // TextureDesc per texture
// The GGX energy table (pbr_buffers.glsl) is a uniform block: storage blocks are few (the
// driver's GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS may be 16, and a PBR path tracer uses 15).
#define OT_UBO_GGX_ENERGY 1

// A glTF metallic-roughness material as pbr_material.glsl reads it (flags: the alpha mode
// in bits 0-1, OT_PBR_DOUBLE_SIDED); factors multiply their textures, as glTF says.
#define OT_ALPHA_OPAQUE 0u
#define OT_ALPHA_MASK 1u
#define OT_ALPHA_BLEND 2u
#define OT_PBR_ALPHA_MODE_MASK 3u
#define OT_PBR_DOUBLE_SIDED 4u

// The GGX energy table for multiple-scattering compensation: the directional albedo
// E(mu, alpha) of a white single-scattering GGX surface on an OT_GGX_ENERGY_N^2 grid,
// mu = cos(theta_o) and alpha from 0 to 1 in equal steps, at [a * N + m], then the
// cosine-weighted average E_avg(alpha) at [N * N + a]; from OT_GGX_ENERGY_E5 on, the same
// two for the weight (1 - wo.h)^5 in place of 1 (E5, E5_avg).
#define OT_GGX_ENERGY_N 32
#define OT_GGX_ENERGY_E5 (OT_GGX_ENERGY_N * OT_GGX_ENERGY_N + OT_GGX_ENERGY_N)

// The environment map's header; env_data[] follows it in the same buffer: radiance as r, g,
// b floats per texel (row-major, top row first), then the marginal CDF over rows (height + 1
// floats, from 0 to 1) at marginal_offset, then one CDF per row (width + 1 floats each) at
// conditional_offset (environment.cpp builds them, environment.glsl reads them).
struct EnvironmentParams {
  uint width;
  uint height;
  uint marginal_offset;
  uint conditional_offset;
  float intensity;
  float cos_rotation;  // of rotate_deg, about +y, counter-clockwise seen from above
  float sin_rotation;
  float inv_integral;  // 1 / mean of luminance x sin(theta) over the texels; 0: a black map
};

// Textures (image/texture.h packs them, texture.glsl reads them): every level of every
// texture in one buffer of 32-bit words, level after level, each row-major with the
// image's top row first (glTF's uv (0, 0) is its top-left corner). A texel is one word of
// RGBA8 (r in the low byte), or two of RGBA16F (OT_TEXTURE_HALF: r and g in the first
// word, b and a in the second, each half in GLSL's packHalf2x16 order).
#define OT_WRAP_REPEAT 0u
#define OT_WRAP_CLAMP 1u
#define OT_WRAP_MIRROR 2u
#define OT_TEXTURE_SRGB 1u  // TextureDesc.flags: RGBA8 whose rgb is sRGB-encoded (alpha is linear)
#define OT_TEXTURE_HALF 2u  // TextureDesc.flags: RGBA16F texels, linear (never with OT_TEXTURE_SRGB)
#define OT_NO_TEXTURE 0xffffffffu

struct TextureDesc {
  uint offset;  // the first word of level 0
  uint width;   // of level 0; level l is max(1, width >> l) x max(1, height >> l)
  uint height;
  uint levels;
  uint wrap_s;  // OT_WRAP_*
  uint wrap_t;
  uint flags;  // OT_TEXTURE_*
  uint pad;
};

#ifdef __cplusplus
using glm::vec2;
#endif

// A material's use of a texture: which one, and KHR_texture_transform's uv' = uv_offset +
// R(rotation) (uv_scale * uv), R = [cos sin; -sin cos] (rotation in radians, counter-clockwise
// in uv space as the extension defines it); texcoord picks TEXCOORD_n.
struct TextureRef {
  uint texture;  // index into TextureDesc[], or OT_NO_TEXTURE
  float rotation;
  vec2 uv_offset;
  vec2 uv_scale;
  uint texcoord;
  uint pad;
};

struct PbrMaterial {
  vec4 base_color;                // linear RGB and alpha factor
  TextureRef base_color_texture;  // sRGB
  vec3 emission;                  // emissive factor x emission strength (linear)
  float metallic;
  TextureRef emission_texture;  // sRGB
  float roughness;
  float ior;
  float transmission;
  float clearcoat;
  TextureRef metallic_roughness_texture;  // linear: G roughness, B metallic
  float clearcoat_roughness;
  float normal_scale;
  float alpha_cutoff;  // OT_ALPHA_MASK
  uint flags;
  TextureRef normal_texture;               // tangent space, linear
  TextureRef clearcoat_normal_texture;     // tangent space, linear
  TextureRef clearcoat_texture;            // linear: R scales clearcoat
  TextureRef clearcoat_roughness_texture;  // linear: G scales clearcoat_roughness
};

// A triangle's vertex attributes for textured materials, per vertex k: TEXCOORD_0 in
// uv_k.xy and TEXCOORD_1 in uv_k.zw (glTF's convention), the tangent octahedron-encoded
// (packSnorm2x16, as TriangleNormals) with its bitangent sign in flags bit k (set: w = -1),
// and COLOR_0 as two packHalf2x16 (rg, ba).
#define OT_ATTR_TANGENTS 8u  // flags: the tangents are given (else generated from the normal)
#define OT_ATTR_COLORS 16u   // flags: the colours are given (else white)
struct TriangleAttributes {
  vec4 uv_0;
  vec4 uv_1;
  vec4 uv_2;
  uint tangent_0;
  uint tangent_1;
  uint tangent_2;
  uint flags;
  uvec4 color_01;  // vertex 0 (rg, ba), vertex 1 (rg, ba)
  uvec2 color_2;
  uint pad0;
  uint pad1;
};

#ifdef __cplusplus
}  // namespace ot::gpu
#endif
#endif  // OCTRACE_LAYOUT_H
