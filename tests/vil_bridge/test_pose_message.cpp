#include "gnep/vil/pose_message.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "gnep/test_support/text.h"
#include "gnep/vil/command_message.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

using testing::kNow;

PoseMeasurement net_pose(double time_s = kNow - 0.02) {
  PoseMeasurement p;
  p.time_s = time_s;
  p.frame = PositionFrame::kNet;
  p.net = {123.456, -7.5};
  p.heading_rad = 0.25;
  p.speed_mps = 12.5;
  p.accel_mps2 = -0.75;
  return p;
}

PoseMessage message(std::uint64_t sequence, PoseMeasurement pose = net_pose()) {
  PoseMessage m;
  m.sender_id = 42;
  m.sequence = sequence;
  m.pose = pose;
  return m;
}

using test_support::hex;

// An authentic frame around any payload (values unchecked).
std::vector<std::uint8_t> authentic(const PoseMeasurement& pose, std::uint64_t sequence = 1) {
  FrameHeader h;
  h.type = MessageType::kPose;
  h.sender_id = 42;
  h.sequence = sequence;
  h.timestamp_s = kNow - 0.01;
  return seal_frame(testing::test_key(), h, encode_pose_payload(pose));
}

TEST(PoseMessage, RoundTripNetFrame) {
  const auto key = testing::test_key();
  const auto bytes = encode_pose(key, message(1000));
  EXPECT_EQ(bytes.size(), kPoseFrameBytes);
  EXPECT_EQ(bytes.size(), 102u);
  PoseDecoder d(key);
  PoseMessage out;
  ASSERT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kOk);
  EXPECT_EQ(out.sender_id, 42u);
  EXPECT_EQ(out.sequence, 1000u);
  EXPECT_EQ(out.pose.time_s, kNow - 0.02);
  EXPECT_EQ(out.pose.frame, PositionFrame::kNet);
  EXPECT_EQ(out.pose.net.x_m, 123.456);
  EXPECT_EQ(out.pose.net.y_m, -7.5);
  EXPECT_EQ(out.pose.heading_rad, 0.25);
  EXPECT_EQ(out.pose.speed_mps, 12.5);
  EXPECT_EQ(out.pose.accel_mps2, -0.75);
  EXPECT_EQ(d.counters().accepted(), 1u);
}

TEST(PoseMessage, RoundTripGeodeticWithoutOptionalFields) {
  const auto key = testing::test_key();
  PoseMeasurement p;
  p.time_s = kNow;
  p.frame = PositionFrame::kGeodetic;
  p.geo = {34.7951234567, -82.3101234567};
  const auto bytes = encode_pose(key, message(5, p));
  EXPECT_EQ(bytes[28], 0);  // frame: geodetic
  EXPECT_EQ(bytes[29], 0);  // no optional fields
  PoseDecoder d(key);
  PoseMessage out;
  ASSERT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kOk);
  EXPECT_EQ(out.pose.frame, PositionFrame::kGeodetic);
  EXPECT_EQ(out.pose.geo.lat_deg, 34.7951234567);
  EXPECT_EQ(out.pose.geo.lon_deg, -82.3101234567);
  EXPECT_FALSE(out.pose.heading_rad);
  EXPECT_FALSE(out.pose.speed_mps);
  EXPECT_FALSE(out.pose.accel_mps2);
}

TEST(PoseMessage, MatchesTheExampleInProtocolMd) {
  // PROTOCOL.md, "Example: a pose message": key 00 01 ... 1f, sender 1,
  // sequence 1000, time 1714564800.25 s, net frame (512.5, -1.75), heading 0,
  // 12 m/s, -0.5 m/s^2. Its tag was checked with Python's hmac module.
  PoseMessage m;
  m.sender_id = 1;
  m.sequence = 1000;
  m.pose.time_s = 1714564800.25;
  m.pose.frame = PositionFrame::kNet;
  m.pose.net = {512.5, -1.75};
  m.pose.heading_rad = 0.0;
  m.pose.speed_mps = 12.0;
  m.pose.accel_mps2 = -0.5;
  const std::string expected =
      "474e564c0101002a0000000100000000"
      "000003e841d98c8bb010000001074080"
      "040000000000bffc0000000000000000"
      "0000000000004028000000000000bfe0"
      "0000000000001f03251b3a8f3cb14ef1"
      "6b082b77ad6dab03290c74d7872a4063"
      "ec30b01596cf";
  EXPECT_EQ(hex(encode_pose(testing::test_key(0), m)), expected);
}

