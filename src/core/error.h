// Error: the one exception octrace throws for bad input. It names the file (and line,
// where known); the CLI prints it as "octrace: error: FILE[:LINE]: message".
#pragma once
#include <stdexcept>
#include <string>

namespace ot {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const std::string& file, const std::string& message) : std::runtime_error(join(file, 0, message)) {}
  Error(const std::string& file, int line, const std::string& message)
      : std::runtime_error(join(file, line, message)) {}

private:
  static std::string join(const std::string& file, int line, const std::string& message);
};

// Non-fatal problems (skipped triangles, dropped samples) go to stderr as one line each.
void warn(const std::string& message);

}  // namespace ot
