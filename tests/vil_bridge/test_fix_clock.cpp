#include "gnep/vil/fix_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

// Times are Unix seconds as doubles (0.24 us resolution near 1.8e9 s), so
// exact offsets are compared to 1 us.

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

// A receiver 3 days behind the host, 10 Hz, with a transport delay of
// 20 ms plus up to 80 ms of exponential queueing (seeded).
constexpr double kDaysBehind_s = 3 * 86400.0;
constexpr double kBaseDelay_s = 0.02;

struct Stream {
  std::mt19937 rng{7};
  std::exponential_distribution<double> queue{1.0 / 0.02};
  double delay() { return kBaseDelay_s + std::min(queue(rng), 0.08); }
};

TEST(FixClock, AutoEstimatesAnOffsetOfDaysFromTheStreamWithinTheSmallestDelay) {
  FixClock clock;
  Stream stream;
  const double host0 = 1.8e9;
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const double fix = host0 - kDaysBehind_s + 0.1 * k;
    const double receive = fix + kDaysBehind_s + stream.delay();
    const double aligned = clock.to_host(fix, receive);
    // The aligned time is never after the arrival, and once a few fixes came
    // in it is within the queueing of the true time (host0 + 0.1 k).
    EXPECT_LE(aligned, receive + 1e-9);
    if (k >= 20) worst = std::max(worst, std::abs(aligned - (host0 + 0.1 * k)));
  }
  ASSERT_TRUE(clock.offset_s());
  // Over a 2 s window of 20 fixes, the smallest queueing of mean 20 ms is
  // above 10 ms with probability exp(-10) per window.
  EXPECT_NEAR(*clock.offset_s(), kDaysBehind_s + kBaseDelay_s, 0.01);
  EXPECT_LT(worst, kBaseDelay_s + 0.01);
  // One change: the first estimate; jitter is no step.
  EXPECT_EQ(clock.change_count(), 1u);
  EXPECT_FALSE(clock.changes()[0].from_s);
  EXPECT_FALSE(clock.take_jump());
}

TEST(FixClock, AutoFollowsAStepDownAtOnceAndAStepUpAfterTheConfirmingFixes) {
  FixClockOptions options;
  FixClock clock(options);
  double host = 1.8e9;
  for (int k = 0; k < 50; ++k, host += 0.1) clock.to_host(host - 100.0, host + 0.03);
  EXPECT_NEAR(*clock.offset_s(), 100.03, 1e-6);
  // The fix clock is set 2 s forward: delays drop by 2 s, a new minimum.
  clock.to_host(host - 98.0, host + 0.03);
  host += 0.1;
  EXPECT_NEAR(*clock.offset_s(), 98.03, 1e-6);
  EXPECT_TRUE(clock.take_jump());
  EXPECT_FALSE(clock.take_jump());
  // Set 5 s back: the first fixes above the estimate are taken as late ...
  for (int k = 0; k < options.jump_confirm_fixes - 1; ++k, host += 0.1) {
    clock.to_host(host - 103.0, host + 0.03);
    EXPECT_NEAR(*clock.offset_s(), 98.03, 1e-6);
  }
  // ... the confirming one restarts the window.
  EXPECT_NEAR(clock.to_host(host - 103.0, host + 0.03), host + 0.03, 1e-6);
  EXPECT_NEAR(*clock.offset_s(), 103.03, 1e-6);
  EXPECT_TRUE(clock.take_jump());
  ASSERT_EQ(clock.changes().size(), 3u);
  EXPECT_NEAR(*clock.changes()[2].from_s, 98.03, 1e-6);
  EXPECT_NEAR(clock.changes()[2].to_s, 103.03, 1e-6);
}

TEST(FixClock, AutoTracksASourceClockThatRunsSlowWithinItsWindowTimesTheRate) {
  // A replay 3 % slower than real time: each 0.1 s of fix time takes
  // 0.103 s of host time, 30 ms of transport on top.
  constexpr double kRate = 0.03;
  FixClock clock;
  const double host0 = 1.8e9, fix0 = host0 - 86400.0;
  double worst = 0;
  for (int k = 0; k < 600; ++k) {
    const double host_true = host0 + 0.1 * k * (1.0 + kRate);
    const double aligned = clock.to_host(fix0 + 0.1 * k, host_true + 0.03);
    worst = std::max(worst, std::abs(aligned - (host_true + 0.03)));
  }
  // The window's oldest fix sets the estimate: window_s * rate behind, not
  // the 60 s * 3 % = 1.8 s a fixed offset would be by the end.
  EXPECT_LT(worst, clock.options().window_s * kRate + 0.005);
  EXPECT_GT(worst, 0.5 * clock.options().window_s * kRate);
  EXPECT_EQ(clock.change_count(), 1u);
}

TEST(FixClock, OneLateBurstDoesNotMoveTheOffset) {
  FixClock clock;
  double host = 1.8e9;
  for (int k = 0; k < 30; ++k, host += 0.1) clock.to_host(host, host + 0.02);
  // A 1 s stall: three fixes arrive together, late, then the stream recovers.
  for (int k = 0; k < 3; ++k) clock.to_host(host + 0.1 * k, host + 1.0);
  for (int k = 0; k < 30; ++k, host += 0.1) clock.to_host(host, host + 0.02);
  EXPECT_NEAR(*clock.offset_s(), 0.02, 1e-6);
  EXPECT_EQ(clock.change_count(), 1u);
}

TEST(FixClock, ANonFiniteFixTimeLeavesTheEstimateAlone) {
  FixClock clock;
  EXPECT_TRUE(std::isnan(clock.to_host(std::nan(""), 1.8e9)));
  EXPECT_FALSE(clock.offset_s());
  clock.to_host(1.8e9 - 50.0, 1.8e9);
  clock.to_host(std::numeric_limits<double>::infinity(), 1.8e9 + 0.1);
  EXPECT_NEAR(*clock.offset_s(), 50.0, 1e-6);
  EXPECT_EQ(clock.change_count(), 1u);
}

TEST(FixClock, FixAndReceivePoliciesUseOneClockEach) {
  FixClockOptions fix_options;
  fix_options.policy = ClockPolicy::kFix;
  FixClock fix(fix_options);
  EXPECT_EQ(fix.to_host(100.0, 5000.0), 100.0);
  EXPECT_EQ(*fix.offset_s(), 0.0);
  FixClockOptions receive_options;
  receive_options.policy = ClockPolicy::kReceive;
  FixClock receive(receive_options);
  EXPECT_EQ(receive.to_host(100.0, 5000.0), 5000.0);
  EXPECT_FALSE(receive.offset_s());
}

TEST(FixClock, PoliciesParseAndBadOptionsAreNamed) {
  EXPECT_EQ(parse_clock_policy("auto", "--clock"), ClockPolicy::kAuto);
  EXPECT_EQ(parse_clock_policy("fix", "--clock"), ClockPolicy::kFix);
  EXPECT_EQ(parse_clock_policy("receive", "--clock"), ClockPolicy::kReceive);
  try {
    parse_clock_policy("gps", "--clock");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--clock"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'gps'"), std::string::npos);
  }
  FixClockOptions bad;
  bad.window_s = 0.0;
  EXPECT_THROW(FixClock{bad}, core::InputError);
  bad = {};
  bad.jump_confirm_fixes = 0;
  EXPECT_THROW(bad.validate(), core::InputError);
}

}  // namespace
}  // namespace gnep::vil
