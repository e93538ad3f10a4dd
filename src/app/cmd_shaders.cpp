// octrace shaders [--dump DIR]: lists the embedded shader files; with --dump, writes every
// program variant as the driver receives it (includes resolved, defines set), e.g. for
// glslangValidator (tests/validate_shaders.sh does that).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "app/commands.h"
#include "core/error.h"
#include "core/file.h"
#include "gpu/shader_source.h"

namespace ot::app {
namespace {

// Writes the file atomically, checking that every byte went, and lists it.
void write_text(const std::filesystem::path& out, const std::string& text) {
  write_text_atomically(out, text);
  std::printf("%s\n", out.c_str());
}

}  // namespace

std::function<int()> add_shaders_command(CLI::App& c) {
  auto dir = std::make_shared<std::string>();
  c.add_option("--dump", *dir, "Write each program variant, expanded, into this folder");
  return [dir] {
    if (dir->empty()) {
      for (const gpu::EmbeddedShader& s : gpu::embedded_shaders()) std::printf("%s\n", s.name);
      return 0;
    }
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    if (ec || !std::filesystem::is_directory(*dir)) throw Error(*dir, "cannot make this folder");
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
          std::string stem = std::filesystem::path(program).stem().string();
          std::filesystem::path out = std::filesystem::path(*dir) / fmt::format("{}_{}_{}.comp", stem, accel, read);
          write_text(out, gpu::expand_shader(program, defines).text);
        }
      }
    }
    // The path tracer with the independent sampler (the other variants use Sobol's).
    gpu::Defines independent = {
        {"OT_ACCEL_OCTREE", "1"}, {"OT_OCTREE_STACK", "17"}, {"OT_TEXEL_FETCH", "1"}, {"OT_SAMPLER_INDEPENDENT", "1"}};
    write_text(std::filesystem::path(*dir) / "pathtrace_octree_texel_independent.comp",
               gpu::expand_shader("pathtrace.comp", independent).text);
    // The viewer's display pass: one variant per stage.
    for (const char* stage : {"display_resolve.comp", "display.vert", "display.frag"}) {
      std::filesystem::path out = std::filesystem::path(*dir) / stage;
      write_text(out, gpu::expand_shader(stage, {}).text);
    }
    return 0;
  };
}

}  // namespace ot::app
