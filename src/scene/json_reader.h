// The scene file's JSON layer: a parse through nlohmann's SAX interface that remembers
// the line of every field and array element (paths like objects[2].material), and Reader,
// typed and range-checked access to the document whose failures name the file, the line
// and the field. scene_json.cpp holds the schema on top of it.
#pragma once
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/math.h"

namespace ot::json_reader {

// ordered_json keeps the file's order of materials and fields.
using json = nlohmann::ordered_json;

// The document and the line of every path in it; throws ot::Error naming `file` and the
// line on malformed JSON (comments are allowed).
struct Document {
  json root;
  std::map<std::string, int> lines;
};
Document parse_document(const std::string& text, const std::string& file);

// Typed, range-checked access to the parsed document; failures name file, line and field.
class Reader {
public:
  Reader(std::string file, std::map<std::string, int> lines) : file_(std::move(file)), lines_(std::move(lines)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw Error(file_, line_of(path), path.empty() ? message : path + ": " + message);
  }

  void only(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!obj.is_object()) fail(path, fmt::format("expected an object, got {}", describe(obj)));
    for (const auto& [key, value] : obj.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) fail(sub(path, key), fmt::format("unknown field (expected one of: {})", fmt::join(allowed, ", ")));
    }
  }

  const json* find(const json& obj, const char* key) const {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  const json& require(const json& obj, const std::string& path, const char* key) const {
    const json* j = find(obj, key);
    if (!j) fail(path, fmt::format("missing field \"{}\"", key));
    return *j;
  }

  double number(const json& j, const std::string& path, double lo, double hi) const {
    if (!j.is_number()) fail(path, fmt::format("expected a number, got {}", describe(j)));
    double v = j.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) fail(path, fmt::format("{} is out of range [{}, {}]", j.dump(), lo, hi));
    return v;
  }
  float real(const json& j, const std::string& path, double lo = -1e30, double hi = 1e30) const {
    return static_cast<float>(number(j, path, lo, hi));
  }
  long long integer(const json& j, const std::string& path, long long lo, long long hi) const {
    if (!j.is_number_integer()) fail(path, fmt::format("expected an integer, got {}", describe(j)));
    bool out = j.is_number_unsigned() ? j.get<unsigned long long>() > static_cast<unsigned long long>(hi) ||
                                            static_cast<long long>(j.get<unsigned long long>()) < lo
                                      : j.get<long long>() < lo || j.get<long long>() > hi;
    if (out) {
      fail(path, fmt::format("{} is out of range [{}, {}]", j.dump(), lo, hi));
    }
    return j.get<long long>();
  }
  vec3 vector(const json& j, const std::string& path, double lo = -1e30, double hi = 1e30) const {
    if (!j.is_array() || j.size() != 3) fail(path, fmt::format("expected an array of 3 numbers, got {}", describe(j)));
    return {real(j[0], path + "[0]", lo, hi), real(j[1], path + "[1]", lo, hi), real(j[2], path + "[2]", lo, hi)};
  }
  const std::string& text(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, fmt::format("expected a string, got {}", describe(j)));
    return j.get_ref<const std::string&>();
  }

  static std::string sub(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  static std::string describe(const json& j) {
    std::string dumped = j.dump();
    if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
    return fmt::format("{} {}", j.type_name(), dumped);
  }

private:
  int line_of(std::string path) const {
    while (true) {
      if (auto it = lines_.find(path); it != lines_.end()) return it->second;
      auto cut = path.find_last_of(".[");
      if (cut == std::string::npos) return 0;
      path.resize(cut);
    }
  }

  std::string file_;
  std::map<std::string, int> lines_;
};

}  // namespace ot::json_reader
