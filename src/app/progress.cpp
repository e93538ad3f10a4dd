#include "app/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace ot::app {

std::string format_duration(double s) {
  if (!(s >= 0.0) || s > 1e8) return "?";
  auto total = static_cast<long long>(s + 0.5);
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total / 60) % 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{:.1f}s", s);
}

std::string format_rate(double r) {
  if (r >= 1e9) return fmt::format("{:.2f} G", r / 1e9);
  if (r >= 1e6) return fmt::format("{:.2f} M", r / 1e6);
  if (r >= 1e3) return fmt::format("{:.1f} k", r / 1e3);
  return fmt::format("{:.0f} ", r);
}

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      last_(std::chrono::steady_clock::now()) {}

void Progress::update(double done, int total, double seconds, std::uint64_t rays_hit) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  bool last = done >= total;
  double since = std::chrono::duration<double>(now - last_).count();
  if (!last && since < (tty_ ? 0.1 : 5.0)) return;
  last_ = now;
  double rate = seconds > 0.0 ? static_cast<double>(rays_hit) / seconds : 0.0;
  double left = done > 0.0 ? seconds * (total - done) / done : -1.0;
  std::string stats = fmt::format("{}/{} spp  {}rays/s  {} elapsed  {} left", static_cast<long long>(done), total,
                                  format_rate(rate), format_duration(seconds), format_duration(left));
  if (tty_) {
    const int width = 30;
    int filled = total > 0 ? std::clamp(static_cast<int>(width * done / total), 0, width) : 0;
    std::fprintf(stderr, "\r%s [%s%s] %s\033[K", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), stats.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s: %s\n", label_.c_str(), stats.c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && tty_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace ot::app
