// The bench's plots: finding a Python with matplotlib, and running the embedded plot_bench.py on a results folder.
#include "bench/plot.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "bench/run_process.h"
#include "core/error.h"
#include "core/file.h"

namespace ot::bench {
namespace {

namespace fs = std::filesystem;

bool has_matplotlib(const std::string& python) {
  const fs::path log = fs::temp_directory_path() / fmt::format("octrace-python-{}.log", getpid());
  int rc = run_logged({python, "-c", "import matplotlib"}, log);
  std::error_code ec;
  fs::remove(log, ec);
  return rc == 0;
}

}  // namespace

std::string find_plot_python() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("OCTRACE_PYTHON"); env && *env) candidates.push_back(env);
  candidates.push_back("/usr/bin/python3");
  candidates.push_back("python3");
  for (const std::string& p : candidates) {
    if (has_matplotlib(p)) return p;
  }
  throw Error(
      "the plots need Python 3 with matplotlib, and none was found (tried $OCTRACE_PYTHON, /usr/bin/python3, python3): "
      "install Debian's python3-matplotlib (scripts/install-deps.sh), or pass --no-plots");
}

std::vector<fs::path> draw_plots(const fs::path& dir, const std::string& python) {
  const fs::path script = dir / "plot_bench.py";
  write_text_atomically(script, plot_script());
  const fs::path log = dir / "plot.log";
  int rc = run_logged({python, fs::absolute(script).string(), fs::absolute(dir).string()}, log);
  if (rc != 0) {
    throw Error(script.string(),
                fmt::format("plotting failed (exit {}): {} (all of it in {})", rc, last_line(log), log.string()));
  }
  std::vector<fs::path> pngs;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("wrote ", 0) == 0) pngs.emplace_back(line.substr(6));
  }
  std::error_code ec;
  fs::remove(log, ec);
  return pngs;
}

}  // namespace ot::bench
