// octrace merge --status DIR: how far a render farm has got, read from the checkpoints in
// one folder (their samples, seeds, image size and depth), and what is still missing
// against the expected number of tasks (seeds 0..N-1) or samples per pixel.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace ot::app {

struct MergeStatusFlags {
  std::string dir;          // --status: the folder to list ("" = merge as usual)
  std::uint32_t tasks = 0;  // --tasks: expected seeds 0..tasks-1 (0 = not checked)
  std::uint32_t spp = 0;    // --expect-spp: expected samples per pixel in all (0 = not checked)
};

void add_merge_status_flags(CLI::App& c, MergeStatusFlags& f);
int run_merge_status(const MergeStatusFlags& f);  // prints the report on stdout; exit status 0

}  // namespace ot::app
