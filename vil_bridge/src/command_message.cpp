#include "gnep/vil/command_message.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gnep/vil/byte_order.h"
#include "gnep/vil/pose_measurement.h"

namespace gnep::vil {
namespace {

constexpr std::uint8_t kPoseStreamStale = 1u << 0;
constexpr std::uint8_t kHasLaneChangeEnd = 1u << 1;
constexpr std::uint8_t kKnownFlagBits = kPoseStreamStale | kHasLaneChangeEnd;

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

std::string range_problem(const std::string& name, double value, double lo, double hi) {
  std::ostringstream s;
  s << name << " = " << value << ": expected a finite value in [" << lo << ", " << hi << "]";
  return s.str();
}

std::string position_problem(const std::string& name, PlanFrame frame, const PlanPosition& p) {
  if (frame == PlanFrame::kRoad) {
    if (!within(p.s_or_x_m, -kMaxAbsNetCoordinate_m, kMaxAbsNetCoordinate_m)) {
      return range_problem(name + ".s_m", p.s_or_x_m, -kMaxAbsNetCoordinate_m, kMaxAbsNetCoordinate_m);
    }
    if (!within(p.l_or_y, -kMaxAbsLaneOffset, kMaxAbsLaneOffset)) {
      return range_problem(name + ".l_lanes", p.l_or_y, -kMaxAbsLaneOffset, kMaxAbsLaneOffset);
    }
  } else {
    if (!within(p.s_or_x_m, -kMaxAbsNetCoordinate_m, kMaxAbsNetCoordinate_m)) {
      return range_problem(name + ".x_m", p.s_or_x_m, -kMaxAbsNetCoordinate_m, kMaxAbsNetCoordinate_m);
    }
    if (!within(p.l_or_y, -kMaxAbsNetCoordinate_m, kMaxAbsNetCoordinate_m)) {
      return range_problem(name + ".y_m", p.l_or_y, -kMaxAbsNetCoordinate_m, kMaxAbsNetCoordinate_m);
    }
  }
  return {};
}

}  // namespace

std::string command_problem(const CommandMessage& c) {
  if (!std::isfinite(c.timestamp_s) || c.timestamp_s <= 0.0) {
    return range_problem("timestamp_s", c.timestamp_s, 0.0, HUGE_VAL);
  }
  if (!std::isfinite(c.plan_time_s) || c.plan_time_s <= 0.0) {
    return range_problem("plan_time_s", c.plan_time_s, 0.0, HUGE_VAL);
  }
  if (c.frame != PlanFrame::kRoad && c.frame != PlanFrame::kNet) {
    return "frame = " + std::to_string(static_cast<int>(c.frame)) + ": expected 0 (road) or 1 (net)";
  }
  if (!within(c.accel_command_mps2, -kMaxAbsAccel_mps2, kMaxAbsAccel_mps2)) {
    return range_problem("accel_command_mps2", c.accel_command_mps2, -kMaxAbsAccel_mps2, kMaxAbsAccel_mps2);
  }
  if (c.lane_command < 0 || c.lane_command > kMaxLaneCommand) {
    return "lane_command = " + std::to_string(c.lane_command) + ": expected a lane index in [0, " +
           std::to_string(kMaxLaneCommand) + "]";
  }
  if (c.lane_change_end) {
    const std::string p = position_problem("lane_change_end", c.frame, *c.lane_change_end);
    if (!p.empty()) return p;
  }
  if (c.trajectory.size() > kMaxPlanPoints) {
    return "trajectory: " + std::to_string(c.trajectory.size()) + " points: expected at most " +
           std::to_string(kMaxPlanPoints);
  }
  for (std::size_t i = 0; i < c.trajectory.size(); ++i) {
    const PlanPoint& pt = c.trajectory[i];
    const std::string name = "trajectory[" + std::to_string(i) + "]";
    if (!within(pt.time_offset_s, 0.0, kMaxPlanOffset_s)) {
      return range_problem(name + ".time_offset_s", pt.time_offset_s, 0.0, kMaxPlanOffset_s);
    }
    if (i > 0 && !(pt.time_offset_s > c.trajectory[i - 1].time_offset_s)) {
      return name + ".time_offset_s: expected offsets that strictly increase";
    }
    std::string p = position_problem(name, c.frame, pt.position);
    if (!p.empty()) return p;
    if (!within(pt.speed_mps, -kMaxAbsSpeed_mps, kMaxAbsSpeed_mps)) {
      return range_problem(name + ".speed_mps", pt.speed_mps, -kMaxAbsSpeed_mps, kMaxAbsSpeed_mps);
    }
  }
  return {};
}

std::vector<std::uint8_t> encode_command_payload(const CommandMessage& c) {
  if (c.trajectory.size() > kMaxPlanPoints) {
    throw std::invalid_argument("command message: " + std::to_string(c.trajectory.size()) +
                                " trajectory points, at most " + std::to_string(kMaxPlanPoints) + " fit");
  }
  if (c.lane_command < 0 || c.lane_command > 255) {
    throw std::invalid_argument("command message: lane_command " + std::to_string(c.lane_command) +
                                " does not fit a byte");
  }
  ByteWriter w;
  std::uint8_t flags = 0;
  if (c.pose_stream_stale) flags |= kPoseStreamStale;
  if (c.lane_change_end) flags |= kHasLaneChangeEnd;
  w.u8(flags);
  w.u8(static_cast<std::uint8_t>(c.frame));
  w.u8(static_cast<std::uint8_t>(c.lane_command));
  w.u8(static_cast<std::uint8_t>(c.trajectory.size()));
  w.u64(c.pose_sequence);
  w.f64(c.plan_time_s);
  w.f64(c.accel_command_mps2);
  const PlanPosition end = c.lane_change_end.value_or(PlanPosition{});
  w.f64(end.s_or_x_m);
  w.f64(end.l_or_y);
  for (const PlanPoint& p : c.trajectory) {
    w.f64(p.time_offset_s);
    w.f64(p.position.s_or_x_m);
    w.f64(p.position.l_or_y);
    w.f64(p.speed_mps);
  }
  return w.take();
}

std::vector<std::uint8_t> encode_command(const AuthKey& key, const CommandMessage& command) {
  const std::string problem = command_problem(command);
  if (!problem.empty()) throw std::invalid_argument("command message: " + problem);
  const FrameHeader header{MessageType::kCommand, command.sender_id, command.sequence, command.timestamp_s};
  return seal_frame(key, header, encode_command_payload(command));
}

std::vector<std::uint8_t> CommandEncoder::encode(CommandMessage command, double now_s) {
  return seal_next([&](const AuthKey& key, std::uint32_t sender_id, std::uint64_t sequence) {
    command.sender_id = sender_id;
    command.sequence = sequence;
    command.timestamp_s = now_s;
    return encode_command(key, command);
  });
}

bool CommandWireFormat::payload_length(std::size_t bytes) {
  return bytes >= kCommandFixedPayloadBytes && (bytes - kCommandFixedPayloadBytes) % kPlanPointBytes == 0 &&
         (bytes - kCommandFixedPayloadBytes) / kPlanPointBytes <= kMaxPlanPoints;
}

DecodeStatus CommandWireFormat::parse(const OpenedFrame& frame, CommandMessage& c) {
  ByteReader r(frame.payload, frame.payload_bytes);
  std::uint8_t flags = 0, plan_frame = 0, lane = 0, count = 0;
  PlanPosition end;
  const bool ok = r.u8(flags) && r.u8(plan_frame) && r.u8(lane) && r.u8(count) && r.u64(c.pose_sequence) &&
                  r.f64(c.plan_time_s) && r.f64(c.accel_command_mps2) && r.f64(end.s_or_x_m) && r.f64(end.l_or_y);
  // The point count must agree with the payload length (which the frame
  // already checked to be 44 + 32 k for some k <= kMaxPlanPoints).
  if (ok && count * kPlanPointBytes != r.remaining()) return DecodeStatus::kBadLength;
  if (!ok || (flags & ~kKnownFlagBits) != 0 || plan_frame > static_cast<std::uint8_t>(PlanFrame::kNet)) {
    return DecodeStatus::kInvalidValue;
  }
  c.sender_id = frame.header.sender_id;
  c.sequence = frame.header.sequence;
  c.timestamp_s = frame.header.timestamp_s;
  c.pose_stream_stale = (flags & kPoseStreamStale) != 0;
  c.frame = static_cast<PlanFrame>(plan_frame);
  c.lane_command = lane;
  if (flags & kHasLaneChangeEnd) c.lane_change_end = end;
  c.trajectory.resize(count);
  for (PlanPoint& p : c.trajectory) {
    r.f64(p.time_offset_s);
    r.f64(p.position.s_or_x_m);
    r.f64(p.position.l_or_y);
    r.f64(p.speed_mps);
  }
  return command_problem(c).empty() ? DecodeStatus::kOk : DecodeStatus::kInvalidValue;
}

}  // namespace gnep::vil
