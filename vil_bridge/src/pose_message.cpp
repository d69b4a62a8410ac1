#include "gnep/vil/pose_message.h"

#include <stdexcept>

#include "gnep/vil/byte_order.h"

namespace gnep::vil {
namespace {

constexpr std::uint8_t kHasHeading = 1u << 0;
constexpr std::uint8_t kHasSpeed = 1u << 1;
constexpr std::uint8_t kHasAccel = 1u << 2;
constexpr std::uint8_t kKnownFieldBits = kHasHeading | kHasSpeed | kHasAccel;

// False when the payload's bytes do not make a valid pose.
bool parse_pose_payload(const std::uint8_t* data, std::size_t size, double time_s, PoseMeasurement& out) {
  ByteReader r(data, size);
  std::uint8_t frame = 0, fields = 0;
  double a = 0, b = 0, heading = 0, speed = 0, accel = 0;
  if (!(r.u8(frame) && r.u8(fields) && r.f64(a) && r.f64(b) && r.f64(heading) && r.f64(speed) && r.f64(accel))) {
    return false;
  }
  if (frame > static_cast<std::uint8_t>(PositionFrame::kNet) || (fields & ~kKnownFieldBits) != 0) return false;
  PoseMeasurement pose;
  pose.time_s = time_s;
  pose.frame = static_cast<PositionFrame>(frame);
  if (pose.frame == PositionFrame::kGeodetic) {
    pose.geo = {a, b};
  } else {
    pose.net = {a, b};
  }
  if (fields & kHasHeading) pose.heading_rad = heading;
  if (fields & kHasSpeed) pose.speed_mps = speed;
  if (fields & kHasAccel) pose.accel_mps2 = accel;
  if (!pose_problem(pose).empty()) return false;
  out = pose;
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_pose_payload(const PoseMeasurement& pose) {
  ByteWriter w;
  w.u8(static_cast<std::uint8_t>(pose.frame));
  std::uint8_t fields = 0;
  if (pose.heading_rad) fields |= kHasHeading;
  if (pose.speed_mps) fields |= kHasSpeed;
  if (pose.accel_mps2) fields |= kHasAccel;
  w.u8(fields);
  const bool geodetic = pose.frame == PositionFrame::kGeodetic;
  w.f64(geodetic ? pose.geo.lat_deg : pose.net.x_m);
  w.f64(geodetic ? pose.geo.lon_deg : pose.net.y_m);
  w.f64(pose.heading_rad.value_or(0.0));
  w.f64(pose.speed_mps.value_or(0.0));
  w.f64(pose.accel_mps2.value_or(0.0));
  return w.take();
}

std::vector<std::uint8_t> encode_pose(const AuthKey& key, const PoseMessage& message) {
  const std::string problem = pose_problem(message.pose);
  if (!problem.empty()) throw std::invalid_argument("pose message: " + problem);
  const FrameHeader header{MessageType::kPose, message.sender_id, message.sequence, message.pose.time_s};
  return seal_frame(key, header, encode_pose_payload(message.pose));
}

std::vector<std::uint8_t> PoseEncoder::encode(const PoseMeasurement& pose) {
  return seal_next([&](const AuthKey& key, std::uint32_t sender_id, std::uint64_t sequence) {
    return encode_pose(key, PoseMessage{sender_id, sequence, pose});
  });
}

bool PoseWireFormat::payload_length(std::size_t payload_bytes) { return payload_bytes == kPosePayloadBytes; }

DecodeStatus PoseWireFormat::parse(const OpenedFrame& frame, PoseMessage& out) {
  if (!parse_pose_payload(frame.payload, frame.payload_bytes, frame.header.timestamp_s, out.pose)) {
    return DecodeStatus::kInvalidValue;
  }
  out.sender_id = frame.header.sender_id;
  out.sequence = frame.header.sequence;
  return DecodeStatus::kOk;
}

}  // namespace gnep::vil
