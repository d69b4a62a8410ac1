#include "gnep/planner/mpc_problem.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gnep::planner {

namespace {

void require(bool ok, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument("MpcProblem." + field + ": expected " + expected);
}

double square(double x) { return x * x; }

}  // namespace

double default_terminal_reference(const State& x0, double v_ref_mps,
                                  const MpcParams& params) {
  return x0(kS) + v_ref_mps * params.horizon_steps * params.dt_s;
}

void validate(const MpcProblem& pb) {
  const MpcParams& p = pb.params;
  require(p.horizon_steps >= 1, "params.horizon_steps", ">= 1");
  require(p.dt_s > 0.0, "params.dt_s", "> 0");
  require(p.model.tau_s > 0.0, "params.model.tau_s", "> 0");
  require(p.model.omega_n_radps > 0.0, "params.model.omega_n_radps", "> 0");
  require(p.v_min_mps <= p.v_max_mps, "params.v_min_mps", "<= v_max_mps");
  require(p.u_a_min_mps2 <= p.u_a_max_mps2, "params.u_a_min_mps2", "<= u_a_max_mps2");
  require(p.lane_change_min_speed_mps > 0.0, "params.lane_change_min_speed_mps", "> 0");
  require(p.lane_width_m > 0.0, "params.lane_width_m", "> 0");
  require(p.num_lanes >= 1, "params.num_lanes", ">= 1");
  require(p.weights.accel > 0.0, "params.weights.accel", "> 0 (strict convexity)");
  require(p.slack_weights.quadratic > 0.0, "params.slack_weights.quadratic",
          "> 0 (strict convexity)");
  require(pb.previous_lane_command >= 0 && pb.previous_lane_command < p.num_lanes,
          "previous_lane_command", "a lane in [0, num_lanes)");
  require(pb.x0.allFinite(), "x0", "finite values");
  const size_t n = static_cast<size_t>(p.horizon_steps) + 1;
  for (size_t j = 0; j < pb.neighbours.size(); ++j) {
    const auto& nb = pb.neighbours[j];
    const std::string f = "neighbours[" + std::to_string(j) + "]";
    require(nb.s_m.size() == n, f + ".s_m", "horizon_steps+1 values");
    require(nb.l_lane.size() == n, f + ".l_lane", "horizon_steps+1 values");
    require(nb.length_m > 0.0 && nb.width_m > 0.0, f + ".length_m/width_m", "> 0");
    for (const auto& [gaps, name] : {std::pair{&nb.extra_gap_behind_m, ".extra_gap_behind_m"},
                                     std::pair{&nb.extra_gap_ahead_m, ".extra_gap_ahead_m"}}) {
      require(gaps->empty() || gaps->size() == n, f + name, "empty or horizon_steps+1 values");
      for (double gap : *gaps) require(std::isfinite(gap) && gap >= 0.0, f + name, "finite values >= 0");
    }
  }
}

ObstacleGeometry obstacle_geometry(const MpcProblem& pb, int j) {
  const auto& nb = pb.neighbours[static_cast<size_t>(j)];
  const double w = pb.params.lane_width_m;
  ObstacleGeometry g;
  g.half_length_m = 0.5 * (pb.ego_length_m + nb.length_m);
  g.half_band_lane = 0.5 * nb.width_m / w + 0.5 * pb.ego_width_m / w +
                     pb.params.lateral_margin_lane;
  return g;
}

double collision_reach(const MpcProblem& pb, int j, int k, GapSide side) {
  const NeighbourTrajectory& nb = pb.neighbours[static_cast<size_t>(j)];
  const std::vector<double>& extra = side == GapSide::kBehind ? nb.extra_gap_behind_m : nb.extra_gap_ahead_m;
  double reach = obstacle_geometry(pb, j).half_length_m + pb.params.gap_margin_m;
  if (!extra.empty()) reach += extra[static_cast<size_t>(k)];
  return reach;
}

std::vector<State> simulate(const MpcProblem& pb, const std::vector<double>& u_a,
                            const std::vector<int>& u_l) {
  return simulate(pb, discretize_zoh(pb.params.model, pb.params.dt_s), u_a, u_l);
}

std::vector<State> simulate(const MpcProblem& pb, const LinearModel& d,
                            const std::vector<double>& u_a, const std::vector<int>& u_l) {
  std::vector<State> x(u_a.size() + 1);
  x[0] = pb.x0;
  for (size_t k = 0; k < u_a.size(); ++k)
    x[k + 1] = d.A * x[k] + d.B * Control(u_a[k], u_l[k]);
  return x;
}

