// octrace merge A.ckpt B.ckpt ... --out FILE: combines checkpoints of one scene rendered
// with different seeds or disjoint sample ranges (--first-sample), on one machine or many,
// into the image of all their samples. merge --status DIR reports how far a folder of
// checkpoints has got (cmd_merge_status.cpp).
#include <fmt/format.h>

#include <cmath>

#include "app/commands.h"
#include "app/merge_status.h"
#include "app/options.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "render/checkpoint.h"

namespace ot::app {
namespace {

struct MergeFlags {
  std::vector<std::string> inputs;
  std::string out;
  std::string checkpoint;
  std::string tonemap = "clamp";
  float exposure = 0.0f;
  MergeStatusFlags status;
};

}  // namespace

std::function<int()> add_merge_command(CLI::App& c) {
  auto f = std::make_shared<MergeFlags>();
  c.add_option("checkpoints", f->inputs, "Checkpoints to combine (from octrace render)");
  c.add_option("--out,-o", f->out, "Output image (.png, .exr, .pfm)");
  c.add_option("--checkpoint", f->checkpoint, "Also write the merged checkpoint here");
  add_tone_flags(c, f->tonemap, f->exposure, "PNG");
  add_merge_status_flags(c, f->status);
  return [f] {
    if (!f->status.dir.empty() && (!f->inputs.empty() || !f->out.empty()))
      throw Error("--status", "lists a folder: give it no checkpoints and no --out");
    if (!f->status.dir.empty()) return run_merge_status(f->status);
    if (f->inputs.empty() || f->out.empty()) throw Error("merge", "needs checkpoints and --out (or --status DIR)");
    ToneMap tm = check_tone_flags(f->tonemap, f->exposure);
    if (!is_image_extension(f->out)) throw Error(f->out, "unknown image format (expected .png, .exr or .pfm)");
    std::vector<FileRole> inputs;
    for (const std::string& in : f->inputs) inputs.push_back({"an input checkpoint", in});
    check_outputs({{"--out", f->out}, {"--checkpoint", f->checkpoint}}, inputs);
    std::vector<Checkpoint> parts;
    for (const std::string& in : f->inputs) parts.push_back(read_checkpoint(in));
    Checkpoint merged = merge_checkpoints(parts, f->inputs);
    write_image(f->out, merged.image(), tm, f->exposure);
    if (!f->checkpoint.empty()) write_checkpoint(f->checkpoint, merged);
    std::fprintf(stderr, "%s: %u spp from %zu checkpoints\n", f->out.c_str(), merged.spp, parts.size());
    return 0;
  };
}

}  // namespace ot::app
