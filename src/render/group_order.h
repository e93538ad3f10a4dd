// The order in which a dispatch's work groups cover their tile. Some drivers hand each CPU
// thread a contiguous run of work group ids (Mesa's llvmpipe gives each of its T threads
// 1/T of them, in id order), so with ids in image order one thread traces the top of a
// tile and another its bottom, and the faster one waits. pathtrace.comp therefore puts
// id i at row (i * stride) mod count, a rank-1 lattice: every run of ids spreads over the
// whole tile. Drivers that schedule work groups dynamically (GPUs) lose nothing by it.
#pragma once
#include <cstdint>

namespace ot {

// The stride for `count` rows (or chunks): coprime with count, so the order is a
// permutation, and near count / golden ratio, so runs of ids spread evenly. 1 below 3,
// and from 65536 on (the shader's 32-bit product i * stride must not overflow).
std::uint32_t group_stride(std::uint32_t count);

}  // namespace ot
