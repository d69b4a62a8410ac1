#include "gnep/vil/replay_guard.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gnep::vil {
namespace {

constexpr double kNow = 1.7e9;

TEST(ReplayGuard, SequenceNumbersMustIncreasePerSender) {
  ReplayGuard g;
  EXPECT_EQ(g.check_and_accept(1, 100, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check_and_accept(1, 100, kNow, kNow), DecodeStatus::Replayed);
  EXPECT_EQ(g.check_and_accept(1, 101, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check_and_accept(1, 105, kNow, kNow), DecodeStatus::Ok);  // gaps are fine (losses)
  EXPECT_EQ(g.check_and_accept(1, 103, kNow, kNow), DecodeStatus::OutOfOrder);  // never seen, but late
  EXPECT_EQ(g.check_and_accept(1, 101, kNow, kNow), DecodeStatus::Replayed);
  EXPECT_EQ(g.check_and_accept(1, 100, kNow, kNow), DecodeStatus::Replayed);
  // Another sender has its own numbers.
  EXPECT_EQ(g.check_and_accept(2, 1, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check_and_accept(2, 1, kNow, kNow), DecodeStatus::Replayed);
  EXPECT_EQ(g.sender_count(), 2u);
}

TEST(ReplayGuard, RemembersAWindowOfSeenNumbers) {
  ReplayGuard g;
  for (std::uint64_t s = 1; s <= 200; s += 2) ASSERT_EQ(g.check_and_accept(9, s, kNow, kNow), DecodeStatus::Ok);
  // Newest is 199. Within the window: odd were seen, even were not.
  for (std::uint64_t s = 199 - ReplayGuard::kWindow; s < 199; ++s) {
    EXPECT_EQ(g.check(9, s, kNow, kNow), s % 2 ? DecodeStatus::Replayed : DecodeStatus::OutOfOrder) << s;
  }
  // Older than the window: cannot tell, and it is late anyway.
  EXPECT_EQ(g.check(9, 199 - ReplayGuard::kWindow - 1, kNow, kNow), DecodeStatus::OutOfOrder);
  EXPECT_EQ(g.check(9, 1, kNow, kNow), DecodeStatus::OutOfOrder);
  // A jump wider than the window forgets everything below.
  EXPECT_EQ(g.check_and_accept(9, 1000, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check(9, 999, kNow, kNow), DecodeStatus::OutOfOrder);
  EXPECT_EQ(g.check(9, 1000, kNow, kNow), DecodeStatus::Replayed);
  // A jump of exactly the window keeps the previous newest at its edge.
  EXPECT_EQ(g.check_and_accept(9, 1000 + ReplayGuard::kWindow, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check(9, 1000, kNow, kNow), DecodeStatus::Replayed);
  EXPECT_EQ(g.check(9, 1001, kNow, kNow), DecodeStatus::OutOfOrder);
}

TEST(ReplayGuard, CheckAloneChangesNothing) {
  ReplayGuard g;
  EXPECT_EQ(g.check(1, 5, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check(1, 5, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.sender_count(), 0u);
}

TEST(ReplayGuard, TimestampsOutsideTheWindowAreRefused) {
  ReplayOptions o;
  o.max_age_s = 1.0;
  o.max_lead_s = 0.5;
  ReplayGuard g(o);
  EXPECT_EQ(g.check(1, 1, kNow - 1.0, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check(1, 1, kNow - 1.01, kNow), DecodeStatus::StaleTimestamp);
  EXPECT_EQ(g.check(1, 1, kNow + 0.5, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check(1, 1, kNow + 0.51, kNow), DecodeStatus::FutureTimestamp);
  EXPECT_EQ(g.check(1, 1, std::nan(""), kNow), DecodeStatus::StaleTimestamp);
  EXPECT_EQ(g.check(1, 1, kNow, std::nan("")), DecodeStatus::StaleTimestamp);
  // A refused timestamp does not use up the sequence number.
  EXPECT_EQ(g.check_and_accept(1, 1, kNow - 5, kNow), DecodeStatus::StaleTimestamp);
  EXPECT_EQ(g.check_and_accept(1, 1, kNow, kNow), DecodeStatus::Ok);
}

TEST(ReplayGuard, BoundsTheNumberOfSenders) {
  ReplayOptions o;
  o.max_senders = 3;
  ReplayGuard g(o);
  for (std::uint32_t id = 0; id < 3; ++id) EXPECT_EQ(g.check_and_accept(id, 1, kNow, kNow), DecodeStatus::Ok);
  EXPECT_EQ(g.check_and_accept(3, 1, kNow, kNow), DecodeStatus::TooManySenders);
  EXPECT_EQ(g.check_and_accept(2, 2, kNow, kNow), DecodeStatus::Ok);  // known senders carry on
}

}  // namespace
}  // namespace gnep::vil
