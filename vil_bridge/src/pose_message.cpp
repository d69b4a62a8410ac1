#include "gnep/vil/pose_message.h"

#include <stdexcept>

#include "gnep/vil/byte_order.h"

namespace gnep::vil {
namespace {

constexpr std::uint8_t kHasHeading = 1u << 0;
constexpr std::uint8_t kHasSpeed = 1u << 1;
constexpr std::uint8_t kHasAccel = 1u << 2;
constexpr std::uint8_t kKnownFieldBits = kHasHeading | kHasSpeed | kHasAccel;

bool pose_payload_length(std::size_t bytes) { return bytes == kPosePayloadBytes; }

// DecodeStatus::kInvalidValue when the payload's bytes do not make a valid pose.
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
  FrameHeader header;
  header.type = MessageType::kPose;
  header.sender_id = message.sender_id;
  header.sequence = message.sequence;
  header.timestamp_s = message.pose.time_s;
  return seal_frame(key, header, encode_pose_payload(message.pose));
}

PoseEncoder::PoseEncoder(AuthKey key, std::uint32_t sender_id, std::uint64_t first_sequence)
    : key_(std::move(key)), sender_id_(sender_id), sequence_(first_sequence) {}

std::vector<std::uint8_t> PoseEncoder::encode(const PoseMeasurement& pose) {
  PoseMessage message;
  message.sender_id = sender_id_;
  message.sequence = sequence_.peek();
  message.pose = pose;
  std::vector<std::uint8_t> bytes = encode_pose(key_, message);  // throws before using up a number
  sequence_.next();
  return bytes;
}

PoseDecoder::PoseDecoder(AuthKey key, ReplayOptions options) : key_(std::move(key)), guard_(options) {}

DecodeStatus PoseDecoder::decode(const std::uint8_t* data, std::size_t size, double receiver_now_s,
                                 PoseMessage& out) {
  DecodeStatus status = DecodeStatus::kOk;
  OpenedFrame frame;
  PoseMeasurement pose;
  status = open_frame(key_, data, size, MessageType::kPose, &pose_payload_length, frame);
  if (status == DecodeStatus::kOk &&
      !parse_pose_payload(frame.payload, frame.payload_bytes, frame.header.timestamp_s, pose)) {
    status = DecodeStatus::kInvalidValue;
  }
  if (status == DecodeStatus::kOk) {
    status = guard_.check_and_accept(frame.header.sender_id, frame.header.sequence, frame.header.timestamp_s,
                                     receiver_now_s);
  }
  counters_.record(status);
  if (status == DecodeStatus::kOk) {
    out.sender_id = frame.header.sender_id;
    out.sequence = frame.header.sequence;
    out.pose = pose;
  }
  return status;
}

}  // namespace gnep::vil
