// What the two NMPC backends (nmpc_ipopt.*, nmpc_rti.*) share: the
// interface Nmpc drives, the time shift of a previous solution, and the
// rollout of controls through the prediction model. Internal to the tracker
// library.
#pragma once

#include <memory>
#include <vector>

#include "gnep/tracker/nmpc.h"
#include "nmpc_model.h"

namespace gnep::tracker::nmpc_detail {

class Backend {
 public:
  virtual ~Backend() = default;
  // One solve of (18): X_0 = initial_state, targets X_0^ref..X_T^ref (headings
  // already unwrapped, steering entry the reference steering), elapsed_s since
  // the previous solve(). Fills everything in `out` but the timing.
  virtual void solve(const StateVector& initial_state, const std::vector<StateVector>& targets, double elapsed_s,
                     NmpcSolution& out) = 0;
  // The next solve() starts cold (zero controls).
  virtual void reset_warm_start() = 0;
};

std::unique_ptr<Backend> make_ipopt_backend(const NmpcOptions& options);
std::unique_ptr<Backend> make_rti_backend(const NmpcOptions& options);

// Copies `blocks` blocks of `size` values, `stride` apart from `offset`,
// taking block i from the fractional position i + shift of the source
// (linear interpolation, held at the last block): the previous solution as
// seen `shift` steps later.
void shift_blocks(const double* source, double* target, int offset, int stride, int size, int blocks, double shift);

// h of the prediction model (nmpc_model.h) for these options.
inline double lookahead_time_s(const NmpcOptions& options) {
  return options.direction_at_midpoint ? 0.5 * options.step_s : 0.0;
}

// X_1..X_T from X_0 under controls u_0..u_{T-1} (stored [a_0, omega_0, a_1,
// ...]); states[0] = X_0.
void roll_out(const NmpcOptions& options, const StateVector& initial_state, const double* controls,
              std::vector<StateVector>& states);

// (18a) for states X_0..X_T, controls as in RollOut and the two slacks.
double tracking_cost(const NmpcOptions& options, const std::vector<StateVector>& states, const double* controls,
                     const std::vector<StateVector>& targets, double steering_slack, double acceleration_slack);

NmpcState to_nmpc_state(const StateVector& v);

}  // namespace gnep::tracker::nmpc_detail
