// layout.h is the one definition of the GPU structs; this test asks the driver where it
// put every member and array element (program introspection) and compares with C++'s
// offsetof and sizeof. A member added on one side only, or laid out differently, fails here.
#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <set>

#include "gpu/shader_source.h"
#include "gpu_fixture.h"

namespace ot {
namespace {

struct Member {
  std::size_t offset;
  std::size_t struct_size;
};

#define OT_MEMBER(S, m)                                \
  {                                                    \
#S "." #m, { offsetof(gpu::S, m), sizeof(gpu::S) } \
  }

const std::map<std::string, Member> kCpp = {
    OT_MEMBER(Triangle, v0),
    OT_MEMBER(Triangle, material),
    OT_MEMBER(Triangle, e1),
    OT_MEMBER(Triangle, object),
    OT_MEMBER(Triangle, e2),
    OT_MEMBER(Triangle, flags),
    OT_MEMBER(TriangleNormals, n0),
    OT_MEMBER(TriangleNormals, n1),
    OT_MEMBER(TriangleNormals, n2),
    OT_MEMBER(TriangleNormals, pad),
    OT_MEMBER(Sphere, center),
    OT_MEMBER(Sphere, radius),
    OT_MEMBER(Sphere, material),
    OT_MEMBER(Sphere, object),
    OT_MEMBER(Sphere, pad0),
    OT_MEMBER(Sphere, pad1),
    OT_MEMBER(Material, albedo),
    OT_MEMBER(Material, type),
    OT_MEMBER(Material, emission),
    OT_MEMBER(Material, ior),
    OT_MEMBER(Light, prim),
    OT_MEMBER(Light, cdf),
    OT_MEMBER(OctreeNode, first),
    OT_MEMBER(OctreeNode, count),
    OT_MEMBER(OctreeNode, box_lo),
    OT_MEMBER(OctreeNode, box_hi),
    OT_MEMBER(BvhNode, bmin),
    OT_MEMBER(BvhNode, first),
    OT_MEMBER(BvhNode, bmax),
    OT_MEMBER(BvhNode, count),
    OT_MEMBER(RayQuery, origin),
    OT_MEMBER(RayQuery, tmin),
    OT_MEMBER(RayQuery, dir),
    OT_MEMBER(RayQuery, tmax),
    OT_MEMBER(HitRecord, t),
    OT_MEMBER(HitRecord, prim),
    OT_MEMBER(HitRecord, u),
    OT_MEMBER(HitRecord, v),
    OT_MEMBER(FrameParams, cam_position),
    OT_MEMBER(FrameParams, near_clip),
    OT_MEMBER(FrameParams, cam_forward),
    OT_MEMBER(FrameParams, image_width),
    OT_MEMBER(FrameParams, cam_right),
    OT_MEMBER(FrameParams, image_height),
    OT_MEMBER(FrameParams, cam_up),
    OT_MEMBER(FrameParams, max_depth),
    OT_MEMBER(FrameParams, background),
    OT_MEMBER(FrameParams, seed),
    OT_MEMBER(FrameParams, accel_min),
    OT_MEMBER(FrameParams, num_triangles),
    OT_MEMBER(FrameParams, accel_max),
    OT_MEMBER(FrameParams, num_spheres),
    OT_MEMBER(FrameParams, num_lights),
    OT_MEMBER(FrameParams, light_power),
    OT_MEMBER(FrameParams, selected_object),
    OT_MEMBER(FrameParams, flags),
    OT_MEMBER(FrameParams, accel_root_count),
    OT_MEMBER(FrameParams, aperture_radius),
    OT_MEMBER(FrameParams, focus_distance),
    OT_MEMBER(FrameParams, pixel_spread),
    {"FrameParams.accel_root_list[0]", {offsetof(gpu::FrameParams, accel_root_list), sizeof(gpu::FrameParams)}},
    OT_MEMBER(EnvironmentParams, width),
    OT_MEMBER(EnvironmentParams, height),
    OT_MEMBER(EnvironmentParams, marginal_offset),
    OT_MEMBER(EnvironmentParams, conditional_offset),
    OT_MEMBER(EnvironmentParams, intensity),
    OT_MEMBER(EnvironmentParams, cos_rotation),
    OT_MEMBER(EnvironmentParams, sin_rotation),
    OT_MEMBER(EnvironmentParams, inv_integral),
    OT_MEMBER(TextureDesc, offset),
    OT_MEMBER(TextureDesc, width),
    OT_MEMBER(TextureDesc, height),
    OT_MEMBER(TextureDesc, levels),
    OT_MEMBER(TextureDesc, wrap_s),
    OT_MEMBER(TextureDesc, wrap_t),
    OT_MEMBER(TextureDesc, flags),
    OT_MEMBER(TextureDesc, pad),
    OT_MEMBER(TextureRef, texture),
    OT_MEMBER(TextureRef, rotation),
    OT_MEMBER(TextureRef, uv_offset),
    OT_MEMBER(TextureRef, uv_scale),
    OT_MEMBER(TextureRef, texcoord),
    OT_MEMBER(TextureRef, pad),
    OT_MEMBER(PbrMaterial, base_color),
    OT_MEMBER(PbrMaterial, emission),
    OT_MEMBER(PbrMaterial, metallic),
    OT_MEMBER(PbrMaterial, roughness),
    OT_MEMBER(PbrMaterial, ior),
    OT_MEMBER(PbrMaterial, transmission),
    OT_MEMBER(PbrMaterial, clearcoat),
    OT_MEMBER(PbrMaterial, clearcoat_roughness),
    OT_MEMBER(PbrMaterial, normal_scale),
    OT_MEMBER(PbrMaterial, alpha_cutoff),
    OT_MEMBER(PbrMaterial, flags),
    OT_MEMBER(PbrMaterial, clearcoat_texture.texture),
    OT_MEMBER(PbrMaterial, clearcoat_texture.rotation),
    OT_MEMBER(PbrMaterial, clearcoat_texture.uv_offset),
    OT_MEMBER(PbrMaterial, clearcoat_texture.uv_scale),
    OT_MEMBER(PbrMaterial, clearcoat_texture.texcoord),
    OT_MEMBER(PbrMaterial, clearcoat_texture.pad),
    OT_MEMBER(PbrMaterial, clearcoat_roughness_texture.texture),
    OT_MEMBER(PbrMaterial, clearcoat_roughness_texture.rotation),
    OT_MEMBER(PbrMaterial, clearcoat_roughness_texture.uv_offset),
    OT_MEMBER(PbrMaterial, clearcoat_roughness_texture.uv_scale),
    OT_MEMBER(PbrMaterial, clearcoat_roughness_texture.texcoord),
    OT_MEMBER(PbrMaterial, clearcoat_roughness_texture.pad),
    OT_MEMBER(PbrMaterial, base_color_texture.texture),
    OT_MEMBER(PbrMaterial, base_color_texture.rotation),
    OT_MEMBER(PbrMaterial, base_color_texture.uv_offset),
    OT_MEMBER(PbrMaterial, base_color_texture.uv_scale),
    OT_MEMBER(PbrMaterial, base_color_texture.texcoord),
    OT_MEMBER(PbrMaterial, base_color_texture.pad),
    OT_MEMBER(PbrMaterial, metallic_roughness_texture.texture),
    OT_MEMBER(PbrMaterial, metallic_roughness_texture.rotation),
    OT_MEMBER(PbrMaterial, metallic_roughness_texture.uv_offset),
    OT_MEMBER(PbrMaterial, metallic_roughness_texture.uv_scale),
    OT_MEMBER(PbrMaterial, metallic_roughness_texture.texcoord),
    OT_MEMBER(PbrMaterial, metallic_roughness_texture.pad),
    OT_MEMBER(PbrMaterial, normal_texture.texture),
    OT_MEMBER(PbrMaterial, normal_texture.rotation),
    OT_MEMBER(PbrMaterial, normal_texture.uv_offset),
    OT_MEMBER(PbrMaterial, normal_texture.uv_scale),
    OT_MEMBER(PbrMaterial, normal_texture.texcoord),
    OT_MEMBER(PbrMaterial, normal_texture.pad),
    OT_MEMBER(PbrMaterial, emission_texture.texture),
    OT_MEMBER(PbrMaterial, emission_texture.rotation),
    OT_MEMBER(PbrMaterial, emission_texture.uv_offset),
    OT_MEMBER(PbrMaterial, emission_texture.uv_scale),
    OT_MEMBER(PbrMaterial, emission_texture.texcoord),
    OT_MEMBER(PbrMaterial, emission_texture.pad),
    OT_MEMBER(PbrMaterial, clearcoat_normal_texture.texture),
    OT_MEMBER(PbrMaterial, clearcoat_normal_texture.rotation),
    OT_MEMBER(PbrMaterial, clearcoat_normal_texture.uv_offset),
    OT_MEMBER(PbrMaterial, clearcoat_normal_texture.uv_scale),
    OT_MEMBER(PbrMaterial, clearcoat_normal_texture.texcoord),
    OT_MEMBER(PbrMaterial, clearcoat_normal_texture.pad),
    OT_MEMBER(TriangleAttributes, uv_0),
    OT_MEMBER(TriangleAttributes, uv_1),
    OT_MEMBER(TriangleAttributes, uv_2),
    OT_MEMBER(TriangleAttributes, tangent_0),
    OT_MEMBER(TriangleAttributes, tangent_1),
    OT_MEMBER(TriangleAttributes, tangent_2),
    OT_MEMBER(TriangleAttributes, flags),
    OT_MEMBER(TriangleAttributes, color_01),
    OT_MEMBER(TriangleAttributes, color_2),
    OT_MEMBER(TriangleAttributes, pad0),
    OT_MEMBER(TriangleAttributes, pad1),
};

// One unsized array per struct type (named a_<struct>), all read so that every member is active.
const char* kStructs[] = {"Triangle",          "TriangleNormals", "Sphere",     "Material",    "Light",
                          "OctreeNode",        "BvhNode",         "RayQuery",   "HitRecord",   "FrameParams",
                          "EnvironmentParams", "TextureDesc",     "TextureRef", "PbrMaterial", "TriangleAttributes"};

std::string probe_source() {
  std::string src = "#version 430\nlayout(local_size_x = 1) in;\n";
  src += std::string(gpu::shader_text("layout.h"));
  int binding = 0;
  for (const char* s : kStructs) {
    src +=
        "layout(std430, binding = " + std::to_string(binding++) + ") buffer B" + s + " { " + s + " a_" + s + "[]; };\n";
  }
  src += "layout(std430, binding = " + std::to_string(binding) +
         ") buffer Out { uint sink[]; };\nvoid main() { uint h = 0u;\n";
  return src;
}

// A probe's read of one member (expression `object`.`member`) as a uint; vec3 (and vec2)
// members need a component for float().
std::string probe_read(const std::string& object, const std::string& member) {
  static const std::set<std::string> vec3s = {
      "v0",        "e1",        "e2",           "center",      "albedo",    "emission", "bmin",       "bmax",
      "origin",    "dir",       "cam_position", "cam_forward", "cam_right", "cam_up",   "background", "accel_min",
      "accel_max", "uv_offset", "uv_scale",     "uv_0",        "uv_1",      "uv_2",     "color_01",   "color_2"};
  const std::string leaf = member.substr(member.rfind('.') + 1);             // of a nested struct's member
  bool vector = vec3s.count(leaf) || member.find('[') != std::string::npos;  // arrays are of uvec4
  return "floatBitsToUint(float(" + object + "." + member + (vector ? ".x" : "") + "))";
}

TEST(Layout, EveryMemberAndStrideMatchesTheDriver) {
  test::gl();
  // Touch every member of every struct so that the driver keeps them all.
  std::string src = probe_source();
  for (const auto& [name, m] : kCpp) {
    auto dot = name.find('.');
    src +=
        "  h += " + probe_read("a_" + name.substr(0, dot) + "[gl_GlobalInvocationID.x]", name.substr(dot + 1)) + ";\n";
  }
  src += "  sink[0] = h;\n}\n";
  GLuint program = test::link_compute(src);
  ASSERT_NE(program, 0u);

  GLint count = 0;
  glGetProgramInterfaceiv(program, GL_BUFFER_VARIABLE, GL_ACTIVE_RESOURCES, &count);
  std::map<std::string, bool> seen;
  for (GLint i = 0; i < count; ++i) {
    char name[256];
    glGetProgramResourceName(program, GL_BUFFER_VARIABLE, static_cast<GLuint>(i), sizeof(name), nullptr, name);
    const GLenum props[] = {GL_OFFSET, GL_TOP_LEVEL_ARRAY_STRIDE};
    GLint values[2] = {0, 0};
    glGetProgramResourceiv(program, GL_BUFFER_VARIABLE, static_cast<GLuint>(i), 2, props, 2, nullptr, values);
    std::string n = name;  // e.g. "a_Triangle[0].e1"
    if (n == "sink[0]") continue;
    auto bracket = n.find("[0].");
    ASSERT_TRUE(bracket != std::string::npos && n.rfind("a_", 0) == 0) << n;
    std::string key = n.substr(2, bracket - 2) + "." + n.substr(bracket + 4);
    auto it = kCpp.find(key);
    ASSERT_NE(it, kCpp.end()) << key << " is in GLSL but not in this test's table (or in the C++ struct)";
    EXPECT_EQ(static_cast<std::size_t>(values[0]), it->second.offset) << key << ": offset";
    EXPECT_EQ(static_cast<std::size_t>(values[1]), it->second.struct_size) << key << ": array stride vs sizeof";
    seen[key] = true;
  }
  for (const auto& [name, m] : kCpp) EXPECT_TRUE(seen[name]) << name << " was not reported by the driver";
  glDeleteProgram(program);
}

// FrameParams is read as a uniform block (std140, buffers.glsl): its offsets there must be
// the C++ ones too, and the block exactly sizeof(FrameParams).
TEST(Layout, FrameParamsUniformBlockMatches) {
  test::gl();
  std::string src = "#version 430\nlayout(local_size_x = 1) in;\n" + std::string(gpu::shader_text("layout.h")) +
                    "layout(std140, binding = 0) uniform ParamBlock { FrameParams u; };\n"
                    "layout(std430, binding = 0) buffer Out { uint sink[]; };\nvoid main() {\n";
  std::vector<std::string> members;
  for (const auto& [name, m] : kCpp) {
    if (name.rfind("FrameParams.", 0) != 0) continue;
    members.push_back(name.substr(12));
    src += "  sink[" + std::to_string(members.size()) + "] = " + probe_read("u", members.back()) + ";\n";
  }
  src += "}\n";
  GLuint program = test::link_compute(src);
  ASSERT_NE(program, 0u);
  for (const std::string& m : members) {
    std::string name = "u." + m;
    GLuint index = glGetProgramResourceIndex(program, GL_UNIFORM, name.c_str());
    ASSERT_NE(index, GL_INVALID_INDEX) << name;
    const GLenum prop = GL_OFFSET;
    GLint offset = -1;
    glGetProgramResourceiv(program, GL_UNIFORM, index, 1, &prop, 1, nullptr, &offset);
    EXPECT_EQ(static_cast<std::size_t>(offset), kCpp.at("FrameParams." + m).offset) << name;
  }
  const GLenum size_prop = GL_BUFFER_DATA_SIZE;
  GLint size = 0;
  glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, glGetProgramResourceIndex(program, GL_UNIFORM_BLOCK, "ParamBlock"),
                         1, &size_prop, 1, nullptr, &size);
  EXPECT_EQ(static_cast<std::size_t>(size), sizeof(gpu::FrameParams));
  glDeleteProgram(program);
}

// environment_buffer.glsl's block: env_data[] begins right after the EnvironmentParams
// header, as environment.cpp packs it.
TEST(Layout, EnvironmentBufferDataFollowsItsHeader) {
  test::gl();
  std::string src = "#version 430\nlayout(local_size_x = 1) in;\n" + std::string(gpu::shader_text("layout.h")) +
                    std::string(gpu::shader_text("environment_buffer.glsl")) +
                    "layout(std430, binding = 0) buffer Out { uint sink[]; };\n"
                    "void main() { sink[0] = env.width + floatBitsToUint(env_data[gl_GlobalInvocationID.x]); }\n";
  GLuint program = test::link_compute(src);
  ASSERT_NE(program, 0u);
  GLuint index = glGetProgramResourceIndex(program, GL_BUFFER_VARIABLE, "env_data[0]");
  ASSERT_NE(index, GL_INVALID_INDEX);
  const GLenum prop = GL_OFFSET;
  GLint offset = -1;
  glGetProgramResourceiv(program, GL_BUFFER_VARIABLE, index, 1, &prop, 1, nullptr, &offset);
  EXPECT_EQ(static_cast<std::size_t>(offset), sizeof(gpu::EnvironmentParams));
  glDeleteProgram(program);
}

}  // namespace
}  // namespace ot
