// Internal: the state over the horizon as an affine function of the inputs,
// x_k = free_k + sum_{j<k} markov[k-1-j] u_j (markov[m] = A^m B).
#pragma once

#include <vector>

#include "gnep/planner/mpc_problem.h"

namespace gnep::planner::detail {

struct HorizonResponse {
  LinearModel model;                // discrete model at dt_h
  std::vector<State> free;          // k = 0..T, zero inputs
  std::vector<InputMatrix> markov;  // m = 0..T-1

  HorizonResponse(const MpcProblem& problem);
  // d x_k[component] / d u_j[input]  (0 for j >= k)
  double gain(int k, int j, int component, int input) const {
    return j < k ? markov[static_cast<size_t>(k - 1 - j)](component, input) : 0.0;
  }
  // Interval of x_k[component] when input `input` ranges over [lo, hi] at
  // every step and the other input is zero.
  void range(int k, int component, int input, double lo, double hi, double* min, double* max) const;
};

}  // namespace gnep::planner::detail
