// One libFuzzer binary per target: OCTRACE_FUZZ_TARGET names the ot::fuzz::Target this
// binary is built for (fuzz/CMakeLists.txt). The input goes through run_input; a broken
// promise aborts, so that libFuzzer keeps the input as a crash.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "core/error.h"
#include "fuzz_targets.h"
#include "scene/mesh.h"

namespace {

constexpr ot::fuzz::Target kTarget = ot::fuzz::Target::OCTRACE_FUZZ_TARGET;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // load_mesh forks the importer's child: its crash must be the child's, not the fuzzer's.
  ot::fuzz::plain_crash_handling_in_children();
  ot::fuzz::workspace();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ot::fuzz::Loader loader =
      kTarget == ot::fuzz::Target::LoadMesh ? ot::fuzz::Loader::Guarded : ot::fuzz::Loader::InProcess;
  ot::fuzz::Outcome out = ot::fuzz::run_input(kTarget, {reinterpret_cast<const char*>(data), size}, loader);
  if (!out.violation.empty()) {
    std::fprintf(stderr, "octrace fuzz %s: %s\n", std::string(ot::fuzz::target_name(kTarget)).c_str(),
                 out.violation.c_str());
    std::abort();
  }
  return 0;
}

#ifdef OCTRACE_FUZZ_GZIP_MUTATOR
// ply_gzip: mutating gzip bytes almost always breaks the CRC, and the PLY reader behind it
// would never be reached. So most mutations inflate the input, mutate the PLY inside and
// compress it again; one in eight mutates the compressed bytes (the inflater's error paths).
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  std::minstd_rand rng(seed);
  if (rng() % 8 == 0) return LLVMFuzzerMutate(data, size, max_size);
  std::string raw;
  try {
    raw = ot::inflate_gzip(std::string(reinterpret_cast<const char*>(data), size), "input");
  } catch (const ot::Error&) {
    return LLVMFuzzerMutate(data, size, max_size);
  }
  const std::size_t room = std::max<std::size_t>(2 * raw.size(), 4096);
  if (raw.size() > (1u << 20)) return LLVMFuzzerMutate(data, size, max_size);
  std::string buffer = raw;
  buffer.resize(room);
  const std::size_t n = LLVMFuzzerMutate(reinterpret_cast<std::uint8_t*>(buffer.data()), raw.size(), room);
  z_stream zs{};
  if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) return size;
  std::string packed(deflateBound(&zs, static_cast<uLong>(n)), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(buffer.data());
  zs.avail_in = static_cast<uInt>(n);
  zs.next_out = reinterpret_cast<Bytef*>(packed.data());
  zs.avail_out = static_cast<uInt>(packed.size());
  const bool done = deflate(&zs, Z_FINISH) == Z_STREAM_END;
  const std::size_t packed_size = zs.total_out;
  deflateEnd(&zs);
  if (!done || packed_size > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, packed.data(), packed_size);
  return packed_size;
}
#endif
