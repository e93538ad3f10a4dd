// The viewer's GPU timer: a ring of GL_TIME_ELAPSED queries, one per traced frame, whose
// results are read frames later once the driver has them, so that timing never waits for
// the GPU. TimerSlots is the ring's bookkeeping (which slot is free, which queries are in
// flight, the last result, whether the driver's timer can be trusted), without GL so the
// tests can drive it; TimerRing issues the queries.
#pragma once
#include <cstdint>
#include <string>

namespace ot::viewer {

// Drivers whose timer queries do not time GPU work (software rasterisers run the
// dispatches on the CPU before the query ends): their frame times are wall clock.
bool software_renderer(const std::string& gl_renderer);

class TimerSlots {
public:
  static constexpr int kCount = 4;
  explicit TimerSlots(bool enabled) : enabled_(enabled) {}

  // The slot the next query may use: -1 while timing is off or that slot's query is
  // still in flight.
  int free_slot() const { return enabled_ && !pending_[next_] ? next_ : -1; }
  // A query was issued in the free slot: in flight until collected; the next uses the next slot.
  void issued();
  bool in_flight(int slot) const { return pending_[slot]; }
  // The query in `slot` took `ns` nanoseconds; its slot is free again. 0 ns means the
  // driver's timer does not see the dispatches: timing is off from then on.
  void collected(int slot, std::uint64_t ns);

  bool enabled() const { return enabled_; }
  double last_ms() const { return last_ms_; }  // the latest result collected

private:
  bool enabled_;
  bool pending_[kCount] = {false, false, false, false};
  int next_ = 0;
  double last_ms_ = 0.0;
};

class TimerRing {
public:
  // Generates the queries: needs a current GL context. With `enabled` false nothing is timed.
  explicit TimerRing(bool enabled);
  ~TimerRing();
  TimerRing(const TimerRing&) = delete;
  TimerRing& operator=(const TimerRing&) = delete;

  // Starts timing the GPU work that follows; false (nothing started) when timing is off or
  // the next slot's query is still in flight.
  bool begin();
  // Ends the query begin() started, if it started one.
  void end();
  // Collects every query whose result has arrived.
  void read();

  bool enabled() const { return slots_.enabled(); }
  double last_ms() const { return slots_.last_ms(); }

private:
  TimerSlots slots_;
  unsigned queries_[TimerSlots::kCount] = {0, 0, 0, 0};
  int active_ = -1;  // the slot between begin() and end()
};

}  // namespace ot::viewer
