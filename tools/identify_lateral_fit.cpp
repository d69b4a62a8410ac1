#include "identify_lateral_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "gnep/core/percentile.h"

namespace gnep::identify {
namespace {

using planner::kL;
using planner::kLdot;
using planner::kUl;

// The lateral block of the planner's own ZOH discretisation (8).
struct LateralStep {
  Eigen::Matrix2d a;
  Eigen::Vector2d b;
};

LateralStep lateral_step(const planner::ModelParams& params, double dt_s) {
  const planner::LinearModel d = planner::discretize_zoh(params, dt_s);
  LateralStep s;
  s.a << d.A(kL, kL), d.A(kL, kLdot), d.A(kLdot, kL), d.A(kLdot, kLdot);
  s.b << d.B(kL, kUl), d.B(kLdot, kUl);
  return s;
}

int samples_per_grid_step(const LateralRecord& record, const PredictionOptions& options) {
  const double ratio = options.grid_dt_s / record.dt_s;
  const int n = static_cast<int>(std::lround(ratio));
  if (n < 1 || std::abs(ratio - n) > 1e-9) {
    throw std::invalid_argument("PredictionOptions.grid_dt_s: expected a multiple of the record's dt_s");
  }
  return n;
}

// l after i record steps from x0 = (l, l_dot) is  row0(A^i) x0 + f_i u_0 +
// sum over command changes c in (0, i) of (u_c - u_{c-1}) f_{i-c},  with
// f_n = row0(sum_{j<n} A^j b): linear superposition of held-command
// responses, evaluated only at the grid points. Exact for the ZOH model and
// about ten times cheaper than stepping every origin through its horizon.
struct LanePredictor {
  std::vector<Eigen::RowVector2d> free;  // row0(A^i)
  std::vector<double> forced;            // f_i
};

LanePredictor lane_predictor(const LateralStep& step, int steps) {
  LanePredictor p;
  Eigen::Matrix2d power = Eigen::Matrix2d::Identity();
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i <= steps; ++i) {
    p.free.push_back(power.row(0));
    p.forced.push_back(sum(0));
    sum += power * step.b;
    power = step.a * power;
  }
  return p;
}

// Calls sink(error, is_one_step, is_in_full_horizon) for every grid point.
template <typename Sink>
void visit_record_errors(const LateralRecord& r, const LateralStep& step, int per_grid, int horizon_steps,
                         Sink&& sink) {
  const int n = static_cast<int>(r.command.size());
  const int full = per_grid * horizon_steps;
  const LanePredictor p = lane_predictor(step, full);
  std::vector<int> changes;  // indices c with command[c] != command[c - 1]
  for (int c = 1; c < n; ++c)
    if (r.command[c] != r.command[c - 1]) changes.push_back(c);
  auto next_change = changes.begin();
  for (int k = 0; k + per_grid <= n; ++k) {
    while (next_change != changes.end() && *next_change <= k) ++next_change;
    const Eigen::Vector2d x(r.lane[k], r.lane_rate[k]);
    const bool whole_horizon = k + full <= n;
    const int last = whole_horizon ? full : per_grid;
    for (int i = per_grid; i <= last; i += per_grid) {
      double l = p.free[i] * x + p.forced[i] * r.command[k];
      for (auto c = next_change; c != changes.end() && *c < k + i; ++c) {
        l += (r.command[*c] - r.command[*c - 1]) * p.forced[k + i - *c];
      }
      sink(l - r.lane[k + i], i == per_grid, whole_horizon);
    }
  }
}

double mean_square(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double e : v) sum += e * e;
  return sum / static_cast<double>(v.size());
}

// Parameter vector of the simplex: log omega_n, log zeta, and K_l if fitted.
planner::ModelParams from_vector(const planner::ModelParams& base, const std::vector<double>& p) {
  planner::ModelParams m = base;
  m.omega_n_radps = std::exp(p[0]);
  m.zeta = std::exp(p[1]);
  if (p.size() > 2) m.lateral_gain = p[2];
  return m;
}

struct Vertex {
  std::vector<double> p;
  double cost;
};

std::vector<double> affine(const std::vector<double>& a, const std::vector<double>& b, double t) {
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] + t * (b[i] - a[i]);
  return out;
}

}  // namespace

TrackerLateralPlant::TrackerLateralPlant(const tracker::SilTrackerOptions& options, double speed_mps,
                                         std::uint64_t seed)
    : road_({0.0, 0.0}, 0.0, options.lane_width_m),
      tracker_(options, {0.0, 0.0, speed_mps, 0.0, 0.0}, seed),
      speed_mps_(speed_mps) {}

