// The Ipopt backend of the NMPC: problem (18) as the sparse NLP of
// nmpc_problem.h, warm-started from the previous primal-dual solution
// shifted in time.
#include <algorithm>
#include <stdexcept>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "nmpc_backend.h"
#include "nmpc_problem.h"

namespace gnep::tracker::nmpc_detail {
namespace {

NmpcStatus from_ipopt(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return NmpcStatus::kOptimal;
    case Ipopt::Solved_To_Acceptable_Level:
      return NmpcStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded:
      return NmpcStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return NmpcStatus::kTimeLimit;
    case Ipopt::Infeasible_Problem_Detected:
      return NmpcStatus::kInfeasible;
    default:
      return NmpcStatus::kNumericalError;
  }
}

void apply_options(const NmpcIpoptOptions& opts, Ipopt::OptionsList& o) {
  o.SetIntegerValue("print_level", opts.print_level);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetStringValue("linear_solver", opts.linear_solver);
  o.SetIntegerValue("max_iter", opts.max_iterations);
  o.SetNumericValue("tol", opts.tolerance);
  o.SetNumericValue("max_cpu_time", opts.max_cpu_time_s);
  o.SetIntegerValue("mumps_mem_percent", opts.mumps_mem_percent);
  o.SetStringValue("mu_strategy", opts.mu_strategy);
  o.SetIntegerValue("min_refinement_steps", opts.min_refinement_steps);
  auto accepted = [](bool ok, const std::string& field, const std::string& name) {
    if (!ok) {
      throw std::invalid_argument("NmpcOptions.ipopt." + field + ": Ipopt rejected option '" + name + "'");
    }
  };
  for (const auto& [name, value] : opts.ipopt_string_options) {
    accepted(o.SetStringValue(name, value), "ipopt_string_options", name);
  }
  for (const auto& [name, value] : opts.ipopt_numeric_options) {
    accepted(o.SetNumericValue(name, value), "ipopt_numeric_options", name);
  }
  for (const auto& [name, value] : opts.ipopt_integer_options) {
    accepted(o.SetIntegerValue(name, value), "ipopt_integer_options", name);
  }
}

class IpoptBackend : public Backend {
 public:
  explicit IpoptBackend(const NmpcOptions& options)
      : options_(options),
        layout_{options.horizon_steps},
        problem_(new NmpcProblem(options)),
        app_(IpoptApplicationFactory()) {
    apply_options(options.ipopt, *app_->Options());
    if (app_->Initialize() != Ipopt::Solve_Succeeded) {
      throw std::runtime_error("Nmpc: Ipopt failed to initialise");
    }
  }

  void solve(const StateVector& initial_state, const std::vector<StateVector>& targets, double elapsed_s,
             NmpcSolution& out) override {
    const bool with_multipliers = has_previous_ && previous_has_multipliers_ && options_.ipopt.warm_start_multipliers;
    const Iterate guess = initial_guess(initial_state, elapsed_s, with_multipliers);
    problem_->set_data(initial_state, targets, guess, with_multipliers);
    set_warm_start_options(with_multipliers);
    const Ipopt::ApplicationReturnStatus status = app_->OptimizeTNLP(problem_);
    publish(initial_state, guess, status, out);
  }

  void reset_warm_start() override { has_previous_ = false; }

 private:
  Iterate initial_guess(const StateVector& x0, double elapsed_s, bool with_multipliers) const;
  void set_warm_start_options(bool with_multipliers);
  void publish(const StateVector& x0, const Iterate& guess, Ipopt::ApplicationReturnStatus status, NmpcSolution& out);

