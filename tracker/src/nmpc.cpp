#include "gnep/tracker/nmpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "gnep/tracker/road_frame.h"
#include "nmpc_model.h"
#include "nmpc_problem.h"

namespace gnep::tracker {

using nmpc_detail::ControlVector;
using nmpc_detail::Iterate;
using nmpc_detail::Layout;
using nmpc_detail::NmpcProblem;
using nmpc_detail::StateVector;

namespace {

StateVector ToVector(const NmpcState& s) {
  return (StateVector() << s.x, s.y, s.heading_rad, s.speed_mps, s.steering_rad).finished();
}

NmpcState FromVector(const StateVector& v) { return {v(0), v(1), v(2), v(3), v(4)}; }

// Copies `blocks` blocks of `size` values, `stride` apart from `offset`,
// taking block i from the fractional position i + shift of the source
// (linear interpolation, held at the last block): the previous solution as
// seen `shift` steps later.
void ShiftBlocks(const std::vector<double>& source, std::vector<double>& target, int offset,
                 int stride, int size, int blocks, double shift) {
  for (int i = 0; i < blocks; ++i) {
    const double position = std::min(i + shift, static_cast<double>(blocks - 1));
    const int k = static_cast<int>(std::floor(position));
    const int next = std::min(k + 1, blocks - 1);
    const double fraction = position - k;
    for (int e = 0; e < size; ++e) {
      const double a = source[offset + stride * k + e];
      const double b = source[offset + stride * next + e];
      target[offset + stride * i + e] = a + fraction * (b - a);
    }
  }
}

bool Converged(Ipopt::ApplicationReturnStatus status) {
  return status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
}

}  // namespace

void Validate(const NmpcOptions& options) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("NmpcOptions." + what);
  };
  require(options.step_s > 0.0, "step_s: expected > 0");
  require(options.horizon_steps >= 1, "horizon_steps: expected >= 1");
  require(options.wheelbase_m > 0.0, "wheelbase_m: expected > 0");
  const NmpcWeights& w = options.weights;
  require(w.state.minCoeff() >= 0.0, "weights.state: expected >= 0");
  require(w.terminal.minCoeff() >= 0.0, "weights.terminal: expected >= 0");
  require(w.control.minCoeff() > 0.0, "weights.control: expected > 0");
  require(w.steering_slack > 0.0, "weights.steering_slack: expected > 0");
  require(w.acceleration_slack > 0.0, "weights.acceleration_slack: expected > 0");
  const NmpcLimits& l = options.limits;
  require(l.steering_min_rad < l.steering_max_rad,
          "limits: expected steering_min_rad < steering_max_rad");
  require(l.acceleration_min_mps2 < l.acceleration_max_mps2,
          "limits: expected acceleration_min_mps2 < acceleration_max_mps2");
  require(l.steering_rate_min_radps < l.steering_rate_max_radps,
          "limits: expected steering_rate_min_radps < steering_rate_max_radps");
  require(options.solver.max_iterations >= 0, "solver.max_iterations: expected >= 0");
  require(options.solver.tolerance > 0.0, "solver.tolerance: expected > 0");
  require(options.solver.max_cpu_time_s > 0.0, "solver.max_cpu_time_s: expected > 0");
}

struct Nmpc::Impl {
  explicit Impl(const NmpcOptions& opts)
      : options(opts),
        layout{opts.horizon_steps},
        problem(new NmpcProblem(opts)),
        app(IpoptApplicationFactory()) {
    Ipopt::OptionsList& o = *app->Options();
    o.SetIntegerValue("print_level", opts.solver.print_level);
    o.SetStringValue("sb", "yes");  // no banner
    o.SetStringValue("linear_solver", opts.solver.linear_solver);
    o.SetIntegerValue("max_iter", opts.solver.max_iterations);
    o.SetNumericValue("tol", opts.solver.tolerance);
    o.SetNumericValue("max_cpu_time", opts.solver.max_cpu_time_s);
    o.SetIntegerValue("mumps_mem_percent", opts.solver.mumps_mem_percent);
    o.SetStringValue("mu_strategy", opts.solver.mu_strategy);
    auto accepted = [](bool ok, const std::string& field, const std::string& name) {
      if (!ok) {
        throw std::invalid_argument("NmpcOptions.solver." + field + ": Ipopt rejected option '" +
                                    name + "'");
      }
    };
    for (const auto& [name, value] : opts.solver.ipopt_string_options) {
      accepted(o.SetStringValue(name, value), "ipopt_string_options", name);
    }
    for (const auto& [name, value] : opts.solver.ipopt_numeric_options) {
      accepted(o.SetNumericValue(name, value), "ipopt_numeric_options", name);
    }
    for (const auto& [name, value] : opts.solver.ipopt_integer_options) {
      accepted(o.SetIntegerValue(name, value), "ipopt_integer_options", name);
    }
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      throw std::runtime_error("Nmpc: Ipopt failed to initialise");
    }
  }

  Iterate InitialGuess(const StateVector& x0, double elapsed_s) const;
  void SetWarmStartOptions(bool with_multipliers);
  void Publish(const StateVector& x0, const Iterate& guess, Ipopt::ApplicationReturnStatus status,
               double seconds);

  NmpcOptions options;
  Layout layout;
  Ipopt::SmartPtr<NmpcProblem> problem;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  bool has_previous = false;
  bool previous_has_multipliers = false;
  Iterate previous;
  NmpcSolution solution;
};

