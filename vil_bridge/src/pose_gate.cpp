#include "gnep/vil/pose_gate.h"

#include <cmath>
#include <ostream>
#include <string>

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

// The field errors of validate() name this.
constexpr const char* kWhat = "pose gate options";

}  // namespace

const char* to_string(PoseDropReason reason) {
  switch (reason) {
    case PoseDropReason::kInvalidValue:
      return "invalid_value";
    case PoseDropReason::kNoFix:
      return "no_fix";
    case PoseDropReason::kOffRoad:
      return "off_road";
    case PoseDropReason::kImplausibleJump:
      return "implausible_jump";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, PoseDropReason value) { return out << to_string(value); }

std::uint64_t PoseDropCounts::total() const {
  std::uint64_t n = 0;
  for (auto c : counts_) n += c;
  return n;
}

void PoseGateOptions::validate() const {
  core::require_field(kWhat, std::isfinite(speed_limit_mps) && speed_limit_mps > 0.0, "speed_limit_mps",
                      "a positive speed", speed_limit_mps);
  core::require_field(kWhat, std::isfinite(speed_margin_factor) && speed_margin_factor >= 1.0, "speed_margin_factor",
                      "a factor of at least 1", speed_margin_factor);
  core::require_field(kWhat, std::isfinite(position_slack_m) && position_slack_m >= 0.0, "position_slack_m",
                      "a non-negative distance", position_slack_m);
}

PoseGate::PoseGate(PoseGateOptions options) : options_(options) { options_.validate(); }

std::optional<PoseDropReason> PoseGate::check(const PoseMeasurement& pose) const {
  if (!pose_problem(pose).empty()) return PoseDropReason::kInvalidValue;
  if (!last_ || pose.frame != PositionFrame::kNet || last_->frame != PositionFrame::kNet) return std::nullopt;
  // Fixes out of order get no allowance for time: the filter drops them anyway.
  const double dt = std::max(0.0, pose.time_s - last_->time_s);
  const double allowed = options_.speed_limit_mps * options_.speed_margin_factor * dt + options_.position_slack_m;
  const double moved = std::hypot(pose.net.x_m - last_->net.x_m, pose.net.y_m - last_->net.y_m);
  if (moved > allowed) return PoseDropReason::kImplausibleJump;
  return std::nullopt;
}

void PoseGate::accept(const PoseMeasurement& pose) { last_ = pose; }

}  // namespace gnep::vil
