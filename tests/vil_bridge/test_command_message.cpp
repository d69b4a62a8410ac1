#include "gnep/vil/command_message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gnep/test_support/text.h"
#include "gnep/vil/pose_message.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

using testing::kNow;

using test_support::hex;

CommandMessage plan(std::size_t points = 20) {
  CommandMessage c;
  c.sender_id = 7;
  c.sequence = 1;
  c.timestamp_s = kNow - 0.005;
  c.plan_time_s = kNow - 0.05;
  c.pose_sequence = 123456789;
  c.frame = PlanFrame::kRoad;
  c.accel_command_mps2 = 1.25;
  c.lane_command = 1;
  c.lane_change_end = PlanPosition{85.0, 1.0};
  for (std::size_t k = 0; k < points; ++k) {
    const double t = 0.4 * static_cast<double>(k);
    c.trajectory.push_back({t, {50.0 + 14.0 * t, std::min(1.0, 0.25 * t)}, 14.0});
  }
  return c;
}

TEST(CommandMessage, RoundTrip) {
  const auto key = testing::test_key();
  const CommandMessage c = plan();
  const auto bytes = encode_command(key, c);
  EXPECT_EQ(bytes.size(), kFrameHeaderBytes + kCommandFixedPayloadBytes + 20 * kPlanPointBytes + kTagBytes);
  CommandDecoder d(key);
  CommandMessage out;
  ASSERT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kOk);
  EXPECT_EQ(out.sender_id, 7u);
  EXPECT_EQ(out.sequence, 1u);
  EXPECT_EQ(out.timestamp_s, c.timestamp_s);
  EXPECT_EQ(out.plan_time_s, c.plan_time_s);
  EXPECT_EQ(out.pose_sequence, 123456789u);
  EXPECT_FALSE(out.pose_stream_stale);
  EXPECT_EQ(out.frame, PlanFrame::kRoad);
  EXPECT_EQ(out.accel_command_mps2, 1.25);
  EXPECT_EQ(out.lane_command, 1);
  ASSERT_TRUE(out.lane_change_end);
  EXPECT_EQ(out.lane_change_end->s_or_x_m, 85.0);
  EXPECT_EQ(out.lane_change_end->l_or_y, 1.0);
  ASSERT_EQ(out.trajectory.size(), 20u);
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_EQ(out.trajectory[k].time_offset_s, c.trajectory[k].time_offset_s);
    EXPECT_EQ(out.trajectory[k].position.s_or_x_m, c.trajectory[k].position.s_or_x_m);
    EXPECT_EQ(out.trajectory[k].position.l_or_y, c.trajectory[k].position.l_or_y);
    EXPECT_EQ(out.trajectory[k].speed_mps, 14.0);
  }
}

TEST(CommandMessage, MatchesTheExampleInProtocolMd) {
  // PROTOCOL.md, "Example: a command message".
  CommandMessage c;
  c.sender_id = 2;
  c.sequence = 7;
  c.timestamp_s = 1714564800.3;
  c.plan_time_s = 1714564800.2;
  c.pose_sequence = 1000;
  c.frame = PlanFrame::kRoad;
  c.accel_command_mps2 = 0.5;
  c.lane_command = 1;
  c.lane_change_end = PlanPosition{530.0, 1.0};
  c.trajectory = {{0.0, {512.5, 0.0}, 12.0}, {0.4, {517.4, 0.25}, 12.5}};
  const std::string expected =
      "474e564c0102006c0000000200000000"
      "0000000741d98c8bb013333302000102"
      "00000000000003e841d98c8bb00ccccd"
      "3fe00000000000004080900000000000"
      "3ff00000000000000000000000000000"
      "40800400000000000000000000000000"
      "40280000000000003fd999999999999a"
      "40802b33333333333fd0000000000000"
      "40290000000000009ea9acfcd0789517"
      "14daa18e64b2419be54816993baed55c"
      "58f92ce10b6d4856";
  EXPECT_EQ(hex(encode_command(testing::test_key(0), c)), expected);
}

