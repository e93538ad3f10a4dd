// Writes a file so that readers only ever see the old version or the whole new one: the
// writer fills a temporary file next to the target, which is then renamed over it.
#pragma once
#include <filesystem>
#include <functional>

namespace ot {

// `write` receives the temporary path to fill; throws ot::Error naming the target on failure.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

}  // namespace ot
