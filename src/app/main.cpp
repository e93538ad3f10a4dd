// octrace: the command line. Each command parses its flags into an options struct and
// calls a library function (render/, accel/, bench/, viewer/); this file only wires them.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>

#include "app/commands.h"
#include "core/error.h"
#include "octrace_version.h"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"octrace: a GPU path tracer accelerated by an octree (OpenGL 4.3 compute shaders)", "octrace"};
  app.set_version_flag("--version", std::string("octrace ") + OCTRACE_VERSION);
  app.require_subcommand(1);
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return std::string(e.what()); });
  ot::app::Commands commands(app);
  // (CLI11's get_subcommand_ptr throws for an unknown name rather than returning null.)
  const std::vector<CLI::App*> subcommands = app.get_subcommands({});
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(subcommands.begin(), subcommands.end(), [&](const CLI::App* c) { return c->check_name(argv[1]); })) {
    std::string names;
    for (const CLI::App* c : subcommands) names += (names.empty() ? "" : ", ") + c->get_name();
    std::fprintf(stderr, "octrace: error: unknown command \"%s\" (expected one of: %s)\n",
                 ot::one_line(argv[1]).c_str(), names.c_str());
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "octrace: error: %s (see octrace --help)\n", ot::one_line(e.what()).c_str());
    return 1;
  }
  return commands.run();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const ot::Error& e) {
    std::fprintf(stderr, "octrace: error: %s\n", e.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "octrace: error: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octrace: error: %s\n", ot::one_line(e.what()).c_str());
  }
  return 1;
}