TEST(CommandMessage, StaleFlagNetFrameNoEndPointEmptyPlan) {
  const auto key = testing::test_key();
  CommandMessage c = plan(0);
  c.pose_stream_stale = true;
  c.frame = PlanFrame::kNet;
  c.lane_change_end.reset();
  c.lane_command = 0;
  const auto bytes = encode_command(key, c);
  EXPECT_EQ(bytes.size(), kFrameHeaderBytes + kCommandFixedPayloadBytes + kTagBytes);
  EXPECT_EQ(bytes[28], 0x01);  // flags: stale, no end point
  EXPECT_EQ(bytes[29], 1);     // net frame
  CommandDecoder d(key);
  CommandMessage out;
  ASSERT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kOk);
  EXPECT_TRUE(out.pose_stream_stale);
  EXPECT_EQ(out.frame, PlanFrame::kNet);
  EXPECT_FALSE(out.lane_change_end);
  EXPECT_TRUE(out.trajectory.empty());
}

TEST(CommandMessage, LargestPlanFitsOneDatagram) {
  const auto key = testing::test_key();
  const auto bytes = encode_command(key, plan(kMaxPlanPoints));
  EXPECT_LE(bytes.size(), 1452u);
  CommandMessage too_long = plan(kMaxPlanPoints + 1);
  EXPECT_THROW(encode_command(key, too_long), std::invalid_argument);
  EXPECT_THROW(encode_command_payload(too_long), std::invalid_argument);
}

TEST(CommandMessage, EncoderStampsAndNumbers) {
  const auto key = testing::test_key();
  CommandEncoder e(key, 99, 500);
  CommandDecoder d(key);
  for (int i = 0; i < 3; ++i) {
    CommandMessage out;
    ASSERT_EQ(d.decode(e.encode(plan(), kNow - 0.001 * i), kNow, out), DecodeStatus::kOk);
    EXPECT_EQ(out.sender_id, 99u);
    EXPECT_EQ(out.sequence, 500u + i);
    EXPECT_EQ(out.timestamp_s, kNow - 0.001 * i);
  }
  CommandMessage bad = plan();
  bad.lane_command = 16;
  EXPECT_THROW(e.encode(bad, kNow), std::invalid_argument);
  EXPECT_EQ(e.next_sequence(), 503u);
}

TEST(CommandMessage, ProblemsNameTheField) {
  auto problem = [](auto change) {
    CommandMessage c = plan();
    change(c);
    return command_problem(c);
  };
  EXPECT_EQ(command_problem(plan()), "");
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) { c.accel_command_mps2 = NAN; }), "accel_command_mps2"));
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) { c.lane_command = -1; }), "lane_command"));
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) { c.plan_time_s = INFINITY; }), "plan_time_s"));
  EXPECT_TRUE(
      testing::contains(problem([](CommandMessage& c) { c.lane_change_end->l_or_y = 20; }), "lane_change_end.l_lanes"));
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) { c.trajectory[3].time_offset_s = 0.4; }),
                                "trajectory[3].time_offset_s"));
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) { c.trajectory[5].speed_mps = -200; }),
                                "trajectory[5].speed_mps"));
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) { c.trajectory[0].time_offset_s = -0.1; }),
                                "trajectory[0].time_offset_s"));
  EXPECT_TRUE(testing::contains(problem([](CommandMessage& c) {
                                  c.frame = PlanFrame::kNet;
                                  c.trajectory[2].position.l_or_y = NAN;
                                }),
                                "trajectory[2].y_m"));
}

std::vector<std::uint8_t> authentic(const CommandMessage& c) {
  FrameHeader h{MessageType::kCommand, c.sender_id, c.sequence, c.timestamp_s};
  return seal_frame(testing::test_key(), h, encode_command_payload(c));
}

TEST(CommandMessage, AuthenticButInvalidValues) {
  CommandDecoder d(testing::test_key());
  CommandMessage out;
  std::uint64_t sequence = 10;
  auto check = [&](auto change) {
    CommandMessage c = plan();
    c.sequence = sequence++;
    change(c);
    return d.decode(authentic(c), kNow, out);
  };
  EXPECT_EQ(check([](CommandMessage& c) { c.accel_command_mps2 = NAN; }), DecodeStatus::kInvalidValue);
  EXPECT_EQ(check([](CommandMessage& c) { c.lane_command = 200; }), DecodeStatus::kInvalidValue);
  EXPECT_EQ(check([](CommandMessage& c) { c.trajectory[4].time_offset_s = 0.0; }), DecodeStatus::kInvalidValue);
  EXPECT_EQ(check([](CommandMessage& c) { c.trajectory[1].position.s_or_x_m = INFINITY; }),
            DecodeStatus::kInvalidValue);
  EXPECT_EQ(check([](CommandMessage& c) { c.frame = static_cast<PlanFrame>(3); }), DecodeStatus::kInvalidValue);
  EXPECT_EQ(d.counters().count(DecodeStatus::kInvalidValue), 5u);
  // A point count that disagrees with the payload length.
  CommandMessage c = plan(4);
  c.sequence = sequence++;
  auto payload = encode_command_payload(c);
  payload[3] = 5;
  FrameHeader h{MessageType::kCommand, c.sender_id, c.sequence, c.timestamp_s};
  EXPECT_EQ(d.decode(seal_frame(testing::test_key(), h, payload), kNow, out), DecodeStatus::kBadLength);
  // Reserved flag bits.
  payload[3] = 4;
  payload[0] |= 0x40;
  EXPECT_EQ(d.decode(seal_frame(testing::test_key(), h, payload), kNow, out), DecodeStatus::kInvalidValue);
  EXPECT_EQ(d.counters().accepted(), 0u);
}

