// Fuzzes PoseDecoder (vil_bridge/include/gnep/vil/pose_message.h): the
// bridge's receiver of the car's UDP poses, which anyone on the network can
// send to.
//
// Input: vil_datagrams.h (the receiver's clock, then raw or sealed
// datagrams), every one given to the same decoder, as a stream is.
//
// Invariants:
//  - decode never throws, and counts every datagram exactly once;
//  - an accepted pose is valid: finite fields within the bounds of
//    pose_measurement.h, the header's sender and sequence, a timestamp
//    inside the replay window;
//  - round trip: encode_pose(decoded) decodes to the same message, and it is
//    the received frame itself wherever the frame carried a field (bytes of
//    absent fields are ignored, so only they may differ);
//  - no (sender, sequence) is accepted twice, and the same datagram given
//    again right away is never accepted.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "fuzz_support.h"
#include "gnep/vil/pose_message.h"
#include "vil_datagrams.h"

namespace gnep::fuzz {
namespace {

using vil::PoseMeasurement;
using vil::PoseMessage;

bool within(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }

void check_valid(const PoseMessage& m, double now_s, const vil::ReplayOptions& replay) {
  const PoseMeasurement& p = m.pose;
  require(std::isfinite(p.time_s) && p.time_s > 0.0, "accepted pose has a finite positive time");
  require(p.time_s >= now_s - replay.max_age_s && p.time_s <= now_s + replay.max_lead_s,
          "accepted pose is inside the replay window");
  if (p.frame == vil::PositionFrame::kGeodetic) {
    require(within(p.geo.lat_deg, 90.0) && within(p.geo.lon_deg, 180.0), "accepted lat/lon in range");
  } else {
    require(p.frame == vil::PositionFrame::kNet, "accepted frame is geodetic or net");
    require(within(p.net.x_m, vil::kMaxAbsNetCoordinate_m) && within(p.net.y_m, vil::kMaxAbsNetCoordinate_m),
            "accepted net x/y in range");
  }
  require(!p.heading_rad || within(*p.heading_rad, vil::kMaxAbsHeading_rad), "accepted heading in range");
  require(!p.speed_mps || within(*p.speed_mps, vil::kMaxAbsSpeed_mps), "accepted speed in range");
  require(!p.accel_mps2 || within(*p.accel_mps2, vil::kMaxAbsAccel_mps2), "accepted acceleration in range");
  require(vil::pose_problem(p).empty(), "accepted pose passes pose_problem");
}

bool same_optional(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || same_bits(*a, *b));
}

bool same_message(const PoseMessage& a, const PoseMessage& b) {
  const PoseMeasurement &p = a.pose, &q = b.pose;
  const bool position = p.frame == vil::PositionFrame::kGeodetic
                            ? same_bits(p.geo.lat_deg, q.geo.lat_deg) && same_bits(p.geo.lon_deg, q.geo.lon_deg)
                            : same_bits(p.net.x_m, q.net.x_m) && same_bits(p.net.y_m, q.net.y_m);
  return a.sender_id == b.sender_id && a.sequence == b.sequence && same_bits(p.time_s, q.time_s) &&
         p.frame == q.frame && position && same_optional(p.heading_rad, q.heading_rad) &&
         same_optional(p.speed_mps, q.speed_mps) && same_optional(p.accel_mps2, q.accel_mps2);
}

// Payload offsets of the optional fields (pose_message.h) and which is
// present, so that the comparison skips the bytes of absent ones.
bool differs_only_where_absent(const std::vector<std::uint8_t>& encoded, const std::uint8_t* received,
                               const PoseMessage& m) {
  const std::size_t payload = vil::kFrameHeaderBytes;
  const std::pair<std::size_t, bool> optional_fields[] = {{payload + 18, m.pose.heading_rad.has_value()},
                                                          {payload + 26, m.pose.speed_mps.has_value()},
                                                          {payload + 34, m.pose.accel_mps2.has_value()}};
  bool every_byte_equal = true;
  for (std::size_t i = 0; i < vil::kFrameHeaderBytes + vil::kPosePayloadBytes; ++i) {
    if (encoded[i] == received[i]) continue;
    every_byte_equal = false;
    bool in_absent_field = false;
    for (const auto& [offset, present] : optional_fields) {
      if (!present && i >= offset && i < offset + 8) in_absent_field = true;
    }
    if (!in_absent_field) return false;
  }
  // Equal bytes under one key: equal tags.
  return !every_byte_equal || std::equal(encoded.begin(), encoded.end(), received);
}

void check_round_trip(const vil::AuthKey& key, const PoseMessage& m, const std::uint8_t* received, std::size_t size,
                      double now_s) {
  require(size == vil::kPoseFrameBytes, "accepted datagram has the pose frame's size");
  const std::vector<std::uint8_t> encoded = vil::encode_pose(key, m);
  require(encoded.size() == vil::kPoseFrameBytes, "encoded pose has the pose frame's size");
  vil::PoseDecoder fresh(key);
  PoseMessage again;
  require(fresh.decode(encoded, now_s, again) == vil::DecodeStatus::kOk, "re-encoded pose is accepted");
  require(same_message(m, again), "decode(encode(pose)) is the pose");
  require(differs_only_where_absent(encoded, received, m), "encode(decode(frame)) is the frame");
}

void run(const std::uint8_t* data, std::size_t size) {
  const vil::AuthKey key = harness_key();
  const vil::ReplayOptions replay;
  vil::PoseDecoder decoder(key, replay);
  InputReader in(data, size);
  const double now_s = in.f64();
  check_decoder_stream<PoseMessage>(
      in, key, decoder, now_s, [&](const PoseMessage& m) { check_valid(m, now_s, replay); },
      [&](const PoseMessage& m, const std::vector<std::uint8_t>& datagram) {
        check_round_trip(key, m, datagram.data(), datagram.size(), now_s);
      });
}

}  // namespace
}  // namespace gnep::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gnep::fuzz::run_guarded(gnep::fuzz::run, data, size);
}
