// octrace merge --status DIR: how far a render farm has got, read from the checkpoints in
// one folder (their samples, sample ranges and seeds, image size and depth), and what is
// still missing against the expected number of tasks or samples per pixel: a folder of
// several seeds is a farm of seeds 0..N-1; one of a single seed (with --expect-spp) is a
// farm of sample ranges (--first-sample), N equal shares of the samples.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace ot::app {

struct MergeStatusFlags {
  std::string dir;          // --status: the folder to list ("" = merge as usual)
  std::uint32_t tasks = 0;  // --tasks: expected seeds 0..tasks-1, or shares of the samples (0 = not checked)
  std::uint32_t spp = 0;    // --expect-spp: expected samples per pixel in all (0 = not checked)
};

void add_merge_status_flags(CLI::App& c, MergeStatusFlags& f);
int run_merge_status(const MergeStatusFlags& f);  // prints the report on stdout; exit status 0

}  // namespace ot::app
