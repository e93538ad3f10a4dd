// The environment light's data for the GPU: an equirectangular radiance map (any image
// read_image reads: .hdr, .exr, .pfm, .png) packed with its sampling distributions by
// luminance x sin(theta), in the layout environment.glsl reads (layout.h's
// EnvironmentParams, then env_data). Parameters: intensity (a scale on the radiance, >= 0)
// and rotate_deg (about +y, counter-clockwise seen from above). The direction convention is
// environment.glsl's.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "image/image.h"
#include "shaders/layout.h"

namespace ot {

struct EnvironmentMap {
  gpu::EnvironmentParams params{};
  std::vector<float> data;  // env_data[]: radiance rgb, marginal CDF, conditional CDFs

  std::size_t bytes() const { return sizeof(params) + data.size() * sizeof(float); }
};

// The largest buffer an environment may take unless the caller knows the driver's limit.
inline constexpr std::size_t kDefaultEnvironmentBytes = std::size_t{1} << 30;

// Throws ot::Error naming `name` for an empty image, a non-finite texel, or data beyond
// max_bytes; intensity must be finite and >= 0. Negative texels are taken as 0.
EnvironmentMap build_environment(const Image& image, float intensity, float rotate_deg, const std::string& name,
                                 std::size_t max_bytes = kDefaultEnvironmentBytes);
// Sets a built map's intensity and rotation (its distributions do not depend on them).
void set_environment_light(gpu::EnvironmentParams& params, float intensity, float rotate_deg);
// read_image, then build_environment; every error names the file.
EnvironmentMap load_environment(const std::filesystem::path& file, float intensity = 1.0f, float rotate_deg = 0.0f,
                                std::size_t max_bytes = kDefaultEnvironmentBytes);

}  // namespace ot
