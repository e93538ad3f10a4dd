#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace ot {

namespace {

std::filesystem::path folder_of(const std::filesystem::path& file) {
  return file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
}

// Next to the target, short whatever the target's name (a name near NAME_MAX stays writable).
std::filesystem::path temporary_for(const std::filesystem::path& target) {
  static std::atomic<unsigned> serial{0};
  return folder_of(target) / fmt::format(".octrace-{}-{}.tmp", ::getpid(), serial++);
}

}  // namespace

void write_atomically(const std::filesystem::path& requested,
                      const std::function<void(const std::filesystem::path&)>& write) {
  std::error_code ec;
  std::filesystem::path target = requested;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(requested, ec))) {
    // Also a link whose file does not exist yet: its file is made where it points.
    const std::filesystem::path link = std::filesystem::read_symlink(requested, ec);
    if (!ec) target = std::filesystem::weakly_canonical(folder_of(requested) / link, ec);
    if (ec) throw Error(requested.string(), "is a symbolic link that cannot be followed");
  }
  const std::filesystem::path tmp = temporary_for(target);
  auto dir = folder_of(target);
  if (!std::filesystem::is_directory(dir, ec)) throw Error(target.string(), "its folder does not exist");
  // Renaming over a folder fails, over a device or a pipe it would replace it.
  const std::filesystem::file_status status = std::filesystem::status(target, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw Error(requested.string(), "is not a regular file (a folder, a device or a pipe): give a file");
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  if (!std::filesystem::exists(tmp, ec)) throw Error(target.string(), "cannot write file");
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    const std::string reason = ec.message();  // before remove() reuses ec
    std::filesystem::remove(tmp, ec);
    throw Error(target.string(), "cannot replace file: " + reason);
  }
}

void check_outputs(const std::vector<FileRole>& outputs, const std::vector<FileRole>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, fs::path>> taken;  // what each canonical path is already
  const auto canonical = [](const fs::path& p) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(p, ec);
    return ec ? p : c;
  };
  for (const FileRole& in : inputs) {
    if (!in.path.empty()) taken.push_back({in.role, canonical(in.path)});
  }
  for (const FileRole& out : outputs) {
    const fs::path& p = out.path;
    if (p.empty()) continue;
    std::error_code ec;
    if (!fs::is_directory(folder_of(p), ec)) throw Error(p.string(), "its folder does not exist");
    const fs::file_status status = fs::status(p, ec);
    if (fs::is_directory(status)) throw Error(p.string(), "is a folder, not a file");
    if (fs::exists(status) && !fs::is_regular_file(status))
      throw Error(p.string(), fmt::format("({}) is not a regular file (a device or a pipe): give a file", out.role));
    const fs::path here = canonical(p);
    for (const auto& [role, other] : taken) {
      if (here == other) throw Error(p.string(), fmt::format("({}) is also {}", out.role, role));
    }
    taken.push_back({fmt::format("the {} file", out.role), here});
    const fs::path probe = temporary_for(here);
    if (!std::ofstream(probe))
      throw Error(p.string(), fmt::format("cannot create files in {}", folder_of(here).string()));
    fs::remove(probe, ec);
  }
}

}  // namespace ot
