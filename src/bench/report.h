// The benchmark's reports: Markdown laid out like the thesis's Table 6.2 (with a BVH row
// per scene), CSV files, and one JSON file with every figure and the machine.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "bench/results.h"

namespace ot::bench {

// bench.json, table.md, runs.csv, scaling.csv, raycast.csv in `dir` (written atomically).
void write_bench_reports(const std::filesystem::path& dir, const BenchResults& r);
// sweep.json, sweep.md, sweep.csv in `dir`.
void write_sweep_reports(const std::filesystem::path& dir, const SweepResults& r);

// Creates the output folder (and its parents); throws ot::Error if it cannot.
void prepare_out_dir(const std::filesystem::path& dir);

// Pieces, for the tests.
std::string bench_markdown(const BenchResults& r);
std::string runs_csv(const std::vector<RunRecord>& runs);
std::string scaling_csv(const std::vector<ScalingRecord>& points);
std::string raycast_csv(const std::vector<RaycastRecord>& rows);
std::string sweep_csv(const std::vector<SweepRecord>& points);
std::string sweep_markdown(const SweepResults& r);
std::string bench_json(const BenchResults& r);
std::string sweep_json(const SweepResults& r);

std::string csv_field(const std::string& s);  // quoted where it holds , " or a newline
std::string thousands(double v);              // 13,098,125 ("–" for NaN)

}  // namespace ot::bench