TEST(PoseMessage, EncoderRefusesInvalidValues) {
  const auto key = testing::test_key();
  PoseMeasurement p = net_pose();
  p.speed_mps = std::nan("");
  try {
    encode_pose(key, message(1, p));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(testing::contains(e.what(), "speed_mps")) << e.what();
  }
  PoseEncoder encoder(key, 3, 10);
  EXPECT_THROW(encoder.encode(p), std::invalid_argument);
  EXPECT_EQ(encoder.next_sequence(), 10u);  // a refused pose uses up no number
}

TEST(PoseMessage, EncoderNumbersItsMessages) {
  const auto key = testing::test_key();
  PoseEncoder encoder(key, 3, 10);
  PoseDecoder d(key);
  for (int i = 0; i < 5; ++i) {
    PoseMessage out;
    ASSERT_EQ(d.decode(encoder.encode(net_pose()), kNow, out), DecodeStatus::kOk);
    EXPECT_EQ(out.sequence, 10u + i);
    EXPECT_EQ(out.sender_id, 3u);
  }
}

TEST(PoseMessage, TruncatedAtEveryLength) {
  const auto key = testing::test_key();
  const auto bytes = encode_pose(key, message(1));
  PoseDecoder d(key);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    PoseMessage out;
    EXPECT_EQ(d.decode(bytes.data(), n, kNow, out), DecodeStatus::kTruncated) << n;
  }
  EXPECT_EQ(d.counters().count(DecodeStatus::kTruncated), bytes.size());
  EXPECT_EQ(d.counters().total(), bytes.size());
  // The whole message still goes through afterwards.
  PoseMessage out;
  EXPECT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kOk);
}

TEST(PoseMessage, EveryFlippedBitIsCaughtUnderItsReason) {
  const auto key = testing::test_key();
  const auto bytes = encode_pose(key, message(1));
  PoseDecoder d(key);
  std::array<std::uint64_t, kDecodeStatusCount> expected{};
  for (std::size_t byte = 0; byte < bytes.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto flipped = bytes;
      flipped[byte] ^= static_cast<std::uint8_t>(1u << bit);
      DecodeStatus want = DecodeStatus::kBadTag;
      if (byte < 4)
        want = DecodeStatus::kBadMagic;
      else if (byte == 4)
        want = DecodeStatus::kUnsupportedVersion;
      else if (byte == 5)
        want = DecodeStatus::kWrongType;
      else if (byte < 8)
        want = DecodeStatus::kBadLength;  // a pose payload is exactly 42 bytes
      ++expected[static_cast<std::size_t>(want)];
      PoseMessage out;
      EXPECT_EQ(d.decode(flipped, kNow, out), want) << "byte " << byte << " bit " << bit;
    }
  }
  for (std::size_t i = 0; i < kDecodeStatusCount; ++i) {
    EXPECT_EQ(d.counters().count(static_cast<DecodeStatus>(i)), expected[i]) << to_string(static_cast<DecodeStatus>(i));
  }
  EXPECT_EQ(d.counters().accepted(), 0u);
  EXPECT_EQ(d.counters().count(DecodeStatus::kBadTag), (bytes.size() - 8) * 8);
}

TEST(PoseMessage, RandomBytesNeverPassAndAreAllCounted) {
  const auto key = testing::test_key();
  PoseDecoder d(key);
  std::mt19937 rng(20240501);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 300);
  constexpr int kPackets = 5000;
  int with_header = 0;
  for (int i = 0; i < kPackets; ++i) {
    std::vector<std::uint8_t> packet(static_cast<std::size_t>(length(rng)));
    for (auto& b : packet) b = static_cast<std::uint8_t>(byte(rng));
    // Every second packet gets a well-formed header so that it reaches the tag check.
    if (i % 2 == 1) {
      packet.resize(kPoseFrameBytes);
      const std::uint8_t head[8] = {'G', 'N', 'V', 'L', kProtocolVersion, 1, 0, kPosePayloadBytes};
      std::copy(head, head + 8, packet.begin());
      ++with_header;
    }
    PoseMessage out;
    const DecodeStatus s = d.decode(packet, kNow, out);
    ASSERT_NE(s, DecodeStatus::kOk) << i;
    if (i % 2 == 1) {
      EXPECT_EQ(s, DecodeStatus::kBadTag) << i;
    }
  }
  const DropCounters& c = d.counters();
  EXPECT_EQ(c.total(), static_cast<std::uint64_t>(kPackets));
  EXPECT_EQ(c.count(DecodeStatus::kBadTag), static_cast<std::uint64_t>(with_header));
  // Random first bytes are almost never "GNVL".
  EXPECT_GE(c.count(DecodeStatus::kBadMagic) + c.count(DecodeStatus::kTruncated),
            static_cast<std::uint64_t>(kPackets - with_header));
}

