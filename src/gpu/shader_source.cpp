#include "gpu/shader_source.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/file.h"

namespace ot::gpu {
namespace {

struct Expander {
  ExpandedShader out;
  std::set<std::string> seen;

  void include(std::string_view name, int depth) {
    if (depth > 32) throw Error(std::string(name), "shader includes nest too deep");
    if (!seen.insert(std::string(name)).second) return;
    const int file_index = static_cast<int>(out.files.size());
    out.files.emplace_back(name);
    std::istringstream in{std::string(shader_text(name))};
    std::string line;
    int number = 0;
    out.text += fmt::format("#line 1 {}\n", file_index);
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      static const std::regex include_re(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
      if (std::regex_match(line, m, include_re)) {
        include(m[1].str(), depth + 1);
        out.text += fmt::format("#line {} {}\n", number + 1, file_index);
        continue;
      }
      out.text += line;
      out.text += '\n';
    }
  }
};

}  // namespace

std::string_view shader_text(std::string_view name) {
  if (const char* dir = std::getenv("OCTRACE_SHADER_DIR"); dir && *dir) {
    static std::map<std::string, std::string, std::less<>> cache;
    if (auto it = cache.find(name); it != cache.end()) return it->second;
    std::filesystem::path path = std::filesystem::path(dir) / name;
    std::string text = read_whole_file(path, "cannot read shader file (OCTRACE_SHADER_DIR is set)");
    return cache.emplace(std::string(name), std::move(text)).first->second;
  }
  for (const EmbeddedShader& s : embedded_shaders()) {
    if (name == s.name) return s.text;
  }
  throw Error(std::string(name), "no such shader file is embedded");
}

ExpandedShader expand_shader(std::string_view name, const Defines& defines) {
  std::string_view text = shader_text(name);
  // The #version line must come first; defines follow it.
  auto end = text.find('\n');
  std::string_view version = text.substr(0, end);
  if (version.rfind("#version", 0) != 0) throw Error(std::string(name), "a shader must begin with #version");
  Expander e;
  e.out.text = std::string(version) + "\n";
  for (const auto& [key, value] : defines) e.out.text += fmt::format("#define {} {}\n", key, value);
  e.include(name, 0);
  // Drop the repeated #version line of the top file (now line 1 of file 0).
  auto pos = e.out.text.find("#line 1 0\n#version");
  if (pos != std::string::npos) {
    auto line_end = e.out.text.find('\n', pos + 10);
    e.out.text.replace(pos, line_end - pos + 1, "#line 2 0\n");
  }
  return e.out;
}

std::string map_shader_log(const std::string& log, const ExpandedShader& shader) {
  static const std::regex patterns[] = {
      std::regex(R"((\d+):(\d+)\(\d+\))"),  // Mesa: 0:12(5)
      std::regex(R"((\d+)\((\d+)\))"),      // NVIDIA: 0(12)
      std::regex(R"((\d+):(\d+):)"),        // AMD and glslang: 0:12:
  };
  for (const std::regex& re : patterns) {
    std::smatch m;
    if (!std::regex_search(log, m, re)) continue;
    std::string result;
    auto begin = log.cbegin();
    for (std::sregex_iterator it(log.begin(), log.end(), re), stop; it != stop; ++it) {
      const std::smatch& hit = *it;
      std::size_t file = std::stoul(hit[1].str());
      result.append(begin, hit[0].first);
      if (file < shader.files.size()) {
        result += fmt::format("{}:{}", shader.files[file], hit[2].str());
        if (hit[0].str().back() == ':') result += ':';
      } else {
        result += hit[0].str();
      }
      begin = hit[0].second;
    }
    result.append(begin, log.cend());
    return result;
  }
  return log;
}

}  // namespace ot::gpu
