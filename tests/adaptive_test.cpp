// render/adaptive.cpp: Cycles' default minimum of samples, the schedule of the convergence
// tests, and the settings' errors.
#include "render/adaptive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace ot {
namespace {

TEST(Adaptive, DefaultMinimumIsCycles) {
  EXPECT_EQ(default_min_spp(0.1f), 32);  // ceil(16 / 0.1^0.3) = ceil(31.9)
  EXPECT_EQ(default_min_spp(0.01f), 64);
  EXPECT_EQ(default_min_spp(0.001f), 128);
  EXPECT_EQ(default_min_spp(0.5f), 20);    // ceil(19.7)
  EXPECT_EQ(default_min_spp(1000.0f), 4);  // at least 4 (ceil(2.01) = 3)
  EXPECT_EQ(default_min_spp(0.0f), 0);     // off
}

TEST(Adaptive, TestsRunAtTheMinimumThenEveryStep) {
  AdaptiveSampling a = adaptive_settings(0.01f, 20, 100, "t", "m");
  EXPECT_TRUE(a.on());
  EXPECT_FLOAT_EQ(a.error_limit(), 0.05f);
  for (int s = 1; s <= 100; ++s)
    EXPECT_EQ(a.test_after(s), s == 20 || s == 36 || s == 52 || s == 68 || s == 84 || s == 100) << s;
  AdaptiveSampling off = adaptive_settings(0.0f, 0, 100, "t", "m");
  EXPECT_FALSE(off.on());
  for (int s = 1; s <= 100; ++s) EXPECT_FALSE(off.test_after(s));
}

TEST(Adaptive, TheDefaultMinimumNeverPassesTheRender) {
  EXPECT_EQ(adaptive_settings(0.001f, 0, 1000, "t", "m").min_spp, 128);
  EXPECT_EQ(adaptive_settings(0.001f, 0, 50, "t", "m").min_spp, 50);
}

std::string settings_error(float threshold, int min_spp, int spp) {
  try {
    adaptive_settings(threshold, min_spp, spp, "--noise-threshold", "--min-spp");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Adaptive, BadSettingsAreErrors) {
  EXPECT_EQ(settings_error(-0.5f, 0, 10), "--noise-threshold: noise threshold -0.5 is not a number of 0 (off) or more");
  EXPECT_NE(settings_error(std::nanf(""), 0, 10).find("--noise-threshold: noise threshold nan"), std::string::npos);
  EXPECT_NE(settings_error(INFINITY, 0, 10).find("--noise-threshold"), std::string::npos);
  EXPECT_EQ(settings_error(0.1f, 11, 10), "--min-spp: minimum of 11 spp is more than the render's 10 spp");
  EXPECT_EQ(settings_error(0.1f, -2, 10), "--min-spp: minimum spp -2 is negative");
  EXPECT_EQ(settings_error(0.1f, 10, 10), "");
  EXPECT_THROW(parse_adaptive_dispatch("tiles"), Error);
  EXPECT_EQ(parse_adaptive_dispatch("mask"), AdaptiveDispatch::Mask);
}

}  // namespace
}  // namespace ot
