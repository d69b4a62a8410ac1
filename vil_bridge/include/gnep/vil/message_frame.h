#pragma once
// The authenticated frame every wire message travels in (PROTOCOL.md):
//
//   offset size  field
//   0      4     magic "GNVL" (0x47 0x4E 0x56 0x4C)
//   4      1     protocol version (kProtocolVersion)
//   5      1     message type (MessageType)
//   6      2     payload length in bytes (u16)
//   8      4     sender id (u32)
//   12     8     sequence number (u64), increasing per sender
//   20     8     timestamp, seconds since the Unix epoch on the sender's clock (f64)
//   28     n     payload (its layout depends on the type)
//   28+n   32    HMAC-SHA256 tag over bytes [0, 28+n) under the shared key
//
// Integers are unsigned big-endian; f64 is IEEE 754 binary64, its bit pattern
// big-endian.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gnep/vil/auth_key.h"
#include "gnep/vil/decode_status.h"

namespace gnep::vil {

inline constexpr std::uint8_t kFrameMagic[4] = {'G', 'N', 'V', 'L'};
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kFrameHeaderBytes = 28;
// A whole frame stays within one unfragmented UDP datagram on an Ethernet
// path: 1500 (MTU) - 20 (IPv4) - 8 (UDP) = 1472 bytes, and 1452 with IPv6's
// 40-byte header; 1452 - 28 - 32 = 1392.
inline constexpr std::size_t kMaxPayloadBytes = 1392;
inline constexpr std::size_t kMaxFrameBytes = kFrameHeaderBytes + kMaxPayloadBytes + kTagBytes;

enum class MessageType : std::uint8_t {
  kPose = 1,     // car -> bridge: the car's localisation (pose_message.h)
  kCommand = 2,  // bridge -> car: the ego's plan and commands (command_message.h)
};

struct FrameHeader {
  MessageType type = MessageType::kPose;
  std::uint32_t sender_id = 0;
  std::uint64_t sequence = 0;
  double timestamp_s = 0.0;
};

// Header + payload + tag. Throws std::invalid_argument when the payload is
// longer than kMaxPayloadBytes.
std::vector<std::uint8_t> seal_frame(const AuthKey& key, const FrameHeader& header,
                                     const std::vector<std::uint8_t>& payload);

// Says whether a payload length is one the expected message type allows.
using PayloadLengthRule = bool (*)(std::size_t payload_bytes);

struct OpenedFrame {
  FrameHeader header;
  const std::uint8_t* payload = nullptr;  // points into the datagram passed to open_frame
  std::size_t payload_bytes = 0;
};

// The stateless checks, in this order: magic (BadMagic, or Truncated when
// fewer than 4 bytes match it so far), version (UnsupportedVersion), type
// (WrongType), payload length against `rule` (BadLength), total size
// (Truncated / BadLength for trailing bytes), tag (BadTag), timestamp finite
// and positive (InvalidValue). Returns Ok and fills `out` when all pass.
// Never reads outside data[0, size).
DecodeStatus open_frame(const AuthKey& key, const std::uint8_t* data, std::size_t size, MessageType expected,
                        PayloadLengthRule rule, OpenedFrame& out);

// A sender's sequence numbers. They must never repeat under one key, even
// across restarts of the sender: the receiver drops anything not newer than
// what it accepted before. first_sequence_from_clock() is the wall clock in
// microseconds, which exceeds every number a previous run used as long as it
// sent fewer than a million messages per second.
class SequenceCounter {
 public:
  explicit SequenceCounter(std::uint64_t first) : next_(first) {}
  std::uint64_t next() { return next_++; }
  std::uint64_t peek() const { return next_; }

 private:
  std::uint64_t next_;
};

std::uint64_t first_sequence_from_clock();

}  // namespace gnep::vil
