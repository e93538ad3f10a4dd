// Wall time for measurements and progress: the one steady clock octrace reads.
#pragma once
#include <chrono>

namespace ot {

using Clock = std::chrono::steady_clock;

// Seconds from `start` until now.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace ot
