#include "gpu/program.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace ot::gpu {
namespace {

// The first line of a log that looks like an error, else the first line.
std::string first_error_line(const std::string& log) {
  std::istringstream in(log);
  std::string line, first;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (first.empty()) first = line;
    if (line.find("error") != std::string::npos || line.find("ERROR") != std::string::npos) return line;
  }
  return first.empty() ? "no message from the driver" : first;
}

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  is_program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  is_program ? glGetProgramInfoLog(object, length, nullptr, log.data())
             : glGetShaderInfoLog(object, length, nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  return log;
}

[[noreturn]] void fail(std::string_view file, const std::string& mapped_log, const char* what) {
  if (std::getenv("OCTRACE_SHADER_LOG")) std::fprintf(stderr, "%s\n", mapped_log.c_str());
  std::string line = first_error_line(mapped_log);
  // Mapped lines begin with "file.glsl:LINE:"; say which program it was part of.
  throw Error(fmt::format("{} (shader {} of {})", line, what, file));
}

}  // namespace

Program::Program(std::string_view file, const Defines& defines) : name_(file) {
  ExpandedShader source = expand_shader(file, defines);
  GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  const char* text = source.text.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::string log = map_shader_log(info_log(shader, false), source);
    glDeleteShader(shader);
    fail(file, log, "compile error");
  }
  id_ = glCreateProgram();
  glAttachShader(id_, shader);
  glLinkProgram(id_);
  glDeleteShader(shader);
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::string log = map_shader_log(info_log(id_, true), source);
    glDeleteProgram(id_);
    id_ = 0;
    fail(file, log, "link error");
  }
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

Program::Program(Program&& other) noexcept : id_(other.id_), name_(std::move(other.name_)) { other.id_ = 0; }

Program& Program::operator=(Program&& other) noexcept {
  std::swap(id_, other.id_);
  std::swap(name_, other.name_);
  return *this;
}

GLint Program::uniform(const char* name) const { return glGetUniformLocation(id_, name); }

}  // namespace ot::gpu
