// octrace shaders [--dump DIR] [--compile]: lists the embedded shader files; with --dump,
// writes every program variant as the driver receives it (includes resolved, defines set),
// e.g. for glslangValidator (tests/validate_shaders.sh does that); with --compile, has the
// OpenGL driver compile and link every variant and says which driver did.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <string_view>

#include "app/commands.h"
#include "core/error.h"
#include "core/file.h"
#include "gpu/context.h"
#include "gpu/program.h"
#include "gpu/shader_source.h"

namespace ot::app {
namespace {

// Writes the file atomically, checking that every byte went, and lists it.
void write_text(const std::filesystem::path& out, const std::string& text) {
  write_text_atomically(out, text);
  std::printf("%s\n", out.c_str());
}

// Every program variant octrace builds: each(NAME, SHADER FILE, DEFINES).
template <typename Each>
void for_each_variant(Each each) {
  const std::pair<const char*, gpu::Defines> accels[] = {
      {"none", {{"OT_ACCEL_NONE", "1"}}},
      {"octree", {{"OT_ACCEL_OCTREE", "1"}, {"OT_OCTREE_STACK", "17"}}},
      {"bvh", {{"OT_ACCEL_BVH", "1"}}},
  };
  // Each with storage-buffer reads, with texel fetches, and specialised: texel fetches for a
  // scene without spheres, the octree's root list as constants (the variants SceneBuffers
  // picks from).
  const std::pair<const char*, gpu::Defines> reads[] = {
      {"storage", {}},
      {"texel", {{"OT_TEXEL_FETCH", "1"}}},
      {"texel_nospheres", {{"OT_TEXEL_FETCH", "1"}, {"OT_NO_SPHERES", "1"}, {"OT_ROOT_LIST", "0u, 2u, 5u"}}},
  };
  for (const char* program : {"pathtrace.comp", "raycast.comp", "aov.comp"}) {
    for (const auto& [accel, accel_defines] : accels) {
      for (const auto& [read, read_defines] : reads) {
        gpu::Defines defines = accel_defines;
        defines.insert(defines.end(), read_defines.begin(), read_defines.end());
        const std::string stem = std::filesystem::path(program).stem().string();
        each(fmt::format("{}_{}_{}.comp", stem, accel, read), program, defines);
      }
    }
  }
  // The path tracer with the independent sampler (the other variants use Sobol's).
  each("pathtrace_octree_texel_independent.comp", "pathtrace.comp",
       {{"OT_ACCEL_OCTREE", "1"}, {"OT_OCTREE_STACK", "17"}, {"OT_TEXEL_FETCH", "1"}, {"OT_SAMPLER_INDEPENDENT", "1"}});
  // The path tracer with the material variants, on each accelerator: PBR materials,
  // their cut-outs, the environment light, and all three together with storage reads.
  const std::pair<const char*, gpu::Defines> materials[] = {
      {"pbr", {{"OT_PBR", "1"}, {"OT_TEXEL_FETCH", "1"}}},
      {"env", {{"OT_ENVIRONMENT", "1"}, {"OT_TEXEL_FETCH", "1"}}},
      {"pbr_alpha_env", {{"OT_PBR", "1"}, {"OT_ALPHA", "1"}, {"OT_ENVIRONMENT", "1"}}},
  };
  for (const auto& [accel, accel_defines] : accels) {
    for (const auto& [material, material_defines] : materials) {
      gpu::Defines defines = accel_defines;
      defines.insert(defines.end(), material_defines.begin(), material_defines.end());
      each(fmt::format("pathtrace_{}_{}.comp", accel, material), "pathtrace.comp", defines);
      if (std::string_view(material) == "pbr") each(fmt::format("aov_{}_pbr.comp", accel), "aov.comp", defines);
    }
  }
  // Adaptive sampling's pass and the viewer's display pass: one variant per stage.
  for (const char* stage : {"adaptive.comp", "display_resolve.comp", "display.vert", "display.frag"})
    each(stage, stage, {});
}

// The driver compiles and links every variant (the display pass's two stages together).
void compile_variants() {
  gpu::HeadlessContext context;
  int count = 0;
  for_each_variant([&](const std::string& name, const char* file, const gpu::Defines& defines) {
    if (name == "display.vert" || name == "display.frag") return;
    gpu::Program program(file, defines);
    std::printf("%s: compiled and linked\n", name.c_str());
    ++count;
  });
  gpu::Program display("display.vert", "display.frag", {});
  std::printf("display.vert + display.frag: compiled and linked\n");
  std::printf("%d programs built by %s (%s, OpenGL %s) on %s\n", count + 1, context.info().renderer.c_str(),
              context.info().vendor.c_str(), context.info().version.c_str(), context.description().c_str());
}

}  // namespace

std::function<int()> add_shaders_command(CLI::App& c) {
  auto dir = std::make_shared<std::string>();
  auto compile = std::make_shared<bool>(false);
  c.add_option("--dump", *dir, "Write each program variant, expanded, into this folder");
  c.add_flag("--compile", *compile, "Have the OpenGL driver compile and link every program variant");
  return [dir, compile] {
    if (*compile) {
      compile_variants();
      return 0;
    }
    if (dir->empty()) {
      for (const gpu::EmbeddedShader& s : gpu::embedded_shaders()) std::printf("%s\n", s.name);
      return 0;
    }
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    if (ec || !std::filesystem::is_directory(*dir)) throw Error(*dir, "cannot make this folder");
    for_each_variant([&](const std::string& name, const char* file, const gpu::Defines& defines) {
      write_text(std::filesystem::path(*dir) / name, gpu::expand_shader(file, defines).text);
    });
    return 0;
  };
}

}  // namespace ot::app
