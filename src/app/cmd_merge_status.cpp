// octrace merge --status DIR: lists the checkpoints of a folder (samples, their ranges of
// sample indices per seed, size, depth, rendering time; damaged or unreadable ones with
// the reason), flags those that merge would refuse beside the first (another scene, size
// or depth; samples another one holds), and says what is missing: for a farm of seeds the
// seeds 0..N-1 of --tasks N that no checkpoint holds; for a farm of sample ranges of one
// seed (--first-sample) the ranges of [0, --expect-spp) no checkpoint holds, and which of
// the N equal shares those fall in; and the samples per pixel still to render. Samples are
// counted once, so a merged checkpoint beside its parts does not count them twice.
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

// "0-3,7,9-10": sorted numbers as ranges.
std::string number_ranges(const std::set<std::uint64_t>& numbers) {
  std::string out;
  for (auto it = numbers.begin(); it != numbers.end();) {
    const std::uint64_t first = *it;
    std::uint64_t last = first;
    while (++it != numbers.end() && *it == last + 1) ++last;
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
  if (c.adaptive()) return fmt::format("adaptive sampling (noise threshold {})", c.noise_threshold);
  if (c.width != f.width || c.height != f.height)
    return fmt::format("is {}x{}, {} is {}x{}", c.width, c.height, first.name, f.width, f.height);
  if (c.scene_hash != f.scene_hash) return fmt::format("another scene than {}", first.name);
  if (c.max_depth != f.max_depth) return fmt::format("max_depth {}, {} has {}", c.max_depth, first.name, f.max_depth);
  return {};
}

// Sample indices held, per (seed, sampler): half-open intervals, joined.
using Key = std::pair<std::uint32_t, std::uint32_t>;
using Intervals = std::map<std::uint64_t, std::uint64_t>;  // first -> end

void add_interval(Intervals& held, std::uint64_t first, std::uint64_t end) {
  auto it = held.upper_bound(first);
  if (it != held.begin() && std::prev(it)->second >= first) first = (--it)->first;
  while (it != held.end() && it->first <= end) {
    end = std::max(end, it->second);
    it = held.erase(it);
  }
  held[first] = end;
}

struct Totals {
  std::map<Key, Intervals> held;
  std::uint64_t spp = 0;  // every sample counted once
  std::size_t readable = 0;
};

Totals count_samples(const std::vector<Entry>& entries) {
  Totals t;
  for (const Entry& e : entries) {
    if (!e.problem.empty()) continue;
    ++t.readable;
    for (const SampleRange& r : e.ckpt.ranges) {
      // An open-ended range (an old merged file) holds as many samples as its file.
      const std::uint64_t count = r.count == SampleRange::kOpenCount ? e.ckpt.spp : r.count;
      add_interval(t.held[{r.seed, r.sampler}], r.first, std::uint64_t(r.first) + count);
    }
  }
  for (const auto& [key, intervals] : t.held)
    for (const auto& [first, end] : intervals) t.spp += end - first;
  return t;
}

std::string ranges_text(const std::vector<SampleRange>& ranges) {
  std::string out;
  for (const SampleRange& r : ranges) out += (out.empty() ? "" : "; ") + r.describe();
  return out;
}

void print_entries(const std::vector<Entry>& entries) {
  const Entry* first = nullptr;
  std::vector<std::pair<SampleRange, std::string>> seen;  // ranges of the checkpoints listed so far
  for (const Entry& e : entries) {
    if (!e.problem.empty()) {
      fmt::print("  {}  unreadable: {}\n", e.name, e.problem);
      continue;
    }
    const Checkpoint& c = e.ckpt;
    std::string note = c.ranges.size() > 1 ? "  merged" : "";
    if (first == nullptr) first = &e;
    const std::string refused = mismatch(c, *first);
    if (!refused.empty()) note += "  merge would refuse it: " + refused;
    for (const SampleRange& r : c.ranges) {
      for (const auto& [other, name] : seen)
        if (r.overlaps(other) && c.ranges.size() == 1) note += fmt::format("  overlaps {}", name);
    }
    if (c.ranges.size() == 1) seen.emplace_back(c.ranges[0], e.name);
    fmt::print("  {}  {} spp  {}  {}x{}  depth {}  {:.1f} s{}\n", e.name, c.spp, ranges_text(c.ranges), c.width,
               c.height, c.max_depth, c.seconds, note);
  }
}

// A farm of sample ranges of one seed: the ranges of [0, spp) missing, and the tasks they fall in.
bool print_missing_ranges(const Intervals& held, const MergeStatusFlags& f) {
  Intervals missing;
  std::uint64_t at = 0;
  for (const auto& [first, end] : held) {
    if (first >= f.spp) break;
    if (first > at) missing[at] = first;
    at = std::max(at, end);
  }
  if (at < f.spp) missing[at] = f.spp;
  std::string text;
  for (const auto& [first, end] : missing) text += (text.empty() ? "" : ",") + fmt::format("{}..{}", first, end - 1);
  fmt::print("samples: missing sample indices {}\n", text.empty() ? "none" : text);
  if (f.tasks > 0) {
    std::set<std::uint64_t> tasks;
    for (const auto& [first, end] : missing)
      for (std::uint64_t i = first * f.tasks / f.spp; i < f.tasks && i * f.spp / f.tasks < end; ++i) tasks.insert(i);
    fmt::print("tasks: {} of {} done; missing tasks (equal shares of {} spp): {}\n", f.tasks - tasks.size(), f.tasks,
               f.spp, number_ranges(tasks));
  }
  return missing.empty();
}

// A farm of seeds: the seeds 0..tasks-1 that no checkpoint holds.
bool print_missing_seeds(const Totals& t, std::uint32_t tasks) {
  std::set<std::uint64_t> missing, extra;
  for (std::uint32_t s = 0; s < tasks; ++s) missing.insert(s);
  for (const auto& [key, intervals] : t.held) {
    missing.erase(key.first);
    if (key.first >= tasks) extra.insert(key.first);
  }
  fmt::print("tasks: {} of {} done; missing seeds: {}\n", tasks - missing.size(), tasks, number_ranges(missing));
  if (!extra.empty()) fmt::print("tasks: seeds beyond 0-{} are present too: {}\n", tasks - 1, number_ranges(extra));
  return missing.empty();
}

void print_missing(const Totals& t, const MergeStatusFlags& f) {
  bool complete = true;
  const bool one_sequence = t.held.size() == 1 && f.spp > 0;
  if (one_sequence) complete = print_missing_ranges(t.held.begin()->second, f);
  if (!one_sequence && f.tasks > 0) complete = print_missing_seeds(t, f.tasks);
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
  c.add_option("--tasks", f.tasks, "With --status: the tasks expected (seeds 0..N-1, or N shares of --expect-spp)")
      ->check(CLI::Range(1u, 1u << 24));
  c.add_option("--expect-spp", f.spp, "With --status: the samples per pixel expected in all")
      ->check(CLI::Range(1u, 1u << 30));
}

int run_merge_status(const MergeStatusFlags& f) {
  const std::vector<Entry> entries = read_folder(f.dir);
  const Totals t = count_samples(entries);
  std::set<std::uint64_t> seeds;
  for (const auto& [key, intervals] : t.held) seeds.insert(key.first);
  fmt::print("{}: {} checkpoints ({} unreadable), {} spp, seeds {}\n", f.dir, entries.size(),
             entries.size() - t.readable, t.spp, number_ranges(seeds));
  print_entries(entries);
  print_missing(t, f);
  return 0;
}

}  // namespace ot::app
