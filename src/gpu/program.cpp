#include "gpu/program.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <initializer_list>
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

// Compiles one stage; throws naming the file and line on error.
GLuint compile_stage(GLenum stage, std::string_view file, const ExpandedShader& source) {
  GLuint shader = glCreateShader(stage);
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
  return shader;
}

// Links the compiled stages into a program (deleting the stages); throws naming `file`
// and the line of `source` that the driver's message points to.
GLuint link_program(std::initializer_list<GLuint> stages, std::string_view file, const ExpandedShader& source) {
  GLuint id = glCreateProgram();
  for (GLuint stage : stages) glAttachShader(id, stage);
  glLinkProgram(id);
  for (GLuint stage : stages) glDeleteShader(stage);
  GLint ok = 0;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::string log = map_shader_log(info_log(id, true), source);
    glDeleteProgram(id);
    fail(file, log, "link error");
  }
  return id;
}

}  // namespace

Program::Program(std::string_view file, const Defines& defines) : name_(file) {
  ExpandedShader source = expand_shader(file, defines);
  id_ = link_program({compile_stage(GL_COMPUTE_SHADER, file, source)}, file, source);
}

Program::Program(std::string_view vertex_file, std::string_view fragment_file, const Defines& defines)
    : name_(std::string(vertex_file) + "+" + std::string(fragment_file)) {
  ExpandedShader vertex = expand_shader(vertex_file, defines);
  ExpandedShader fragment = expand_shader(fragment_file, defines);
  GLuint vs = compile_stage(GL_VERTEX_SHADER, vertex_file, vertex);
  GLuint fs = 0;
  try {
    fs = compile_stage(GL_FRAGMENT_SHADER, fragment_file, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  // Link messages rarely carry a line; they are mapped against the fragment stage's files.
  id_ = link_program({vs, fs}, fragment_file, fragment);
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
