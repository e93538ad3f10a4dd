// The bench's plots: finding a Python with matplotlib, and running the embedded plot_bench.py on a results folder.
#include "bench/plot.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "core/file.h"

extern char** environ;

namespace ot::bench {
namespace {

namespace fs = std::filesystem;

// Runs argv (PATH searched) with stdout and stderr into `log`; returns the exit status,
// or -1 if it could not start or was killed.
int run_logged(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool has_matplotlib(const std::string& python) {
  const fs::path log = fs::temp_directory_path() / fmt::format("octrace-python-{}.log", getpid());
  int rc = run_logged({python, "-c", "import matplotlib"}, log);
  std::error_code ec;
  fs::remove(log, ec);
  return rc == 0;
}

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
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
