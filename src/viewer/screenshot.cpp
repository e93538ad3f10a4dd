#include "viewer/screenshot.h"

#include <fmt/format.h>

#include <chrono>

namespace ot::viewer {

std::filesystem::path screenshot_name(const std::filesystem::path& folder, const std::tm& t,
                                      const std::function<bool(const std::filesystem::path&)>& exists) {
  const std::string stem = fmt::format("octrace-{:04}{:02}{:02}-{:02}{:02}{:02}", t.tm_year + 1900, t.tm_mon + 1,
                                       t.tm_mday, t.tm_hour, t.tm_min, t.tm_sec);
  std::filesystem::path p = folder / (stem + ".png");
  for (int n = 2; exists(p); ++n) p = folder / fmt::format("{}-{}.png", stem, n);
  return p;
}

std::filesystem::path save_screenshot(const Image& image, ToneMap curve, float exposure_ev) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm local{};
  localtime_r(&now, &local);
  std::filesystem::path p = screenshot_name(".", local, [](const std::filesystem::path& f) {
    std::error_code ec;
    return std::filesystem::exists(f, ec);
  });
  write_image(p, image, curve, exposure_ev);
  return p.lexically_normal();
}

}  // namespace ot::viewer
