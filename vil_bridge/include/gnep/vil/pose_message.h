#pragma once
// The pose message (car -> bridge), message type 1, in the authenticated
// frame of message_frame.h. Payload, 42 bytes (PROTOCOL.md):
//
//   offset size  field
//   0      1     frame: 0 = geodetic (WGS84), 1 = SUMO net x/y
//   1      1     fields present: bit 0 heading, bit 1 speed, bit 2 acceleration;
//                bits 3-7 reserved, zero
//   2      8     latitude (deg) | x (m)
//   10     8     longitude (deg) | y (m)
//   18     8     heading (rad; see pose_measurement.h for the frame's convention)
//   26     8     speed along the heading (m/s)
//   34     8     longitudinal acceleration (m/s^2)
//
// A field whose bit is clear is written as 0 and ignored by the receiver. The
// frame's timestamp is the pose's time (PoseMeasurement::time_s).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gnep/vil/auth_key.h"
#include "gnep/vil/decode_status.h"
#include "gnep/vil/message_frame.h"
#include "gnep/vil/pose_measurement.h"
#include "gnep/vil/replay_guard.h"
#include "gnep/vil/sealed_codec.h"

namespace gnep::vil {

inline constexpr std::size_t kPosePayloadBytes = 42;
inline constexpr std::size_t kPoseFrameBytes = kFrameHeaderBytes + kPosePayloadBytes + kTagBytes;  // 102

struct PoseMessage {
  std::uint32_t sender_id = 0;
  std::uint64_t sequence = 0;
  PoseMeasurement pose;  // pose.time_s travels as the frame's timestamp
};

// The payload bytes alone, without any check of the values (tests use it to
// build authentic messages with invalid values).
std::vector<std::uint8_t> encode_pose_payload(const PoseMeasurement& pose);

// The whole frame. Throws std::invalid_argument naming the field when
// pose_problem(message.pose) is not empty: a sender never puts on the wire
// what every receiver would drop.
std::vector<std::uint8_t> encode_pose(const AuthKey& key, const PoseMessage& message);

// A sender: one sender id, its own sequence numbers.
class PoseEncoder : public SealedSender {
 public:
  using SealedSender::SealedSender;
  // Throws std::invalid_argument like encode_pose.
  std::vector<std::uint8_t> encode(const PoseMeasurement& pose);
};

// How the pose message travels (sealed_codec.h).
struct PoseWireFormat {
  using Message = PoseMessage;
  static constexpr MessageType kType = MessageType::kPose;
  static bool payload_length(std::size_t payload_bytes);
  static DecodeStatus parse(const OpenedFrame& frame, PoseMessage& out);
};

// A receiver: the checks and counters of SealedDecoder.
using PoseDecoder = SealedDecoder<PoseWireFormat>;

}  // namespace gnep::vil
