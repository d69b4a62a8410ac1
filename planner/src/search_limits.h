// Internal: what both branch-and-bound searches (bnb, bnb-classic) share:
// the pruning threshold that the gap tolerances of SolverSettings give, the
// node and time limits, and the status a finished search reports.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "gnep/planner/solver.h"

namespace gnep::planner::detail {

class SearchLimits {
 public:
  explicit SearchLimits(const SolverSettings& settings)
      : settings_(settings), start_(std::chrono::steady_clock::now()) {}

  const SolverSettings& settings() const { return settings_; }

  // Nodes whose bound reaches this cannot improve the incumbent by more than
  // the gap tolerances.
  double prune_threshold(double incumbent) const {
    if (std::isinf(incumbent)) return incumbent;
    return incumbent - std::max(settings_.absolute_gap, settings_.relative_gap * std::abs(incumbent));
  }

  // True from the first call at which a limit is reached on.
  bool stopped(int64_t nodes) {
    if (reason_ != SolveStatus::Optimal) return true;
    if (settings_.node_limit >= 0 && nodes >= settings_.node_limit)
      reason_ = SolveStatus::NodeLimitWithIncumbent;
    else if (elapsed() > settings_.time_limit_s)
      reason_ = SolveStatus::TimeLimitWithIncumbent;
    return reason_ != SolveStatus::Optimal;
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  SolveStatus status(bool found, bool numerical_error) const {
    if (numerical_error) return SolveStatus::NumericalError;
    if (reason_ == SolveStatus::Optimal) return found ? SolveStatus::Optimal : SolveStatus::Infeasible;
    if (reason_ == SolveStatus::TimeLimitWithIncumbent)
      return found ? SolveStatus::TimeLimitWithIncumbent : SolveStatus::TimeLimitNoIncumbent;
    return found ? SolveStatus::NodeLimitWithIncumbent : SolveStatus::NodeLimitNoIncumbent;
  }

 private:
  const SolverSettings settings_;
  const std::chrono::steady_clock::time_point start_;
  SolveStatus reason_ = SolveStatus::Optimal;  // Optimal = no limit reached
};

}  // namespace gnep::planner::detail
