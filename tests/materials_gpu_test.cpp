// The material, environment and texture shader files on the driver: tests/shaders/
// materials_check.comp runs pbr_sample / pbr_eval / pbr_pdf, env_sample / env_eval /
// env_pdf, tex_sample and pbr_surface on 1024 random inputs, and every output must equal
// what the C++ compilation of the same files computes, to 1 % (the driver's sin, pow and
// sqrt round differently), and the densities of near-mirror lobes to 10 %.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "gpu/buffer.h"
#include "gpu/shader_source.h"
#include "gpu_fixture.h"
#include "image/texture.h"
#include "scene/environment.h"
#include "scene/material_kernels.h"
#include "support/sphere_chi_square.h"

namespace ot {
namespace {

using glsl::vec2;
using glsl::vec3;
using glsl::vec4;

// The check shader with its #include lines replaced by the embedded files (each once).
std::string check_shader_source() {
  std::ifstream in(std::string(OCTRACE_TEST_SHADER_DIR) + "/materials_check.comp");
  std::stringstream text;
  text << in.rdbuf();
  static const std::regex include_re(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
  std::set<std::string> seen;
  std::string out, line;
  std::istringstream lines(text.str());
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_match(line, m, include_re)) {
      if (seen.insert(m[1].str()).second) out += std::string(gpu::shader_text(m[1].str())) + "\n";
    } else if (line.find("GL_GOOGLE_include_directive") == std::string::npos) {
      out += line + "\n";
    }
  }
  return out;
}

bool close(float gpu, float cpu) {
  if (std::isnan(gpu) || std::isnan(cpu)) return false;
  return std::abs(gpu - cpu) <= 1e-5f + 1e-2f * std::max(std::abs(gpu), std::abs(cpu));
}

TEST(MaterialsGpu, DriverAgreesWithTheCppCompilation) {
  const auto& info = test::gl().info();
  const int n = 1024;
  // Inputs: wo and wi anywhere on the sphere (wo below the normal is inside), uniform u,
  // roughness from 0 to 1, metallic and transmission at their ends or between.
  std::vector<vec4> inputs;
  glsl::Functions fn;
  test::Uniforms u(17);
  for (int i = 0; i < n; ++i) {
    vec3 wo = fn.sample_uniform_sphere(u.next2()), wi = fn.sample_uniform_sphere(u.next2());
    float metallic = i % 3 == 0 ? 1.0f : (i % 3 == 1 ? 0.0f : u.next());
    inputs.push_back(vec4(wo, i % 7 == 0 ? 0.0f : u.next()));
    inputs.push_back(vec4(u.next3(), metallic));
    inputs.push_back(vec4(wi, i % 2 == 0 ? 0.0f : u.next()));
  }
  Image sky(16, 8);
  for (vec3& p : sky.pixels) p = vec3(u.next(), u.next(), u.next()) * (u.next() < 0.1f ? 50.0f : 1.0f);
  EnvironmentMap env = build_environment(sky, 1.5f, 40.0f, "sky");
  std::vector<std::uint8_t> a(5 * 3 * 4), b(4 * 4 * 4);
  for (auto& v : a) v = static_cast<std::uint8_t>(u.next() * 256.0f);
  for (auto& v : b) v = static_cast<std::uint8_t>(u.next() * 256.0f);
  std::vector<float> c(3 * 5 * 4);  // linear floats beyond 1, as an EXR holds them
  for (auto& v : c) v = 4.0f * u.next();
  TexturePack pack = pack_textures({TextureImage{"a", 5, 3, a, true, OT_WRAP_REPEAT, OT_WRAP_CLAMP, {}},
                                    TextureImage{"b", 4, 4, b, false, OT_WRAP_MIRROR, OT_WRAP_REPEAT, {}},
                                    TextureImage{"c", 3, 5, {}, false, OT_WRAP_CLAMP, OT_WRAP_MIRROR, c}});
  std::span<const float> energy = ggx_energy_table();

  GLuint program = test::link_compute(check_shader_source());
  ASSERT_NE(program, 0u);
  gpu::Buffer in("check_in", inputs, info), out("check_out", std::size_t(n) * 7 * sizeof(vec4), nullptr, info);
  std::vector<std::uint8_t> env_bytes(env.bytes());
  std::memcpy(env_bytes.data(), &env.params, sizeof(env.params));
  std::memcpy(env_bytes.data() + sizeof(env.params), env.data.data(), env.data.size() * sizeof(float));
  gpu::Buffer env_buf("environment", env_bytes, info), texels("texels", pack.texels, info),
      textures("textures", pack.textures, info),
      energy_buf("ggx_energy", std::vector<float>(energy.begin(), energy.end()), info);
  in.bind(0);
  out.bind(1);
  env_buf.bind(OT_BINDING_ENVIRONMENT);
  texels.bind(OT_BINDING_TEXELS);
  textures.bind(OT_BINDING_TEXTURES);
  energy_buf.bind_uniform(OT_UBO_GGX_ENERGY);
  glUseProgram(program);
  glDispatchCompute(n / 64, 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<vec4> gpu(std::size_t(n) * 7);
  out.download(gpu.data(), gpu.size() * sizeof(vec4));
  glDeleteProgram(program);

  glsl::MaterialFunctions mf;
  glsl::EnvironmentKernel ek;
  ek.env = env.params;
  ek.env_data = env.data;
  glsl::TextureKernel tk;
  tk.texels = pack.texels;
  tk.textures = pack.textures;
  glsl::SurfaceKernel sk;
  sk.texels = pack.texels;
  sk.textures = pack.textures;
  int differing = 0, compared = 0;
  for (int i = 0; i < n; ++i) {
    vec4 ia = inputs[3 * i], ib = inputs[3 * i + 1], ic = inputs[3 * i + 2];
    glsl::MaterialFunctions::PbrParams m{
        vec3(0.8f, 0.6f, 0.4f), ib.w, ia.w, 1.5f, ic.w, 0.5f, 0.3f, glm::normalize(vec3(0.1f, 0.0f, 1.0f))};
    const vec3 nz(0.0f, 0.0f, 1.0f);
    auto s = mf.pbr_sample(m, nz, vec3(ia), vec3(ib));
    auto e = ek.env_sample(vec2(ib));
    gpu::TextureRef ref{std::uint32_t(i % 3), 0.4f, vec2(0.1f, -0.2f), vec2(1.5f, 0.75f), 0u, 0u};
    gpu::TextureRef none{OT_NO_TEXTURE, 0.0f, vec2(0.0f), vec2(1.0f), 0u, 0u},
        map{1u, 0.0f, vec2(0.0f), vec2(1.0f), 1u, 0u};
    gpu::PbrMaterial pm{vec4(1.0f), ref,  vec3(0.0f), 1.0f, none,          0.7f, 1.5f, 0.0f, 0.0f,
                        map,        0.0f, 0.8f,       0.5f, OT_ALPHA_MASK, map,  none, none, none};
    auto ps = sk.pbr_surface(pm, vec4(ib.x, ib.y, ic.x, ic.y), vec4(1.0f), nz, vec4(vec3(ia), ic.w - 0.5f), ib.z);
    const vec4 cpu[7] = {vec4(s.weight, s.pdf),
                         vec4(s.wi, s.specular ? 1.0f : 0.0f),
                         vec4(mf.pbr_eval(m, nz, vec3(ia), vec3(ic)), mf.pbr_pdf(m, nz, vec3(ia), vec3(ic))),
                         vec4(e.dir, e.pdf),
                         vec4(vec2(ek.env_eval(vec3(ic))), ek.env_pdf(vec3(ic)), e.radiance.z),
                         tk.tex_sample(ref, 3.0f * vec2(ib) - vec2(1.0f), 3.0f * ib.z, vec4(0.0f)),
                         vec4(ps.normal, ps.params.roughness + ps.params.base_color.x + ps.alpha)};
    for (int k = 0; k < 7; ++k) {
      const vec4 g = gpu[7 * i + k];
      ++compared;
      // The densities of near-mirror lobes (pdf > 1000, alpha ~ 1e-3) follow the driver's
      // normalize() to its last bits: their w is compared to 10 %.
      bool sharp = (k == 0 || k == 2) && cpu[k].w > 1000.0f;
      bool w_close = sharp ? std::abs(g.w - cpu[k].w) <= 0.1f * cpu[k].w : close(g.w, cpu[k].w);
      if (!(close(g.x, cpu[k].x) && close(g.y, cpu[k].y) && close(g.z, cpu[k].z) && w_close)) {
        ++differing;
        ADD_FAILURE_AT(__FILE__, __LINE__)
            << "input " << i << " output " << k << ": gpu (" << g.x << ", " << g.y << ", " << g.z << ", " << g.w
            << ") cpu (" << cpu[k].x << ", " << cpu[k].y << ", " << cpu[k].z << ", " << cpu[k].w << ")";
        if (differing > 20) return;
      }
    }
  }
  EXPECT_EQ(differing, 0) << "of " << compared;
}

}  // namespace
}  // namespace ot
