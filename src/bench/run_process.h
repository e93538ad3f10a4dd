// Running the outside programs the benchmark uses (Python for the plots, Blender for
// Cycles) with their output in a log file.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace ot::bench {

// Runs argv (PATH searched) with stdout and stderr into `log` and stdin from /dev/null;
// returns the exit status, or -1 if it could not start or was killed.
int run_logged(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The last non-empty line of a text file ("" if none).
std::string last_line(const std::filesystem::path& file);

}  // namespace ot::bench
