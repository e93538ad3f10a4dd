#include "scene/json_reader.h"

#include <iterator>
#include <vector>

namespace ot::json_reader {
namespace {

// Input iterator over the text that counts the newlines the JSON lexer has consumed.
class LineCountingIterator {
public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  LineCountingIterator(const char* p, int* line) : p_(p), line_(line) {}
  reference operator*() const { return *p_; }
  LineCountingIterator& operator++() {
    if (*p_ == '\n') ++*line_;
    ++p_;
    return *this;
  }
  LineCountingIterator operator++(int) {
    LineCountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const LineCountingIterator& other) const { return p_ == other.p_; }

private:
  const char* p_;
  int* line_;
};

// Builds the DOM like nlohmann's own parser, and records "path" -> line for each field
// and array element (paths look like objects[2].material).
class LineTrackingBuilder : public nlohmann::json_sax<json> {
public:
  explicit LineTrackingBuilder(const int* line) : line_(line) {}

  json root;
  std::map<std::string, int> lines;
  std::string error;
  int error_line = 0;

  bool null() override { return place(nullptr); }
  bool boolean(bool v) override { return place(v); }
  bool number_integer(number_integer_t v) override { return place(v); }
  bool number_unsigned(number_unsigned_t v) override { return place(v); }
  bool number_float(number_float_t v, const string_t&) override { return place(v); }
  bool string(string_t& v) override { return place(v); }
  bool binary(binary_t&) override { return fail("binary values are not JSON"); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    if (stack_.back()->contains(k)) return fail(fmt::format("{}: field given twice", join(k)));
    key_ = k;
    lines[join(k)] = *line_;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    if (auto colon = what.find(": "); what.find("parse error") != std::string::npos && colon != std::string::npos) {
      what = what.substr(colon + 2);
    }
    return fail("invalid JSON: " + what);
  }

private:
  std::string join(const std::string& k) const {
    return paths_.empty() || paths_.back().empty() ? k : paths_.back() + "." + k;
  }

  // Places a value in the current container; returns the path it got.
  std::string put(json value, json** slot) {
    if (stack_.empty()) {
      root = std::move(value);
      *slot = &root;
      return "";
    }
    json& parent = *stack_.back();
    if (parent.is_object()) {
      *slot = &(parent[key_] = std::move(value));
      return join(key_);
    }
    std::string path = fmt::format("{}[{}]", paths_.back(), parent.size());
    lines[path] = *line_;
    parent.push_back(std::move(value));
    *slot = &parent.back();
    return path;
  }
  bool place(json value) {
    json* slot = nullptr;
    put(std::move(value), &slot);
    return true;
  }
  bool open(json value) {
    // A scene is a few levels deep; a file of nested brackets would otherwise cost memory
    // quadratic in its depth (every level's path holds its parents').
    if (stack_.size() >= kMaxDepth) return fail(fmt::format("nested more than {} levels deep", kMaxDepth));
    json* slot = nullptr;
    std::string path = put(std::move(value), &slot);
    stack_.push_back(slot);
    paths_.push_back(path);
    return true;
  }
  bool close() {
    stack_.pop_back();
    paths_.pop_back();
    return true;
  }
  bool fail(const std::string& message) {
    error = message;
    error_line = *line_;
    return false;
  }

  static constexpr std::size_t kMaxDepth = 64;
  const int* line_;
  std::vector<json*> stack_;
  std::vector<std::string> paths_;
  std::string key_;
};

}  // namespace

Document parse_document(const std::string& text, const std::string& file) {
  int line = 1;
  LineTrackingBuilder builder(&line);
  const char* begin = text.data();
  json::sax_parse(LineCountingIterator(begin, &line), LineCountingIterator(begin + text.size(), &line), &builder,
                  json::input_format_t::json, true, true);
  if (!builder.error.empty()) throw Error(file, builder.error_line, builder.error);
  return {std::move(builder.root), std::move(builder.lines)};
}

}  // namespace ot::json_reader
