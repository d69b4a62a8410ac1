#include "gnep/tracker/lane_change_logic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gnep::tracker {
namespace {

void validate(const LaneChangeLogicOptions& options) {
  if (options.k < 1) throw std::invalid_argument("LaneChangeLogicOptions.k: expected >= 1");
  if (!(options.epsilon_l >= 0.0)) {
    throw std::invalid_argument("LaneChangeLogicOptions.epsilon_l: expected >= 0");
  }
}

double population_std_dev(const double* values, int count) {
  double mean = 0.0;
  for (int i = 0; i < count; ++i) mean += values[i];
  mean /= count;
  double variance = 0.0;
  for (int i = 0; i < count; ++i) variance += (values[i] - mean) * (values[i] - mean);
  return std::sqrt(variance / count);
}

}  // namespace

LaneChangeDecision decide_lane_change(const LaneChangeLogicOptions& options, const LanePlan& plan) {
  validate(options);
  validate(plan);
  // A plan shorter than k is examined as far as it goes.
  const int commands = static_cast<int>(plan.lane_command.size());
  const int window = std::min(options.k, commands);
  const int end_index = std::min(options.k, static_cast<int>(plan.s_m.size()) - 1);

  LaneChangeDecision decision;
  decision.lane_command_std = population_std_dev(plan.lane_command.data(), window);
  decision.lane_change_required = decision.lane_command_std > options.epsilon_l;
  decision.end_point.s_m = plan.s_m[end_index];
  if (!decision.lane_change_required) {
    decision.end_point.l_lanes = plan.lane_command.front();
  } else if (options.end_lane == EndLane::kLaneCommand) {
    decision.end_point.l_lanes = plan.lane_command[window - 1];
  } else {
    decision.end_point.l_lanes = plan.lane[end_index];
  }
  return decision;
}

}  // namespace gnep::tracker
