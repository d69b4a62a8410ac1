#include "gnep/vil/message_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gnep/vil/byte_order.h"
#include "gnep/vil/vil_clock.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

bool any_length(std::size_t) { return true; }
bool exactly_three(std::size_t n) { return n == 3; }

FrameHeader header(std::uint64_t sequence = 7) {
  FrameHeader h;
  h.type = MessageType::kCommand;
  h.sender_id = 0x01020304;
  h.sequence = sequence;
  h.timestamp_s = 1.7e9;
  return h;
}

TEST(MessageFrame, LayoutIsAsDocumented) {
  const auto key = testing::test_key();
  const std::vector<std::uint8_t> payload = {0xaa, 0xbb, 0xcc};
  const auto frame = seal_frame(key, header(0x1112131415161718ULL), payload);
  ASSERT_EQ(frame.size(), kFrameHeaderBytes + 3 + kTagBytes);
  EXPECT_EQ(std::string(frame.begin(), frame.begin() + 4), "GNVL");
  EXPECT_EQ(frame[4], kProtocolVersion);
  EXPECT_EQ(frame[5], 2);  // Command
  EXPECT_EQ(frame[6], 0);
  EXPECT_EQ(frame[7], 3);
  EXPECT_EQ(frame[8], 0x01);
  EXPECT_EQ(frame[11], 0x04);
  EXPECT_EQ(frame[12], 0x11);
  EXPECT_EQ(frame[19], 0x18);
  ByteReader r(frame.data() + 20, 8);
  double t;
  ASSERT_TRUE(r.f64(t));
  EXPECT_EQ(t, 1.7e9);
  EXPECT_EQ(frame[28], 0xaa);
  EXPECT_EQ(frame[30], 0xcc);
  const AuthTag tag = hmac_sha256(key, frame.data(), kFrameHeaderBytes + 3);
  EXPECT_TRUE(std::equal(tag.begin(), tag.end(), frame.begin() + kFrameHeaderBytes + 3));
}

TEST(MessageFrame, OpensWhatWasSealed) {
  const auto key = testing::test_key();
  const std::vector<std::uint8_t> payload = {1, 2, 3};
  const auto frame = seal_frame(key, header(), payload);
  OpenedFrame opened;
  ASSERT_EQ(open_frame(key, frame.data(), frame.size(), MessageType::kCommand, &exactly_three, opened),
            DecodeStatus::kOk);
  EXPECT_EQ(opened.header.sender_id, 0x01020304u);
  EXPECT_EQ(opened.header.sequence, 7u);
  EXPECT_EQ(opened.header.timestamp_s, 1.7e9);
  ASSERT_EQ(opened.payload_bytes, 3u);
  EXPECT_EQ(opened.payload[2], 3);
}

TEST(MessageFrame, EachStatelessCheckHasItsStatus) {
  const auto key = testing::test_key();
  const auto frame = seal_frame(key, header(), {1, 2, 3});
  OpenedFrame o;
  auto open = [&](const std::vector<std::uint8_t>& bytes, MessageType type = MessageType::kCommand,
                  PayloadLengthRule rule = &exactly_three) {
    return open_frame(key, bytes.data(), bytes.size(), type, rule, o);
  };
  EXPECT_EQ(open(frame, MessageType::kPose), DecodeStatus::kWrongType);
  EXPECT_EQ(open(frame, MessageType::kCommand, &any_length), DecodeStatus::kOk);
  auto longer = frame;
  longer.push_back(0);
  EXPECT_EQ(open(longer), DecodeStatus::kBadLength);
  auto magic = frame;
  magic[0] = 'X';
  EXPECT_EQ(open(magic), DecodeStatus::kBadMagic);
  EXPECT_EQ(open({'X'}), DecodeStatus::kBadMagic);  // wrong from the first byte on
  EXPECT_EQ(open({'G', 'N'}), DecodeStatus::kTruncated);
  auto version = frame;
  version[4] = 2;
  EXPECT_EQ(open(version), DecodeStatus::kUnsupportedVersion);
  auto tag = frame;
  tag.back() ^= 0x80;
  EXPECT_EQ(open(tag), DecodeStatus::kBadTag);
  EXPECT_EQ(open_frame(testing::test_key(1), frame.data(), frame.size(), MessageType::kCommand, &exactly_three, o),
            DecodeStatus::kBadTag);
  EXPECT_EQ(open_frame(key, nullptr, 100, MessageType::kCommand, &exactly_three, o), DecodeStatus::kTruncated);
  // A declared length beyond the maximum is refused before anything else.
  auto huge = frame;
  huge[6] = 0xff;
  huge[7] = 0xff;
  EXPECT_EQ(open(huge, MessageType::kCommand, &any_length), DecodeStatus::kBadLength);
}

TEST(MessageFrame, EveryPrefixIsTruncated) {
  const auto key = testing::test_key();
  const auto frame = seal_frame(key, header(), {1, 2, 3});
  OpenedFrame o;
  for (std::size_t n = 0; n < frame.size(); ++n) {
    EXPECT_EQ(open_frame(key, frame.data(), n, MessageType::kCommand, &exactly_three, o), DecodeStatus::kTruncated)
        << n << " bytes";
  }
}

TEST(MessageFrame, AuthenticTimestampMustBeFiniteAndPositive) {
  const auto key = testing::test_key();
  for (double t : {std::nan(""), std::numeric_limits<double>::infinity(), 0.0, -5.0}) {
    FrameHeader h = header();
    h.timestamp_s = t;
    const auto frame = seal_frame(key, h, {1, 2, 3});
    OpenedFrame o;
    EXPECT_EQ(open_frame(key, frame.data(), frame.size(), MessageType::kCommand, &exactly_three, o),
              DecodeStatus::kInvalidValue)
        << t;
  }
}

TEST(MessageFrame, OversizedPayloadIsRefusedBySender) {
  EXPECT_THROW(seal_frame(testing::test_key(), header(), std::vector<std::uint8_t>(kMaxPayloadBytes + 1)),
               std::invalid_argument);
  EXPECT_EQ(seal_frame(testing::test_key(), header(), std::vector<std::uint8_t>(kMaxPayloadBytes)).size(),
            kMaxFrameBytes);
  EXPECT_LE(kMaxFrameBytes, 1452u);  // one unfragmented datagram, IPv6 too
}

TEST(MessageFrame, SequenceCounterCountsUpFromTheClock) {
  SequenceCounter c(5);
  EXPECT_EQ(c.peek(), 5u);
  EXPECT_EQ(c.next(), 5u);
  EXPECT_EQ(c.next(), 6u);
  EXPECT_EQ(c.peek(), 7u);
  const double now_us = wall_clock_s() * 1e6;
  EXPECT_NEAR(static_cast<double>(first_sequence_from_clock()), now_us, 5e6);
}

}  // namespace
}  // namespace gnep::vil
