#include "render/sampler_kind.h"

#include <fmt/format.h>

#include "core/error.h"

namespace ot {

SamplerKind parse_sampler(std::string_view name) {
  for (std::size_t i = 0; i < kSamplerNames.size(); ++i)
    if (name == kSamplerNames[i]) return static_cast<SamplerKind>(i);
  throw Error("--sampler", fmt::format("unknown sampler \"{}\" (expected sobol or independent)", name));
}

}  // namespace ot