TEST(PoseMessage, WrongKeyIsBadTag) {
  const auto bytes = encode_pose(testing::test_key(1), message(1));
  PoseDecoder d(testing::test_key(2));
  PoseMessage out;
  EXPECT_EQ(d.decode(bytes, kNow, out), DecodeStatus::kBadTag);
  EXPECT_EQ(d.counters().count(DecodeStatus::kBadTag), 1u);
}

TEST(PoseMessage, ReplayedAndOutOfOrderPackets) {
  const auto key = testing::test_key();
  PoseDecoder d(key);
  PoseMessage out;
  const auto p10 = encode_pose(key, message(10));
  const auto p9 = encode_pose(key, message(9));
  const auto p11 = encode_pose(key, message(11));
  EXPECT_EQ(d.decode(p10, kNow, out), DecodeStatus::kOk);
  EXPECT_EQ(d.decode(p10, kNow, out), DecodeStatus::kReplayed);
  EXPECT_EQ(d.decode(p9, kNow, out), DecodeStatus::kOutOfOrder);
  EXPECT_EQ(d.decode(p11, kNow, out), DecodeStatus::kOk);
  EXPECT_EQ(d.decode(p10, kNow, out), DecodeStatus::kReplayed);
  EXPECT_EQ(d.decode(p11, kNow, out), DecodeStatus::kReplayed);
  EXPECT_EQ(d.counters().accepted(), 2u);
  EXPECT_EQ(d.counters().count(DecodeStatus::kReplayed), 3u);
  EXPECT_EQ(d.counters().count(DecodeStatus::kOutOfOrder), 1u);
  EXPECT_EQ(out.sequence, 11u);  // `out` kept the last accepted message
}

TEST(PoseMessage, StaleAndFutureTimestamps) {
  const auto key = testing::test_key();
  PoseDecoder d(key);  // default window: 1 s old, 0.5 s ahead
  PoseMessage out;
  EXPECT_EQ(d.decode(encode_pose(key, message(1, net_pose(kNow - 1.5))), kNow, out), DecodeStatus::kStaleTimestamp);
  EXPECT_EQ(d.decode(encode_pose(key, message(2, net_pose(kNow + 0.7))), kNow, out), DecodeStatus::kFutureTimestamp);
  EXPECT_EQ(d.decode(encode_pose(key, message(3, net_pose(kNow - 0.9))), kNow, out), DecodeStatus::kOk);
}

TEST(PoseMessage, AuthenticButInvalidValues) {
  const auto key = testing::test_key();
  PoseDecoder d(key);
  PoseMessage out;
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  std::vector<PoseMeasurement> bad;
  PoseMeasurement p = net_pose();
  p.net.x_m = nan;
  bad.push_back(p);
  p = net_pose();
  p.net.y_m = 2e7;
  bad.push_back(p);
  p = net_pose();
  p.heading_rad = inf;
  bad.push_back(p);
  p = net_pose();
  p.speed_mps = 150.0;
  bad.push_back(p);
  p = net_pose();
  p.accel_mps2 = -inf;
  bad.push_back(p);
  p = net_pose();
  p.frame = PositionFrame::kGeodetic;
  p.geo = {91.0, 0.0};
  bad.push_back(p);
  p.geo = {45.0, -180.5};
  bad.push_back(p);
  std::uint64_t sequence = 100;
  for (const auto& pose : bad) {
    EXPECT_EQ(d.decode(authentic(pose, sequence++), kNow, out), DecodeStatus::kInvalidValue) << pose_problem(pose);
  }
  // Reserved bits and an unknown frame.
  auto reserved = encode_pose_payload(net_pose());
  reserved[1] |= 0x80;
  FrameHeader h{MessageType::kPose, 42, sequence++, kNow};
  EXPECT_EQ(d.decode(seal_frame(key, h, reserved), kNow, out), DecodeStatus::kInvalidValue);
  auto frame = encode_pose_payload(net_pose());
  frame[0] = 7;
  h.sequence = sequence++;
  EXPECT_EQ(d.decode(seal_frame(key, h, frame), kNow, out), DecodeStatus::kInvalidValue);
  EXPECT_EQ(d.counters().count(DecodeStatus::kInvalidValue), bad.size() + 2);
  // Absent fields are not checked: NaN in an absent speed is ignored.
  p = net_pose();
  auto absent = encode_pose_payload(p);
  p.speed_mps.reset();
  absent = encode_pose_payload(p);
  const double nan_bits = nan;
  std::uint64_t bits;
  std::memcpy(&bits, &nan_bits, 8);
  for (int i = 0; i < 8; ++i) absent[26 + i] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  h.sequence = 1;
  EXPECT_EQ(d.decode(seal_frame(key, h, absent), kNow, out), DecodeStatus::kOk);
  EXPECT_FALSE(out.pose.speed_mps);
}

