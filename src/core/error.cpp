#include "core/error.h"

#include <cstdio>

namespace ot {

std::string Error::join(const std::string& file, int line, const std::string& message) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(message);
  return out;
}

void warn(const std::string& message) { std::fprintf(stderr, "octrace: warning: %s\n", message.c_str()); }

}  // namespace ot
