// Shader sources, embedded into the binary at build time (cmake/embed_shaders.cmake), and
// the small preprocessor that resolves their #include "file" lines (each file once) and
// injects #defines, keeping #line markers so that compiler messages can name the file and line.
#pragma once
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ot::gpu {

struct EmbeddedShader {
  const char* name;
  const char* text;
};

const std::vector<EmbeddedShader>& embedded_shaders();
// Throws ot::Error if there is no such file.
std::string_view shader_text(std::string_view name);

using Defines = std::vector<std::pair<std::string, std::string>>;

struct ExpandedShader {
  std::string text;                // one source, ready for glShaderSource
  std::vector<std::string> files;  // source-string number N in #line markers -> files[N]
};

ExpandedShader expand_shader(std::string_view name, const Defines& defines);

// Rewrites a driver's info log so that "0:12(5)" (Mesa), "0(12)" (NVIDIA) or
// "ERROR: 0:12:" (AMD) read "intersect.glsl:12".
std::string map_shader_log(const std::string& log, const ExpandedShader& shader);

}  // namespace ot::gpu