Iterate Nmpc::Impl::InitialGuess(const StateVector& x0, double elapsed_s) const {
  Iterate guess;
  guess.x.assign(layout.variables(), 0.0);
  const int steps = layout.steps;
  if (has_previous) {
    const double shift = std::max(0.0, elapsed_s / options.step_s);
    ShiftBlocks(previous.x, guess.x, 0, 7, 2, steps, shift);  // controls
    guess.x[layout.SteeringSlack()] = previous.x[layout.SteeringSlack()];
    guess.x[layout.AccelerationSlack()] = previous.x[layout.AccelerationSlack()];
    if (options.solver.warm_start_multipliers && previous_has_multipliers) {
      guess.z_lower.assign(layout.variables(), 0.0);
      guess.z_upper.assign(layout.variables(), 0.0);
      guess.lambda.assign(layout.constraints(), 0.0);
      ShiftBlocks(previous.z_lower, guess.z_lower, 0, 7, 7, steps, shift);
      ShiftBlocks(previous.z_upper, guess.z_upper, 0, 7, 7, steps, shift);
      for (int s = layout.SteeringSlack(); s < layout.variables(); ++s) {
        guess.z_lower[s] = previous.z_lower[s];
        guess.z_upper[s] = previous.z_upper[s];
      }
      ShiftBlocks(previous.lambda, guess.lambda, layout.DynamicsRow(0), 5, 5, steps, shift);
      ShiftBlocks(previous.lambda, guess.lambda, layout.SteeringRow(1), 2, 2, steps, shift);
      ShiftBlocks(previous.lambda, guess.lambda, layout.AccelerationRow(0), 2, 2, steps, shift);
    }
  }
  // States: roll the controls out from the measured state, so that the guess
  // satisfies the dynamics exactly.
  StateVector state = x0;
  const double rear_length_m = 0.5 * options.wheelbase_m;
  const double lookahead_s = nmpc_detail::LookaheadS(options);
  for (int i = 0; i < steps; ++i) {
    const Eigen::Map<const ControlVector> u(guess.x.data() + layout.Control(i));
    state = nmpc_detail::EulerStep(state, u, rear_length_m, lookahead_s, options.step_s);
    Eigen::Map<StateVector>(guess.x.data() + layout.State(i + 1)) = state;
  }
  return guess;
}

void Nmpc::Impl::SetWarmStartOptions(bool with_multipliers) {
  Ipopt::OptionsList& o = *app->Options();
  if (with_multipliers) {
    // A start close to the solution: keep it (small pushes) and start with a
    // small barrier parameter.
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-6);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
    o.SetNumericValue("mu_init", 1e-4);
  } else {
    o.SetStringValue("warm_start_init_point", "no");
    o.SetNumericValue("mu_init", 0.1);  // Ipopt's default
  }
}

void Nmpc::Impl::Publish(const StateVector& x0, const Iterate& guess,
                         Ipopt::ApplicationReturnStatus status, double seconds) {
  const bool have_result =
      problem->result().x.size() == static_cast<std::size_t>(layout.variables());
  const std::vector<double>& x = have_result ? problem->result().x : guess.x;
  NmpcSolution& s = solution;
  s.converged = have_result && Converged(status);
  s.ipopt_status = static_cast<int>(status);
  s.solve_time_s = seconds;
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  s.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  s.cost = problem->Cost(x.data());
  s.states.assign(1, FromVector(x0));
  s.controls.clear();
  for (int i = 0; i < layout.steps; ++i) {
    s.controls.push_back({x[layout.Control(i)], x[layout.Control(i) + 1]});
    s.states.push_back(FromVector(Eigen::Map<const StateVector>(x.data() + layout.State(i + 1))));
  }
  s.steering_slack = x[layout.SteeringSlack()];
  s.acceleration_slack = x[layout.AccelerationSlack()];

  // Only a converged solution seeds the next solve; after a failure the next
  // solve starts from the failed guess shifted, which is still the best
  // information available.
  has_previous = true;
  previous = have_result ? problem->result() : guess;
  previous_has_multipliers = have_result;
}

Nmpc::Nmpc(const NmpcOptions& options) {
  Validate(options);
  impl_ = std::make_unique<Impl>(options);
}

Nmpc::~Nmpc() = default;

const NmpcSolution& Nmpc::Solve(const NmpcState& state, const std::vector<ReferencePose>& reference,
                                double elapsed_s) {
  Impl& m = *impl_;
  const int steps = m.layout.steps;
  if (reference.size() != static_cast<std::size_t>(steps + 1)) {
    throw std::invalid_argument(
        "Nmpc::Solve: reference: expected horizon_steps + 1 = " + std::to_string(steps + 1) +
        " poses, got " + std::to_string(reference.size()));
  }
  const StateVector x0 = ToVector(state);
  // Headings continuous from the current one, so that a reference at
  // +179 deg and a car at -179 deg are 2 deg apart, not 358.
  std::vector<StateVector> targets;
  targets.reserve(reference.size());
  double heading = state.heading_rad;
  for (const ReferencePose& pose : reference) {
    heading += WrapAngle(pose.heading_rad - heading);
    targets.push_back((StateVector() << pose.x, pose.y, heading, pose.speed_mps, 0.0).finished());
  }

  const bool with_multipliers =
      m.has_previous && m.previous_has_multipliers && m.options.solver.warm_start_multipliers;
  const Iterate guess = m.InitialGuess(x0, elapsed_s);
  m.problem->Set(x0, targets, guess, with_multipliers);
  m.SetWarmStartOptions(with_multipliers);

  const auto start = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = m.app->OptimizeTNLP(m.problem);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.Publish(x0, guess, status, seconds);
  return m.solution;
}

void Nmpc::ResetWarmStart() { impl_->has_previous = false; }
const NmpcSolution& Nmpc::solution() const { return impl_->solution; }
const NmpcOptions& Nmpc::options() const { return impl_->options; }

}  // namespace gnep::tracker