LateralObservation TrackerLateralPlant::observe() const {
  const tracker::VehicleState& s = tracker_.state();
  const double heading_rel_road = tracker::wrap_angle(s.theta - road_.heading_rad());
  return {road_.to_road({s.x, s.y}).l_lanes, s.v * std::sin(heading_rel_road) / road_.lane_width_m()};
}

void TrackerLateralPlant::step(double lane_command, double dt_s) {
  // Holds the speed against the noise; 0.5 /s is slow against the lateral
  // dynamics, so it does not disturb them.
  constexpr double kSpeedGainPerS = 0.5;
  const double accel_command = kSpeedGainPerS * (speed_mps_ - tracker_.speed());
  tracker_.step({accel_command, lane_command}, tracker::RoadGeometry::on_straight_road(road_, tracker_.state()), dt_s);
}

ModelLateralPlant::ModelLateralPlant(const planner::ModelParams& params, double lane_noise_std, double rate_noise_std,
                                     std::uint64_t seed)
    : params_(params), lane_noise_std_(lane_noise_std), rate_noise_std_(rate_noise_std), normals_(seed) {}

void ModelLateralPlant::step(double lane_command, double dt_s) {
  const LateralStep s = lateral_step(params_, dt_s);
  Eigen::Vector2d x(state_.lane, state_.lane_rate);
  x = s.a * x + s.b * lane_command;
  state_.lane = x(0) + lane_noise_std_ * normals_.next();
  state_.lane_rate = x(1) + rate_noise_std_ * normals_.next();
}

LateralRecord record_responses(LateralPlant& plant, const ExperimentOptions& options, std::uint64_t schedule_seed) {
  if (options.dwell_choices_s.empty()) {
    throw std::invalid_argument("ExperimentOptions.dwell_choices_s: expected at least one dwell");
  }
  std::mt19937_64 schedule(schedule_seed);
  LateralRecord r;
  r.dt_s = options.dt_s;
  const int steps = static_cast<int>(std::lround(options.duration_s / options.dt_s));
  double command = 0.0;
  double earliest_flip_s = options.first_change_s;
  bool admissible_seen = false;
  for (int k = 0; k <= steps; ++k) {
    const LateralObservation o = plant.observe();
    r.lane.push_back(o.lane);
    r.lane_rate.push_back(o.lane_rate);
    if (k == steps) break;
    const double t = k * options.dt_s;
    if (!admissible_seen && std::abs(o.lane - command) <= options.lane_tolerance) {
      admissible_seen = true;
      const double dwell = options.dwell_choices_s[schedule() % options.dwell_choices_s.size()];
      earliest_flip_s = std::max(earliest_flip_s, t + dwell);
    }
    if (admissible_seen && t >= earliest_flip_s - 1e-9) {
      command = 1.0 - command;
      admissible_seen = false;
    }
    r.command.push_back(command);
    plant.step(command, options.dt_s);
  }
  return r;
}

template <typename Sink>
void visit_errors(const std::vector<LateralRecord>& records, const planner::ModelParams& params,
                  const PredictionOptions& options, Sink&& sink) {
  for (const LateralRecord& r : records) {
    if (r.lane.size() != r.command.size() + 1 || r.lane_rate.size() != r.lane.size()) {
      throw std::invalid_argument("LateralRecord " + r.label + ": expected N+1 observations for N commands");
    }
    visit_record_errors(r, lateral_step(params, r.dt_s), samples_per_grid_step(r, options), options.horizon_steps,
                        sink);
  }
}

PredictionErrors prediction_errors(const std::vector<LateralRecord>& records, const planner::ModelParams& params,
                                   const PredictionOptions& options) {
  PredictionErrors out;
  visit_errors(records, params, options, [&](double error, bool one_step, bool horizon) {
    if (one_step) out.one_step.push_back(error);
    if (horizon) out.horizon.push_back(error);
  });
  return out;
}

