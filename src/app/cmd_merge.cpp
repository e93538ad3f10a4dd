// octrace merge A.ckpt B.ckpt ... --out FILE: combines checkpoints of one scene rendered
// with different seeds or disjoint sample ranges (--first-sample), on one machine or many,
// into the image of all their samples.
#include <fmt/format.h>

#include <cmath>

#include "app/commands.h"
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
};

}  // namespace

std::function<int()> add_merge_command(CLI::App& c) {
  auto f = std::make_shared<MergeFlags>();
  c.add_option("checkpoints", f->inputs, "Checkpoints to combine (from octrace render)")->required();
  c.add_option("--out,-o", f->out, "Output image (.png, .exr, .pfm)")->required();
  c.add_option("--checkpoint", f->checkpoint, "Also write the merged checkpoint here");
  add_tone_flags(c, f->tonemap, f->exposure, "PNG");
  return [f] {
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