TEST(PoseMessage, InvalidPacketsDoNotAdvanceTheSequence) {
  const auto key = testing::test_key();
  PoseDecoder d(key);
  PoseMessage out;
  PoseMeasurement bad = net_pose();
  bad.net.x_m = std::nan("");
  EXPECT_EQ(d.decode(authentic(bad, 1000), kNow, out), DecodeStatus::kInvalidValue);
  EXPECT_EQ(d.decode(encode_pose(key, message(999, net_pose(kNow + 5))), kNow, out), DecodeStatus::kFutureTimestamp);
  EXPECT_EQ(d.decode(encode_pose(key, message(50)), kNow, out), DecodeStatus::kOk);
}

TEST(PoseMessage, ACommandIsTheWrongType) {
  const auto key = testing::test_key();
  CommandMessage c;
  c.timestamp_s = kNow;
  c.plan_time_s = kNow;
  PoseDecoder d(key);
  PoseMessage out;
  EXPECT_EQ(d.decode(encode_command(key, c), kNow, out), DecodeStatus::kWrongType);
}

TEST(PoseMessage, MixedFuzzNeverCrashesAndNothingBadPasses) {
  // Mutations of valid messages: random flips of 1-8 bits, cuts, extensions,
  // splices of two messages; every one is either the untouched message (which
  // then counts as Ok or Replayed) or counted as a drop.
  const auto key = testing::test_key();
  PoseDecoder d(key);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> kind(0, 3);
  std::vector<std::vector<std::uint8_t>> valid;
  for (std::uint64_t s = 1; s <= 50; ++s) valid.push_back(encode_pose(key, message(s)));
  constexpr int kPackets = 20000;
  int ok = 0;
  for (int i = 0; i < kPackets; ++i) {
    auto packet = valid[static_cast<std::size_t>(rng() % valid.size())];
    switch (kind(rng)) {
      case 0: {
        const int flips = 1 + static_cast<int>(rng() % 8);
        for (int f = 0; f < flips; ++f) packet[rng() % packet.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      }
      case 1:
        packet.resize(rng() % packet.size());
        break;
      case 2:
        packet.resize(packet.size() + 1 + rng() % 64, static_cast<std::uint8_t>(rng()));
        break;
      case 3: {
        const auto& other = valid[static_cast<std::size_t>(rng() % valid.size())];
        const std::size_t cut = rng() % packet.size();
        std::copy(other.begin() + static_cast<long>(cut), other.end(), packet.begin() + static_cast<long>(cut));
        break;
      }
    }
    PoseMessage out;
    const DecodeStatus s = d.decode(packet, kNow, out);
    if (s == DecodeStatus::kOk) {
      ++ok;
      // Only an unmodified message can pass.
      EXPECT_TRUE(std::find(valid.begin(), valid.end(), packet) != valid.end());
    }
  }
  EXPECT_EQ(d.counters().total(), static_cast<std::uint64_t>(kPackets));
  EXPECT_EQ(d.counters().accepted(), static_cast<std::uint64_t>(ok));
  EXPECT_LE(ok, 50);
}

}  // namespace
}  // namespace gnep::vil
