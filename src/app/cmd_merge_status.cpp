// octrace merge --status DIR: lists the checkpoints of a folder (samples, seeds, size,
// depth, rendering time; damaged or unreadable ones with the reason), flags those that
// merge would refuse beside the first (another scene, size or depth; a repeated seed),
// and says what is missing: the seeds 0..N-1 of --tasks N no checkpoint holds, and the
// samples per pixel still to render for --expect-spp. Samples are counted once per seed,
// so a merged checkpoint beside its parts does not count them twice.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "app/merge_status.h"
#include "core/error.h"
#include "render/checkpoint.h"

namespace ot::app {
namespace {

namespace fs = std::filesystem;

struct Entry {
  std::string name;
  Checkpoint ckpt;
  std::string problem;  // why it cannot be read ("" = read)
};

// "0-3,7,9-10": sorted seeds as ranges.
std::string seed_ranges(const std::set<std::uint32_t>& seeds) {
  std::string out;
  for (auto it = seeds.begin(); it != seeds.end();) {
    const std::uint32_t first = *it;
    std::uint32_t last = first;
    while (++it != seeds.end() && *it == last + 1) ++last;
    out += (out.empty() ? "" : ",") + (first == last ? fmt::format("{}", first) : fmt::format("{}-{}", first, last));
  }
  return out.empty() ? "none" : out;
}

std::vector<Entry> read_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir.string(), "is not a folder");
  std::vector<Entry> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() != ".ckpt") continue;
    Entry entry{e.path().filename().string(), {}, {}};
    try {
      entry.ckpt = read_checkpoint(e.path());
    } catch (const Error& err) {
      entry.problem = err.what();
    }
    entries.push_back(std::move(entry));
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
  return entries;
}

// Why merge would refuse `c` beside `first` ("" = it would not).
std::string mismatch(const Checkpoint& c, const Entry& first) {
  const Checkpoint& f = first.ckpt;
  if (c.width != f.width || c.height != f.height)
    return fmt::format("is {}x{}, {} is {}x{}", c.width, c.height, first.name, f.width, f.height);
  if (c.scene_hash != f.scene_hash) return fmt::format("another scene than {}", first.name);
  if (c.max_depth != f.max_depth) return fmt::format("max_depth {}, {} has {}", c.max_depth, first.name, f.max_depth);
  return {};
}

struct Totals {
  std::set<std::uint32_t> seeds;
  std::uint64_t spp = 0;  // counted once per seed
  std::size_t readable = 0;
};

// Merged checkpoints (several seeds) first, so that their parts beside them count once.
Totals count_samples(const std::vector<Entry>& entries) {
  std::vector<const Entry*> order;
  for (const Entry& e : entries)
    if (e.problem.empty()) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(),
                   [](const Entry* a, const Entry* b) { return a->ckpt.seeds.size() > b->ckpt.seeds.size(); });
  Totals t;
  t.readable = order.size();
  for (const Entry* e : order) {
    const bool counted =
        std::any_of(e->ckpt.seeds.begin(), e->ckpt.seeds.end(), [&](std::uint32_t s) { return t.seeds.count(s) != 0; });
    if (!counted) t.spp += e->ckpt.spp;
    t.seeds.insert(e->ckpt.seeds.begin(), e->ckpt.seeds.end());
  }
  return t;
}

void print_entries(const std::vector<Entry>& entries) {
  const Entry* first = nullptr;
  std::map<std::uint32_t, std::string> seen;  // seed -> the first single-render checkpoint holding it
  for (const Entry& e : entries) {
    if (!e.problem.empty()) {
      fmt::print("  {}  unreadable: {}\n", e.name, e.problem);
      continue;
    }
    const Checkpoint& c = e.ckpt;
    const std::set<std::uint32_t> seeds(c.seeds.begin(), c.seeds.end());
    std::string note = c.seeds.size() > 1 ? "  merged" : "";
    if (first == nullptr) first = &e;
    const std::string refused = mismatch(c, *first);
    if (!refused.empty()) note += "  merge would refuse it: " + refused;
    if (c.seeds.size() == 1) {
      auto [at, fresh] = seen.emplace(c.seeds[0], e.name);
      if (!fresh) note += fmt::format("  repeats seed {} of {}", c.seeds[0], at->second);
    }
    fmt::print("  {}  {} spp  seed{} {}  {}x{}  depth {}  {:.1f} s{}\n", e.name, c.spp, seeds.size() > 1 ? "s" : "",
               seed_ranges(seeds), c.width, c.height, c.max_depth, c.seconds, note);
  }
}

void print_missing(const Totals& t, const MergeStatusFlags& f) {
  bool complete = true;
  if (f.tasks > 0) {
    std::set<std::uint32_t> missing;
    for (std::uint32_t s = 0; s < f.tasks; ++s)
      if (t.seeds.count(s) == 0) missing.insert(s);
    std::size_t extra = 0;
    for (std::uint32_t s : t.seeds) extra += s >= f.tasks ? 1 : 0;
    fmt::print("tasks: {} of {} done; missing seeds: {}\n", f.tasks - missing.size(), f.tasks, seed_ranges(missing));
    if (extra > 0) fmt::print("tasks: {} seed(s) beyond 0-{} are present too\n", extra, f.tasks - 1);
    complete = complete && missing.empty();
  }
  if (f.spp > 0) {
    const std::uint64_t left = t.spp >= f.spp ? 0 : f.spp - t.spp;
    fmt::print("samples: {} of {} spp done; {} spp missing\n", t.spp, f.spp, left);
    complete = complete && left == 0;
  }
  if (f.tasks > 0 || f.spp > 0) fmt::print("{}\n", complete ? "complete" : "incomplete");
}

}  // namespace

void add_merge_status_flags(CLI::App& c, MergeStatusFlags& f) {
  c.add_option("--status", f.dir, "List the checkpoints in this folder and what is missing (no merge)");
  c.add_option("--tasks", f.tasks, "With --status: the seeds 0..N-1 expected")->check(CLI::Range(1u, 1u << 24));
  c.add_option("--expect-spp", f.spp, "With --status: the samples per pixel expected in all")
      ->check(CLI::Range(1u, 1u << 30));
}

int run_merge_status(const MergeStatusFlags& f) {
  const std::vector<Entry> entries = read_folder(f.dir);
  const Totals t = count_samples(entries);
  fmt::print("{}: {} checkpoints ({} unreadable), {} spp, seeds {}\n", f.dir, entries.size(),
             entries.size() - t.readable, t.spp, seed_ranges(t.seeds));
  print_entries(entries);
  print_missing(t, f);
  return 0;
}

}  // namespace ot::app