TEST(CommandMessage, DamagedPacketsAreCountedUnderTheRightReason) {
  const auto key = testing::test_key();
  const auto bytes = encode_command(key, plan(3));
  CommandDecoder d(key);
  CommandMessage out;
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_EQ(d.decode(bytes.data(), n, kNow, out), DecodeStatus::kTruncated);
  EXPECT_EQ(d.counters().count(DecodeStatus::kTruncated), bytes.size());
  // Every bit of the signed part and the tag: past the header's first 8 bytes
  // all are BadTag. The length bytes: BadLength unless the flip makes another
  // allowed length (44 + 32 k, k <= 40), which then does not match the size.
  std::uint64_t bad_tag = 0;
  for (std::size_t byte = 8; byte < bytes.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto f = bytes;
      f[byte] ^= static_cast<std::uint8_t>(1u << bit);
      ASSERT_EQ(d.decode(f, kNow, out), DecodeStatus::kBadTag) << byte << ":" << bit;
      ++bad_tag;
    }
  }
  for (std::size_t byte = 6; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto f = bytes;
      f[byte] ^= static_cast<std::uint8_t>(1u << bit);
      const std::size_t length = (std::size_t{f[6]} << 8) | f[7];
      const bool allowed = length >= 44 && (length - 44) % 32 == 0 && (length - 44) / 32 <= kMaxPlanPoints;
      const DecodeStatus want = !allowed ? DecodeStatus::kBadLength
                                         : (length > 44 + 3 * 32 ? DecodeStatus::kTruncated : DecodeStatus::kBadLength);
      EXPECT_EQ(d.decode(f, kNow, out), want) << byte << ":" << bit << " length " << length;
    }
  }
  EXPECT_EQ(d.counters().count(DecodeStatus::kBadTag), bad_tag);
  // Replays and the wrong key.
  EXPECT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kOk);
  EXPECT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kReplayed);
  CommandDecoder other(testing::test_key(9));
  EXPECT_EQ(other.decode(bytes, kNow, out), DecodeStatus::kBadTag);
  // A pose is the wrong type for the car's decoder.
  PoseMeasurement p;
  p.time_s = kNow;
  p.net = {1, 2};
  EXPECT_EQ(d.decode(encode_pose(key, PoseMessage{1, 1, p}), kNow, out), DecodeStatus::kWrongType);
}

TEST(CommandMessage, RandomBytesNeverPass) {
  CommandDecoder d(testing::test_key());
  std::mt19937 rng(99);
  for (int i = 0; i < 5000; ++i) {
    std::vector<std::uint8_t> packet(rng() % 1500);
    for (auto& b : packet) b = static_cast<std::uint8_t>(rng());
    if (i % 2 && packet.size() >= 8) {
      const std::size_t points = rng() % (kMaxPlanPoints + 1);
      const std::size_t length = kCommandFixedPayloadBytes + points * kPlanPointBytes;
      packet.resize(kFrameHeaderBytes + length + kTagBytes);
      const std::uint8_t head[8] = {'G',
                                    'N',
                                    'V',
                                    'L',
                                    kProtocolVersion,
                                    2,
                                    static_cast<std::uint8_t>(length >> 8),
                                    static_cast<std::uint8_t>(length)};
      std::copy(head, head + 8, packet.begin());
      CommandMessage out;
      ASSERT_EQ(d.decode(packet, kNow, out), DecodeStatus::kBadTag);
    } else {
      CommandMessage out;
      ASSERT_NE(d.decode(packet, kNow, out), DecodeStatus::kOk);
    }
  }
  EXPECT_EQ(d.counters().total(), 5000u);
  EXPECT_EQ(d.counters().accepted(), 0u);
}

}  // namespace
}  // namespace gnep::vil
