// A compute program built from an embedded shader file, or a vertex + fragment program
// from two (the viewer's display pass); see shader_source.h. Setting
// OCTRACE_SHADER_DIR reads the shader files from that folder instead, so shaders can be
// edited without rebuilding. Compile and link errors name the shader file and line.
#pragma once
#include <epoxy/gl.h>

#include <string>
#include <string_view>

#include "gpu/shader_source.h"

namespace ot::gpu {

class Program {
public:
  Program() = default;
  Program(std::string_view file, const Defines& defines);
  Program(std::string_view vertex_file, std::string_view fragment_file, const Defines& defines);
  ~Program();
  Program(Program&& other) noexcept;
  Program& operator=(Program&& other) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  void use() const { glUseProgram(id_); }
  GLuint id() const { return id_; }
  GLint uniform(const char* name) const;
  const std::string& name() const { return name_; }

private:
  GLuint id_ = 0;
  std::string name_;
};

}  // namespace ot::gpu
