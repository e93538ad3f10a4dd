#include "accel/ray_work.h"

#include <algorithm>

#include "accel/accel.h"

namespace ot {
namespace {

using Phase = RayWork::Phase;

// The octree, round by round: round r of every lane is its r-th phase.
LockstepWork while_while(std::span<const RayWork> lanes) {
  LockstepWork w;
  std::size_t rounds = 0;
  for (const RayWork& r : lanes) rounds = std::max(rounds, r.phases.size());
  for (std::size_t i = 0; i < rounds; ++i) {
    std::uint32_t steps = 0, tests = 0;
    for (const RayWork& r : lanes) {
      if (i >= r.phases.size()) continue;
      steps = std::max(steps, r.phases[i].steps);
      tests = std::max(tests, r.phases[i].tests);
    }
    w.steps += steps;
    w.tests += tests;
  }
  return w;
}

// The BVH, visit by visit: a phase's tests belong to its last step (the leaf visited).
LockstepWork single_loop(std::span<const RayWork> lanes) {
  LockstepWork w;
  std::vector<std::uint32_t> tests_at;  // the most tests any lane ran at visit i
  for (const RayWork& r : lanes) {
    std::uint64_t visit = 0;
    for (const Phase& p : r.phases) {
      visit += p.steps;
      if (p.tests == 0) continue;
      // A phase without steps (brute force) tests at visit 0.
      std::size_t i = visit > 0 ? visit - 1 : 0;
      if (tests_at.size() <= i) tests_at.resize(i + 1, 0);
      tests_at[i] = std::max(tests_at[i], p.tests);
    }
    w.steps = std::max(w.steps, r.steps());
  }
  for (std::uint32_t t : tests_at) w.tests += t;
  return w;
}

}  // namespace

std::uint64_t RayWork::steps() const {
  std::uint64_t n = 0;
  for (const Phase& p : phases) n += p.steps;
  return n;
}

std::uint64_t RayWork::tests() const {
  std::uint64_t n = 0;
  for (const Phase& p : phases) n += p.tests;
  return n;
}

LockstepWork lockstep_work(AccelKind kind, std::span<const RayWork> lanes) {
  return kind == AccelKind::Octree ? while_while(lanes) : single_loop(lanes);
}

WorkSummary summarize_work(AccelKind kind, std::span<const RayWork> rays, int lanes) {
  WorkSummary s;
  s.rays = rays.size();
  s.lanes = std::max(lanes, 1);
  std::uint64_t steps = 0, tests = 0, slot_steps = 0, slot_tests = 0;
  for (const RayWork& r : rays) {
    steps += r.steps();
    tests += r.tests();
  }
  const auto width = static_cast<std::size_t>(s.lanes);
  for (std::size_t i = 0; i < rays.size(); i += width) {
    const std::size_t n = std::min(width, rays.size() - i);
    LockstepWork g = lockstep_work(kind, rays.subspan(i, n));
    slot_steps += g.steps * n;
    slot_tests += g.tests * n;
  }
  if (s.rays == 0) return s;
  s.steps_per_ray = static_cast<double>(steps) / static_cast<double>(s.rays);
  s.tests_per_ray = static_cast<double>(tests) / static_cast<double>(s.rays);
  if (slot_steps > 0) s.busy_steps = static_cast<double>(steps) / static_cast<double>(slot_steps);
  if (slot_tests > 0) s.busy_tests = static_cast<double>(tests) / static_cast<double>(slot_tests);
  return s;
}

}  // namespace ot
