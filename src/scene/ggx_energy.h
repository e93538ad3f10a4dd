// The GGX energy table pbr.glsl's multiple-scattering compensation (Kulla and Conty 2017)
// reads: the directional albedo E(mu, alpha) of a white single-scattering GGX reflector and
// its cosine-weighted average E_avg(alpha), then the same of the weight (1 - wo.h)^5
// (E5: with E, the albedo f0 E + (1 - f0) E5 of a Schlick dielectric's specular lobe, by
// which pbr.glsl weights the diffuse base), laid out as layout.h's OT_GGX_ENERGY_N says.
// Built on the CPU once (about 8 million evaluations of microfacet.glsl's own functions:
// visible-normal samples on 32 x 128 strata per entry, weight G2 / G1).
#pragma once
#include <span>

namespace ot {

// The table, built on first use and kept (thread-safe).
std::span<const float> ggx_energy_table();

}  // namespace ot
