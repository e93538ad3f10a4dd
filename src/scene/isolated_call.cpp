// run_isolated: fork, run the work in the child, send its answer through a pipe ('O' and
// the bytes, or 'E' and an error message), and in the parent read it under a time limit
// and turn the child's end (a signal, an exit status) into an error.
#include "scene/isolated_call.h"

#include <fmt/format.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>

#include "core/error.h"
#include "core/sanitizer.h"

namespace ot {
namespace {

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// In the child: the answer to send, never an exception.
std::string child_answer(const IsolatedTask& task, const std::function<void()>& child_setup,
                         const std::function<std::string()>& work) {
  std::string message;
  try {
    if (child_setup) child_setup();
    return 'O' + work();
  } catch (const Error& e) {
    message = e.what();
  } catch (const std::bad_alloc&) {
    message = task.name + ": out of memory while " + task.doing;
  } catch (const std::exception& e) {
    message = task.name + ": " + e.what();
  }
  return 'E' + message;
}

// In the parent: everything the child writes until it closes the pipe, or until the time
// limit (then `timed_out`).
std::string read_answer(int fd, double limit_seconds, bool& timed_out) {
  std::string bytes;
  char chunk[1 << 16];
  auto start = std::chrono::steady_clock::now();
  timed_out = false;
  while (true) {
    double left = limit_seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0.0) {
      timed_out = true;
      return bytes;
    }
    pollfd p{fd, POLLIN, 0};
    int ready = ::poll(&p, 1, static_cast<int>(std::min(left, 1.0) * 1000.0) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    ssize_t n = ::read(fd, chunk, sizeof(chunk));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return bytes;
    bytes.append(chunk, static_cast<std::size_t>(n));
  }
}

void check_exit(const IsolatedTask& task, bool timed_out, int status) {
  if (timed_out)
    throw Error(task.name, fmt::format("{} did not finish within {:.0f} s", task.worker, task.limit_seconds));
  if (WIFSIGNALED(status)) {
    throw Error(task.name, fmt::format("{} crashed on this file ({}); the file is probably malformed", task.worker,
                                       strsignal(WTERMSIG(status))));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    throw Error(task.name, fmt::format("{} failed on this file (exit status {})", task.process, WEXITSTATUS(status)));
  }
}

}  // namespace

std::string run_isolated(const IsolatedTask& task, const std::function<void()>& child_setup,
                         const std::function<std::string()>& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(task.name, std::string("cannot create a pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(task.name, fmt::format("cannot start {}: {}", task.process, std::strerror(errno)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    write_all(fds[1], child_answer(task, child_setup, work));
    ::_exit(0);
  }
  ::close(fds[1]);
  bool timed_out = false;
  std::string bytes = read_answer(fds[0], task.limit_seconds, timed_out);
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  check_exit(task, timed_out, status);
  if (bytes.empty() || (bytes[0] != 'O' && bytes[0] != 'E'))
    throw Error(task.name, fmt::format("{} sent a malformed answer", task.process));
  if (bytes[0] == 'E') throw Error(bytes.substr(1));
  bytes.erase(0, 1);
  return bytes;
}

void limit_address_space(std::uintmax_t input_bytes, std::uintmax_t per_byte) {
  if (kAddressSanitizer) return;
  std::ifstream statm("/proc/self/statm");
  std::uintmax_t pages = 0;
  if (!(statm >> pages)) return;
  const std::uintmax_t now = pages * static_cast<std::uintmax_t>(::sysconf(_SC_PAGESIZE));
  const std::uintmax_t budget =
      (std::uintmax_t(2) << 30) + std::min<std::uintmax_t>(input_bytes, std::uintmax_t(1) << 40) * per_byte;
  struct rlimit limit {};
  limit.rlim_cur = limit.rlim_max = static_cast<rlim_t>(now + budget);
  ::setrlimit(RLIMIT_AS, &limit);
}

}  // namespace ot