  NmpcOptions options_;
  Layout layout_;
  Ipopt::SmartPtr<NmpcProblem> problem_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  bool has_previous_ = false;
  bool previous_has_multipliers_ = false;
  Iterate previous_;
};

Iterate IpoptBackend::initial_guess(const StateVector& x0, double elapsed_s, bool with_multipliers) const {
  Iterate guess;
  guess.x.assign(layout_.variables(), 0.0);
  const int steps = layout_.steps;
  if (has_previous_) {
    const double shift = std::max(0.0, elapsed_s / options_.step_s);
    shift_blocks(previous_.x.data(), guess.x.data(), 0, 7, 2, steps, shift);  // controls
    guess.x[layout_.steering_slack()] = previous_.x[layout_.steering_slack()];
    guess.x[layout_.acceleration_slack()] = previous_.x[layout_.acceleration_slack()];
    if (with_multipliers) {
      guess.z_lower.assign(layout_.variables(), 0.0);
      guess.z_upper.assign(layout_.variables(), 0.0);
      guess.lambda.assign(layout_.constraints(), 0.0);
      shift_blocks(previous_.z_lower.data(), guess.z_lower.data(), 0, 7, 7, steps, shift);
      shift_blocks(previous_.z_upper.data(), guess.z_upper.data(), 0, 7, 7, steps, shift);
      for (int s = layout_.steering_slack(); s < layout_.variables(); ++s) {
        guess.z_lower[s] = previous_.z_lower[s];
        guess.z_upper[s] = previous_.z_upper[s];
      }
      const double* lambda = previous_.lambda.data();
      shift_blocks(lambda, guess.lambda.data(), layout_.dynamics_row(0), 5, 5, steps, shift);
      shift_blocks(lambda, guess.lambda.data(), layout_.steering_row(1), 2, 2, steps, shift);
      shift_blocks(lambda, guess.lambda.data(), layout_.acceleration_row(0), 2, 2, steps, shift);
    }
  }
  // States: roll the controls out from the measured state, so that the guess
  // satisfies the dynamics exactly.
  StateVector state = x0;
  const double rear_length_m = 0.5 * options_.wheelbase_m;
  const double lookahead_s = lookahead_time_s(options_);
  for (int i = 0; i < steps; ++i) {
    const Eigen::Map<const ControlVector> u(guess.x.data() + layout_.control(i));
    state = euler_step(state, u, rear_length_m, lookahead_s, options_.step_s);
    Eigen::Map<StateVector>(guess.x.data() + layout_.state(i + 1)) = state;
  }
  return guess;
}

void IpoptBackend::set_warm_start_options(bool with_multipliers) {
  Ipopt::OptionsList& o = *app_->Options();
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

void IpoptBackend::publish(const StateVector& x0, const Iterate& guess, Ipopt::ApplicationReturnStatus status,
                           NmpcSolution& out) {
  const bool have_result = problem_->result().x.size() == static_cast<std::size_t>(layout_.variables());
  const std::vector<double>& x = have_result ? problem_->result().x : guess.x;
  out.backend = NmpcBackend::kIpopt;
  out.status = have_result ? from_ipopt(status) : NmpcStatus::kNumericalError;
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
  out.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  out.qp_iterations = 0;
  out.cost = problem_->cost(x.data());
  out.states.assign(1, to_nmpc_state(x0));
  out.controls.clear();
  for (int i = 0; i < layout_.steps; ++i) {
    out.controls.push_back({x[layout_.control(i)], x[layout_.control(i) + 1]});
    out.states.push_back(to_nmpc_state(Eigen::Map<const StateVector>(x.data() + layout_.state(i + 1))));
  }
  out.steering_slack = x[layout_.steering_slack()];
  out.acceleration_slack = x[layout_.acceleration_slack()];

  // After a budget hit the next solve starts from the last iterate, shifted:
  // still the best information available. After a numerical failure it
  // starts from the primal guess alone.
  has_previous_ = true;
  previous_ = have_result ? problem_->result() : guess;
  previous_has_multipliers_ = have_result && out.status != NmpcStatus::kNumericalError;
}

}  // namespace

std::unique_ptr<Backend> make_ipopt_backend(const NmpcOptions& options) {
  return std::make_unique<IpoptBackend>(options);
}

}  // namespace gnep::tracker::nmpc_detail
