// The subcommands of octrace: each registers its flags on the CLI11 app and runs when chosen.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace ot::app {

class Commands {
public:
  explicit Commands(CLI::App& app);
  int run();  // the chosen subcommand's exit status

private:
  struct Entry {
    CLI::App* command;
    std::function<int()> run;
  };
  std::vector<Entry> entries_;
};

// One registration function per command file.
std::function<int()> add_render_command(CLI::App& command);
std::function<int()> add_stats_command(CLI::App& command);
std::function<int()> add_raycast_command(CLI::App& command);
std::function<int()> add_merge_command(CLI::App& command);
std::function<int()> add_shaders_command(CLI::App& command);
std::function<int()> add_bench_command(CLI::App& command);
#ifdef OCTRACE_HAS_VIEWER
std::function<int()> add_view_command(CLI::App& command);
#endif

}  // namespace ot::app
