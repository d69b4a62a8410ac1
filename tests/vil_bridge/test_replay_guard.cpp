#include "gnep/vil/replay_guard.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vil_test_support.h"

namespace gnep::vil {
namespace {

using testing::kNow;

TEST(ReplayGuard, SequenceNumbersMustIncreasePerSender) {
  ReplayGuard g;
  EXPECT_EQ(g.check_and_accept(1, 100, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check_and_accept(1, 100, kNow, kNow), DecodeStatus::kReplayed);
  EXPECT_EQ(g.check_and_accept(1, 101, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check_and_accept(1, 105, kNow, kNow), DecodeStatus::kOk);          // gaps are fine (losses)
  EXPECT_EQ(g.check_and_accept(1, 103, kNow, kNow), DecodeStatus::kOutOfOrder);  // never seen, but late
  EXPECT_EQ(g.check_and_accept(1, 101, kNow, kNow), DecodeStatus::kReplayed);
  EXPECT_EQ(g.check_and_accept(1, 100, kNow, kNow), DecodeStatus::kReplayed);
  // Another sender has its own numbers.
  EXPECT_EQ(g.check_and_accept(2, 1, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check_and_accept(2, 1, kNow, kNow), DecodeStatus::kReplayed);
  EXPECT_EQ(g.sender_count(), 2u);
}

TEST(ReplayGuard, RemembersAWindowOfSeenNumbers) {
  ReplayGuard g;
  for (std::uint64_t s = 1; s <= 200; s += 2) ASSERT_EQ(g.check_and_accept(9, s, kNow, kNow), DecodeStatus::kOk);
  // Newest is 199. Within the window: odd were seen, even were not.
  for (std::uint64_t s = 199 - ReplayGuard::kWindow; s < 199; ++s) {
    EXPECT_EQ(g.check(9, s, kNow, kNow), s % 2 ? DecodeStatus::kReplayed : DecodeStatus::kOutOfOrder) << s;
  }
  // Older than the window: cannot tell, and it is late anyway.
  EXPECT_EQ(g.check(9, 199 - ReplayGuard::kWindow - 1, kNow, kNow), DecodeStatus::kOutOfOrder);
  EXPECT_EQ(g.check(9, 1, kNow, kNow), DecodeStatus::kOutOfOrder);
  // A jump wider than the window forgets everything below.
  EXPECT_EQ(g.check_and_accept(9, 1000, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check(9, 999, kNow, kNow), DecodeStatus::kOutOfOrder);
  EXPECT_EQ(g.check(9, 1000, kNow, kNow), DecodeStatus::kReplayed);
  // A jump of exactly the window keeps the previous newest at its edge.
  EXPECT_EQ(g.check_and_accept(9, 1000 + ReplayGuard::kWindow, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check(9, 1000, kNow, kNow), DecodeStatus::kReplayed);
  EXPECT_EQ(g.check(9, 1001, kNow, kNow), DecodeStatus::kOutOfOrder);
}

TEST(ReplayGuard, CheckAloneChangesNothing) {
  ReplayGuard g;
  EXPECT_EQ(g.check(1, 5, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check(1, 5, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.sender_count(), 0u);
}

TEST(ReplayGuard, TimestampsOutsideTheWindowAreRefused) {
  ReplayOptions o;
  o.max_age_s = 1.0;
  o.max_lead_s = 0.5;
  ReplayGuard g(o);
  EXPECT_EQ(g.check(1, 1, kNow - 1.0, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check(1, 1, kNow - 1.01, kNow), DecodeStatus::kStaleTimestamp);
  EXPECT_EQ(g.check(1, 1, kNow + 0.5, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check(1, 1, kNow + 0.51, kNow), DecodeStatus::kFutureTimestamp);
  EXPECT_EQ(g.check(1, 1, std::nan(""), kNow), DecodeStatus::kStaleTimestamp);
  EXPECT_EQ(g.check(1, 1, kNow, std::nan("")), DecodeStatus::kStaleTimestamp);
  // A refused timestamp does not use up the sequence number.
  EXPECT_EQ(g.check_and_accept(1, 1, kNow - 5, kNow), DecodeStatus::kStaleTimestamp);
  EXPECT_EQ(g.check_and_accept(1, 1, kNow, kNow), DecodeStatus::kOk);
}

TEST(ReplayGuard, BoundsTheNumberOfSenders) {
  ReplayOptions o;
  o.max_senders = 3;
  ReplayGuard g(o);
  for (std::uint32_t id = 0; id < 3; ++id) EXPECT_EQ(g.check_and_accept(id, 1, kNow, kNow), DecodeStatus::kOk);
  EXPECT_EQ(g.check_and_accept(3, 1, kNow, kNow), DecodeStatus::kTooManySenders);
  EXPECT_EQ(g.check_and_accept(2, 2, kNow, kNow), DecodeStatus::kOk);  // known senders carry on
}

}  // namespace
}  // namespace gnep::vil
