// Error: the one exception octrace throws for bad input. It names the file (and line,
// where known); the CLI prints it as "octrace: error: FILE[:LINE]: message", always one line.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

namespace ot {

// `s` with its control characters written as escapes (\n, \r, \t, \xHH): a name taken
// from a file (a JSON key, a material, a path) cannot break a message into lines.
std::string one_line(std::string_view s);

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(one_line(message)) {}
  Error(const std::string& file, const std::string& message) : std::runtime_error(join(file, 0, message)) {}
  Error(const std::string& file, int line, const std::string& message)
      : std::runtime_error(join(file, line, message)) {}

private:
  static std::string join(const std::string& file, int line, const std::string& message);
};

// Non-fatal problems (skipped triangles, dropped samples) go to stderr as one line each.
void warn(const std::string& message);

}  // namespace ot
