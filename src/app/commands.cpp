#include "app/commands.h"

namespace ot::app {

Commands::Commands(CLI::App& app) {
  auto add = [&](const char* name, const char* about, std::function<int()> (*make)(CLI::App&)) {
    CLI::App* c = app.add_subcommand(name, about);
    entries_.push_back({c, make(*c)});
  };
  add("render", "Render a scene headless to PNG, EXR or PFM", add_render_command);
  add("stats", "Build the acceleration structure of a scene and report it", add_stats_command);
  add("raycast", "Trace a fixed set of rays without shading and report rays per second", add_raycast_command);
  add("merge", "Combine checkpoints (other seeds or sample ranges) into one image", add_merge_command);
  add("bench", "Measure the thesis's Table 6.2, ray casting and the scaling series (or --sweep-octree)",
      add_bench_command);
  add("shaders", "List the embedded shaders, or write the expanded program variants", add_shaders_command);
#ifdef OCTRACE_HAS_VIEWER
  add("view", "Open a window that refines the scene progressively, with camera controls and a panel", add_view_command);
#endif
}

int Commands::run() {
  for (const Entry& e : entries_) {
    if (e.command->parsed()) return e.run();
  }
  return 1;
}

}  // namespace ot::app
