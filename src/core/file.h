// Whole files in and out: reading one into a string with a size limit, writing text so
// that readers see the old file or the whole new one (write_atomically).
#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

namespace ot {

struct ReadLimit {
  std::uintmax_t bytes = std::numeric_limits<std::uintmax_t>::max();
  // What follows "is N MiB; " in the error when a file is larger, e.g. "a scene file is
  // at most 64 MiB".
  std::string_view too_big;
};

// The whole of `file`. Throws ot::Error(file, cannot_open) when it cannot be opened and
// Error(file, "is N MiB; <limit.too_big>") when it holds more than limit.bytes.
std::string read_whole_file(const std::filesystem::path& file, std::string_view cannot_open, ReadLimit limit = {});

// Writes `text` to `file` through write_atomically; throws ot::Error(file, cannot_write)
// when the text does not all reach the disk.
void write_text_atomically(const std::filesystem::path& file, std::string_view text,
                           std::string_view cannot_write = "cannot write");

}  // namespace ot
