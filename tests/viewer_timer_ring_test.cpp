// The viewer's GPU timer ring (viewer/timer_ring.h), its bookkeeping without GL: a query
// per frame while a slot is free, none while the next slot's result is still out, results
// collected in any order, and a driver whose timer reads 0 ns turns timing off.
#include <gtest/gtest.h>

#include "viewer/timer_ring.h"

namespace ot::viewer {
namespace {

TEST(ViewerTimerRing, SlotsGoRoundTheRing) {
  TimerSlots t(true);
  for (int k = 0; k < TimerSlots::kCount; ++k) {
    EXPECT_EQ(t.free_slot(), k);
    t.issued();
    EXPECT_TRUE(t.in_flight(k));
  }
  EXPECT_EQ(t.free_slot(), -1) << "every query in flight: the frame goes untimed";
  t.collected(2, 3000000);
  EXPECT_EQ(t.free_slot(), -1) << "the ring waits for its next slot, not any free one";
  t.collected(0, 5000000);
  EXPECT_EQ(t.free_slot(), 0);
  EXPECT_FALSE(t.in_flight(0));
  EXPECT_TRUE(t.in_flight(1));
  EXPECT_DOUBLE_EQ(t.last_ms(), 5.0);
  t.issued();
  EXPECT_EQ(t.free_slot(), -1);  // slot 1 is still out
  t.collected(1, 1500000);
  EXPECT_EQ(t.free_slot(), 1);
  EXPECT_DOUBLE_EQ(t.last_ms(), 1.5);
  EXPECT_TRUE(t.enabled());
}

TEST(ViewerTimerRing, DisabledTimesNothing) {
  TimerSlots t(false);
  EXPECT_FALSE(t.enabled());
  EXPECT_EQ(t.free_slot(), -1);
}

TEST(ViewerTimerRing, ZeroNanosecondsTurnsTimingOff) {
  TimerSlots t(true);
  t.issued();
  t.issued();
  t.collected(0, 0);
  EXPECT_FALSE(t.enabled());
  EXPECT_EQ(t.free_slot(), -1);
  EXPECT_TRUE(t.in_flight(1)) << "what is in flight is still collected";
  t.collected(1, 2000000);
  EXPECT_FALSE(t.in_flight(1));
  EXPECT_FALSE(t.enabled()) << "off for good";
}

TEST(ViewerTimerRing, SoftwareRenderersAreNotTimed) {
  EXPECT_TRUE(software_renderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(software_renderer("softpipe"));
  EXPECT_TRUE(software_renderer("Google SwiftShader"));
  EXPECT_FALSE(software_renderer("NVIDIA GeForce GTX 950/PCIe/SSE2"));
  EXPECT_FALSE(software_renderer(""));
}

}  // namespace
}  // namespace ot::viewer
