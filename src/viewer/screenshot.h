// `P` in the viewer: the converged image (never the panel) as a PNG in the current folder,
// named after the local time, e.g. octrace-20240501-134507.png (-2, -3, ... when a file of
// that name exists already).
#pragma once
#include <ctime>
#include <filesystem>
#include <functional>

#include "image/image.h"

namespace ot::viewer {

std::filesystem::path screenshot_name(const std::filesystem::path& folder, const std::tm& local_time,
                                      const std::function<bool(const std::filesystem::path&)>& exists);

// Writes `image` tone mapped as shown; returns the file written. Throws ot::Error.
std::filesystem::path save_screenshot(const Image& image, ToneMap curve, float exposure_ev);

}  // namespace ot::viewer
