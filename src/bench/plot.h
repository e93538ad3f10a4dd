// Plots of the benchmark's results as PNG, drawn by matplotlib (Debian's
// python3-matplotlib): the bench writes its plotting script, plot_bench.py, beside the
// results and runs it, so that the plots can be redrawn from bench.json at any time.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace ot::bench {

// A Python 3 that imports matplotlib: $OCTRACE_PYTHON, else /usr/bin/python3, else
// python3 on PATH. Throws ot::Error saying how to get one (or to pass --no-plots).
std::string find_plot_python();

// The script written as plot_bench.py: src/bench/plot_bench.py, embedded at build time.
const char* plot_script();

// Writes plot_bench.py into `dir` and runs it there with `python`; it reads bench.json
// and sweep.json, whichever are present. Returns the PNG files it wrote. Throws ot::Error
// with the script's last words when it fails.
std::vector<std::filesystem::path> draw_plots(const std::filesystem::path& dir, const std::string& python);

}  // namespace ot::bench
