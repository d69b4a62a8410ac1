#include "gnep/vil/vil_clock.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace gnep::vil {
namespace {

TEST(VilClock, WallClockIsUnixTimeAndMonotonicClockAdvances) {
  const double wall = wall_clock_s();
  const double system = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(wall, system, 1.0);
  EXPECT_GT(wall, 1.6e9);  // after 2020
  const double a = monotonic_clock_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double b = monotonic_clock_s();
  EXPECT_GE(b - a, 0.019);
  EXPECT_LT(b - a, 1.0);
}

}  // namespace
}  // namespace gnep::vil
