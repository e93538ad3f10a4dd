// Progress on stderr: a bar redrawn in place when stderr is a terminal, otherwise a plain
// line every few seconds (and one at the end), so logs of batch jobs stay readable.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace ot::app {

class Progress {
public:
  explicit Progress(std::string label, bool enabled = true);
  void update(double done, int total, double seconds, std::uint64_t rays_hit);  // done: samples, a fraction in a pass
  void finish();

private:
  std::string label_;
  bool enabled_;
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

std::string format_duration(double seconds);
std::string format_rate(double per_second);  // 13.2 M

}  // namespace ot::app
