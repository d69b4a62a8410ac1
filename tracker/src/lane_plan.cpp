#include "gnep/tracker/lane_plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gnep::tracker {

void validate(const LanePlan& plan) {
  if (!(plan.step_s > 0.0)) throw std::invalid_argument("LanePlan.step_s: expected > 0");
  const std::size_t states = plan.s_m.size();
  if (states < 2) throw std::invalid_argument("LanePlan.s_m: expected at least 2 entries");
  if (plan.speed_mps.size() != states) {
    throw std::invalid_argument("LanePlan.speed_mps: expected as many entries as s_m");
  }
  if (plan.lane.size() != states) {
    throw std::invalid_argument("LanePlan.lane: expected as many entries as s_m");
  }
  if (plan.lane_command.size() + 1 != states && plan.lane_command.size() != states) {
    throw std::invalid_argument("LanePlan.lane_command: expected one entry fewer than s_m, or as many");
  }
}

double planned_speed_at(const LanePlan& plan, double t_s) {
  const std::vector<double>& v = plan.speed_mps;
  const double position = std::max(0.0, t_s / plan.step_s);
  const std::size_t k = static_cast<std::size_t>(std::floor(position));
  if (k + 1 >= v.size()) return v.back();
  const double fraction = position - static_cast<double>(k);
  return v[k] + fraction * (v[k + 1] - v[k]);
}

}  // namespace gnep::tracker
