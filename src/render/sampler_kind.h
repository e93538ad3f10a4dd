// Which sampler the path tracer draws its numbers from (shaders/sampler.glsl): Owen-scrambled
// Sobol (the default) or the independent PCG stream. Chosen when the kernel is compiled.
#pragma once
#include <array>
#include <cstdint>
#include <string_view>

namespace ot {

enum class SamplerKind : std::uint32_t { Sobol = 0, Independent = 1 };

// The names, in the order of the enum's values (flags, checkpoints, statistics).
inline constexpr std::array<std::string_view, 2> kSamplerNames = {"sobol", "independent"};

inline std::string_view sampler_name(SamplerKind kind) { return kSamplerNames.at(static_cast<std::size_t>(kind)); }
SamplerKind parse_sampler(std::string_view name);  // throws ot::Error naming --sampler

}  // namespace ot
