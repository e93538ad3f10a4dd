// Whole files in and out (file.h).
#include "core/file.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ot {

std::string read_whole_file(const std::filesystem::path& file, std::string_view cannot_open, ReadLimit limit) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), std::string(cannot_open));
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > limit.bytes) throw Error(file.string(), fmt::format("is {} MiB; {}", size >> 20, limit.too_big));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text_atomically(const std::filesystem::path& file, std::string_view text, std::string_view cannot_write) {
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(file.string(), std::string(cannot_write));
  });
}

}  // namespace ot
