// Fuzzes CommandDecoder (vil_bridge/include/gnep/vil/command_message.h): the
// car's receiver of the bridge's plans and commands; what it accepts, the
// car drives.
//
// Input: vil_datagrams.h (the receiver's clock, then raw or sealed
// datagrams), every one given to the same decoder, as a stream is.
//
// Invariants:
//  - decode never throws, and counts every datagram exactly once;
//  - an accepted command is valid: finite times, an acceleration, lane
//    command, end point and trajectory within the bounds of
//    command_message.h, offsets that strictly increase, a timestamp inside
//    the replay window;
//  - round trip: encode_command(decoded) decodes to the same command, and it
//    is the received frame itself unless the frame carried an end point its
//    flag says is absent (those bytes are ignored);
//  - no (sender, sequence) is accepted twice, and the same datagram given
//    again right away is never accepted.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "fuzz_support.h"
#include "gnep/vil/command_message.h"
#include "gnep/vil/pose_measurement.h"
#include "vil_datagrams.h"

namespace gnep::fuzz {
namespace {

using vil::CommandMessage;
using vil::PlanPosition;

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void check_position(vil::PlanFrame frame, const PlanPosition& p) {
  const double l_bound = frame == vil::PlanFrame::kRoad ? vil::kMaxAbsLaneOffset : vil::kMaxAbsNetCoordinate_m;
  require(within(p.s_or_x_m, -vil::kMaxAbsNetCoordinate_m, vil::kMaxAbsNetCoordinate_m), "accepted s/x in range");
  require(within(p.l_or_y, -l_bound, l_bound), "accepted l/y in range");
}

void check_valid(const CommandMessage& c, double now_s, const vil::ReplayOptions& replay) {
  require(std::isfinite(c.timestamp_s) && c.timestamp_s > 0.0, "accepted timestamp finite and positive");
  require(c.timestamp_s >= now_s - replay.max_age_s && c.timestamp_s <= now_s + replay.max_lead_s,
          "accepted command is inside the replay window");
  require(std::isfinite(c.plan_time_s) && c.plan_time_s > 0.0, "accepted plan time finite and positive");
  require(c.frame == vil::PlanFrame::kRoad || c.frame == vil::PlanFrame::kNet, "accepted plan frame is road or net");
  require(within(c.accel_command_mps2, -vil::kMaxAbsAccel_mps2, vil::kMaxAbsAccel_mps2),
          "accepted acceleration command in range");
  require(c.lane_command >= 0 && c.lane_command <= vil::kMaxLaneCommand, "accepted lane command in range");
  if (c.lane_change_end) check_position(c.frame, *c.lane_change_end);
  require(c.trajectory.size() <= vil::kMaxPlanPoints, "accepted trajectory within kMaxPlanPoints");
  for (std::size_t i = 0; i < c.trajectory.size(); ++i) {
    const vil::PlanPoint& p = c.trajectory[i];
    require(within(p.time_offset_s, 0.0, vil::kMaxPlanOffset_s), "accepted plan offset in range");
    require(i == 0 || p.time_offset_s > c.trajectory[i - 1].time_offset_s, "accepted plan offsets increase");
    check_position(c.frame, p.position);
    require(within(p.speed_mps, -vil::kMaxAbsSpeed_mps, vil::kMaxAbsSpeed_mps), "accepted plan speed in range");
  }
  require(vil::command_problem(c).empty(), "accepted command passes command_problem");
}

bool same_position(const PlanPosition& a, const PlanPosition& b) {
  return same_bits(a.s_or_x_m, b.s_or_x_m) && same_bits(a.l_or_y, b.l_or_y);
}

bool same_command(const CommandMessage& a, const CommandMessage& b) {
  if (a.lane_change_end.has_value() != b.lane_change_end.has_value()) return false;
  if (a.lane_change_end && !same_position(*a.lane_change_end, *b.lane_change_end)) return false;
  if (a.trajectory.size() != b.trajectory.size()) return false;
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const vil::PlanPoint &p = a.trajectory[i], &q = b.trajectory[i];
    if (!same_bits(p.time_offset_s, q.time_offset_s) || !same_position(p.position, q.position) ||
        !same_bits(p.speed_mps, q.speed_mps)) {
      return false;
    }
  }
  return a.sender_id == b.sender_id && a.sequence == b.sequence && same_bits(a.timestamp_s, b.timestamp_s) &&
         same_bits(a.plan_time_s, b.plan_time_s) && a.pose_sequence == b.pose_sequence &&
         a.pose_stream_stale == b.pose_stream_stale && a.frame == b.frame &&
         same_bits(a.accel_command_mps2, b.accel_command_mps2) && a.lane_command == b.lane_command;
}

// The end point's 16 bytes are the only ones a receiver ignores (when its
// flag is clear); everything else must come back byte for byte.
bool is_frame_modulo_absent_end(const std::vector<std::uint8_t>& encoded, const std::vector<std::uint8_t>& received,
                                const CommandMessage& c) {
  if (encoded.size() != received.size()) return false;
  const std::size_t end_first = vil::kFrameHeaderBytes + 28, end_last = end_first + 16;
  bool every_byte_equal = true;
  for (std::size_t i = 0; i + vil::kTagBytes < encoded.size(); ++i) {
    if (encoded[i] == received[i]) continue;
    every_byte_equal = false;
    if (c.lane_change_end || i < end_first || i >= end_last) return false;
  }
  return !every_byte_equal || encoded == received;
}

void check_round_trip(const vil::AuthKey& key, const CommandMessage& c, const std::vector<std::uint8_t>& received,
                      double now_s) {
  const std::vector<std::uint8_t> encoded = vil::encode_command(key, c);
  vil::CommandDecoder fresh(key);
  CommandMessage again;
  require(fresh.decode(encoded, now_s, again) == vil::DecodeStatus::kOk, "re-encoded command is accepted");
  require(same_command(c, again), "decode(encode(command)) is the command");
  require(is_frame_modulo_absent_end(encoded, received, c), "encode(decode(frame)) is the frame");
}

void run(const std::uint8_t* data, std::size_t size) {
  const vil::AuthKey key = harness_key();
  const vil::ReplayOptions replay;
  vil::CommandDecoder decoder(key, replay);
  InputReader in(data, size);
  const double now_s = in.f64();
  check_decoder_stream<CommandMessage>(
      in, key, decoder, now_s, [&](const CommandMessage& c) { check_valid(c, now_s, replay); },
      [&](const CommandMessage& c, const std::vector<std::uint8_t>& datagram) {
        check_round_trip(key, c, datagram, now_s);
      });
}

}  // namespace
}  // namespace gnep::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gnep::fuzz::run_guarded(gnep::fuzz::run, data, size);
}