namespace {

bool admissible_with(const MpcProblem& pb, const LinearModel& d, const std::vector<int>& u_l) {
  const int T = pb.params.horizon_steps;
  if (static_cast<int>(u_l.size()) != T) return false;
  const std::vector<State> x = simulate(pb, d, std::vector<double>(T, 0.0), u_l);
  const double bound = 1.0 + pb.params.lane_tolerance;
  int prev = pb.previous_lane_command;
  for (int k = 0; k < T; ++k) {
    const int u = u_l[k];
    if (u < 0 || u >= pb.params.num_lanes) return false;
    const double du = u - prev, l = x[k](kL);
    if (du + l - prev > bound) return false;  // (9a)
    if (prev - du - l > bound) return false;  // (9b)
    prev = u;
  }
  return true;
}

}  // namespace

bool lane_sequence_admissible(const MpcProblem& pb, const std::vector<int>& u_l) {
  return admissible_with(pb, discretize_zoh(pb.params.model, pb.params.dt_s), u_l);
}

double tracking_cost(const MpcProblem& pb, const std::vector<State>& x,
                     const std::vector<double>& u_a, const std::vector<int>& u_l) {
  const CostWeights& q = pb.params.weights;
  const double lref = pb.params.reference_lane;
  const int T = pb.params.horizon_steps;
  double J = 0.0;
  for (int k = 0; k < T; ++k) {
    J += q.speed * square(x[k](kV) - pb.v_ref_mps);
    J += q.accel * (square(x[k](kA)) + square(u_a[k]));
    J += q.lane * (square(x[k](kL) - lref) + square(u_l[k] - lref));
  }
  J += q.terminal_position * square(x[T](kS) - pb.s_ref_m);
  J += q.terminal_speed * square(x[T](kV) - pb.v_ref_mps);
  J += q.terminal_accel * square(x[T](kA));
  J += q.terminal_lane * square(x[T](kL) - lref);
  return J;
}

FixedControlEvaluation evaluate_fixed_controls(const MpcProblem& pb,
                                               const std::vector<double>& u_a,
                                               const std::vector<int>& u_l) {
  return evaluate_fixed_controls(pb, discretize_zoh(pb.params.model, pb.params.dt_s), u_a, u_l);
}

FixedControlEvaluation evaluate_fixed_controls(const MpcProblem& pb, const LinearModel& d,
                                               const std::vector<double>& u_a,
                                               const std::vector<int>& u_l) {
  const MpcParams& p = pb.params;
  const int T = p.horizon_steps;
  FixedControlEvaluation ev;
  if (static_cast<int>(u_a.size()) != T || !admissible_with(pb, d, u_l)) return ev;
  for (double u : u_a)
    if (u < p.u_a_min_mps2 - 1e-9 || u > p.u_a_max_mps2 + 1e-9) return ev;
  ev.admissible = true;
  const std::vector<State> x = simulate(pb, d, u_a, u_l);
  double* eps = ev.slacks;
  int prev = pb.previous_lane_command;
  for (int k = 0; k < T; ++k) {  // (10): v_k + eps_1 >= v_low (|du| - gamma)
    const double need = p.lane_change_min_speed_mps *
                        (std::abs(u_l[k] - prev) - p.lane_change_speed_tolerance);
    eps[kSlackLaneSpeed] = std::max(eps[kSlackLaneSpeed], need - x[k](kV));
    prev = u_l[k];
  }
  for (int k = 1; k <= T; ++k) {
    eps[kSlackSpeedBound] = std::max({eps[kSlackSpeedBound], p.v_min_mps - x[k](kV),
                                      x[k](kV) - p.v_max_mps});
  }
  for (size_t j = 0; j < pb.neighbours.size(); ++j) {
    const auto& nb = pb.neighbours[j];
    const ObstacleGeometry g = obstacle_geometry(pb, static_cast<int>(j));
    for (int k = 1; k <= T; ++k) {
      if (std::abs(x[k](kL) - nb.l_lane[k]) >= g.half_band_lane) continue;
      const int jj = static_cast<int>(j);
      const double behind = x[k](kS) - (nb.s_m[k] - collision_reach(pb, jj, k, GapSide::kBehind));  // (11b)
      const double ahead = (nb.s_m[k] + collision_reach(pb, jj, k, GapSide::kAhead)) - x[k](kS);    // (11c)
      eps[kSlackCollision] = std::max(eps[kSlackCollision], std::min(behind, ahead));
    }
  }
  const SlackWeights& w = p.slack_weights;
  const double lin[kNumSlacks] = {w.lane_speed, w.speed_bound, w.collision};
  ev.cost = tracking_cost(pb, x, u_a, u_l);
  for (int i = 0; i < kNumSlacks; ++i)
    ev.cost += lin[i] * eps[i] + w.quadratic * eps[i] * eps[i];
  return ev;
}

}  // namespace gnep::planner
