// Writes a file so that readers only ever see the old version or the whole new one: the
// writer fills a temporary file next to the target, which is then renamed over it.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ot {

// `write` receives the temporary path to fill; throws ot::Error naming the target on failure.
// A target that is a symbolic link is written where the link points; one that exists and
// is no regular file (a folder, a device, a pipe) is refused.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// A file a command reads or writes, with what it is for messages ("--out", "the scene file").
struct FileRole {
  std::string role;
  std::filesystem::path path;
};

// Refuses, before any work, an output that cannot be written: its folder does not exist or
// takes no new file (probed with the temporary name write_atomically uses), it exists and
// is no regular file (a folder, a device, a pipe), or it is the same file as another
// output or as an input. Empty paths are skipped. Throws ot::Error naming the output.
void check_outputs(const std::vector<FileRole>& outputs, const std::vector<FileRole>& inputs);

}  // namespace ot