double mean_square_error(const std::vector<LateralRecord>& records, const planner::ModelParams& params,
                         const PredictionOptions& options, FitCriterion criterion) {
  double sum = 0.0;
  std::size_t count = 0;
  const bool want_one_step = criterion == FitCriterion::kOneStep;
  visit_errors(records, params, options, [&](double error, bool one_step, bool horizon) {
    if (want_one_step ? one_step : horizon) {
      sum += error * error;
      ++count;
    }
  });
  return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

ErrorStats summarise(const std::vector<double>& errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  std::vector<double> magnitude(errors.size());
  std::transform(errors.begin(), errors.end(), magnitude.begin(), [](double e) { return std::abs(e); });
  s.rms = std::sqrt(mean_square(errors));
  s.p50 = core::percentile(magnitude, 50);
  s.p99 = core::percentile(magnitude, 99);
  s.max = core::percentile(magnitude, 100);
  return s;
}

std::string to_string(FitCriterion criterion) { return criterion == FitCriterion::kOneStep ? "one-step" : "horizon"; }

std::string to_string(FitStatus status) { return status == FitStatus::kConverged ? "converged" : "evaluation_limit"; }

FitResult fit_lateral_model(const std::vector<LateralRecord>& records, const planner::ModelParams& initial,
                            const FitOptions& fit, const PredictionOptions& prediction) {
  FitResult result;
  auto cost = [&](const std::vector<double>& p) {
    ++result.evaluations;
    const double c = mean_square_error(records, from_vector(initial, p), prediction, fit.criterion);
    return std::isfinite(c) ? c : std::numeric_limits<double>::infinity();
  };
  std::vector<double> start = {std::log(initial.omega_n_radps), std::log(initial.zeta)};
  if (fit.fit_lateral_gain) start.push_back(initial.lateral_gain);
  // Initial simplex: 20 % in omega_n and zeta, 0.05 in K_l.
  std::vector<Vertex> simplex{{start, cost(start)}};
  for (std::size_t i = 0; i < start.size(); ++i) {
    std::vector<double> p = start;
    p[i] += i < 2 ? 0.2 : 0.05;
    simplex.push_back({p, cost(p)});
  }
  const std::size_t n = start.size();
  while (true) {
    std::sort(simplex.begin(), simplex.end(), [](const Vertex& a, const Vertex& b) { return a.cost < b.cost; });
    if (simplex.back().cost - simplex.front().cost <= fit.tolerance * std::max(1e-300, simplex.front().cost)) {
      result.status = FitStatus::kConverged;
      break;
    }
    if (result.evaluations >= fit.max_evaluations) break;
    std::vector<double> centroid(n, 0.0);
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t i = 0; i < n; ++i) centroid[i] += simplex[v].p[i] / static_cast<double>(n);
    Vertex& worst = simplex.back();
    const std::vector<double> reflected = affine(centroid, worst.p, -1.0);
    const double reflected_cost = cost(reflected);
    if (reflected_cost < simplex.front().cost) {
      const std::vector<double> expanded = affine(centroid, worst.p, -2.0);
      const double expanded_cost = cost(expanded);
      worst = expanded_cost < reflected_cost ? Vertex{expanded, expanded_cost} : Vertex{reflected, reflected_cost};
    } else if (reflected_cost < simplex[n - 1].cost) {
      worst = {reflected, reflected_cost};
    } else {
      const bool outside = reflected_cost < worst.cost;
      const std::vector<double> contracted = affine(centroid, outside ? reflected : worst.p, 0.5);
      const double contracted_cost = cost(contracted);
      if (contracted_cost < std::min(reflected_cost, worst.cost)) {
        worst = {contracted, contracted_cost};
      } else {
        for (std::size_t v = 1; v <= n; ++v) {
          simplex[v].p = affine(simplex[0].p, simplex[v].p, 0.5);
          simplex[v].cost = cost(simplex[v].p);
        }
      }
    }
  }
  result.params = from_vector(initial, simplex.front().p);
  result.rms = std::sqrt(simplex.front().cost);
  return result;
}

StepResponse step_response(LateralPlant& plant, double duration_s, double dt_s) {
  StepResponse s;
  s.time_to_90_percent_s = std::numeric_limits<double>::quiet_NaN();
  const int steps = static_cast<int>(std::lround(duration_s / dt_s));
  double previous_rate = plant.observe().lane_rate;
  for (int k = 1; k <= steps; ++k) {
    plant.step(1.0, dt_s);
    const LateralObservation o = plant.observe();
    const double l = o.lane;
    s.peak_lane_rate = std::max(s.peak_lane_rate, o.lane_rate);
    s.peak_lane_accel = std::max(s.peak_lane_accel, std::abs(o.lane_rate - previous_rate) / dt_s);
    previous_rate = o.lane_rate;
    const double t = k * dt_s;
    if (std::isnan(s.time_to_90_percent_s) && l >= 0.9) s.time_to_90_percent_s = t;
    s.overshoot_lane = std::max(s.overshoot_lane, l - 1.0);
    if (std::abs(l - 1.0) > 0.05) s.settling_time_s = t + dt_s;
  }
  return s;
}

}  // namespace gnep::identify
