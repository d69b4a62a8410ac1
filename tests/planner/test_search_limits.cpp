// SearchLimits (planner/src/search_limits.h): what both B&B searches share
// about limits, failed node QPs and the report a finished search gives.
#include "search_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace gnep::planner::detail {
namespace {

SearchLimits::Outcome with_incumbent(double incumbent, double least_other_bound) {
  SearchLimits::Outcome o;
  o.found = true;
  o.nodes = 7;
  o.qp_solves = 9;
  o.incumbent = incumbent;
  o.least_other_bound = least_other_bound;
  return o;
}

TEST(planner_search_limits, PruneThresholdIsTheIncumbentLessTheLargerGapTolerance) {
  SolverOptions s;
  s.absolute_gap = 1e-3;
  s.relative_gap = 1e-2;
  const SearchLimits limits(s);
  EXPECT_DOUBLE_EQ(limits.prune_threshold(50.0), 50.0 - 0.5);   // relative wins
  EXPECT_DOUBLE_EQ(limits.prune_threshold(0.01), 0.01 - 1e-3);  // absolute wins
  EXPECT_TRUE(std::isinf(limits.prune_threshold(kInf)));
}

TEST(planner_search_limits, NodeLimitStopsAndKeepsTheIncumbent) {
  SolverOptions s;
  s.node_limit = 3;
  SearchLimits limits(s);
  EXPECT_FALSE(limits.stopped(2));
  EXPECT_TRUE(limits.stopped(3));
  EXPECT_TRUE(limits.stopped(0));  // once stopped, stays stopped
  SolveInfo info;
  limits.report(with_incumbent(10.0, 8.0), &info);
  EXPECT_EQ(info.status, SolveStatus::kNodeLimitWithIncumbent);
  EXPECT_DOUBLE_EQ(info.bound, 8.0);
  EXPECT_DOUBLE_EQ(info.gap, 0.2);
}

TEST(planner_search_limits, ACompleteSearchIsOptimalWithTheIncumbentAsItsBound) {
  SearchLimits limits{SolverOptions{}};
  SolveInfo info;
  limits.report(with_incumbent(10.0, kInf), &info);
  EXPECT_EQ(info.status, SolveStatus::kOptimal);
  EXPECT_DOUBLE_EQ(info.objective, 10.0);
  EXPECT_DOUBLE_EQ(info.bound, 10.0);
  EXPECT_EQ(info.gap, 0.0);
  EXPECT_EQ(info.nodes, 7);
  EXPECT_EQ(info.qp_solves, 9);
  EXPECT_TRUE(info.message.empty());
}

TEST(planner_search_limits, AnInfeasibleNodeQpIsCountedAndMakesTheSolveANumericalError) {
  SearchLimits limits{SolverOptions{}};
  EXPECT_FALSE(limits.node_failed(QpStatus::kOptimal));
  EXPECT_FALSE(limits.node_failed(QpStatus::kCutoff));
  EXPECT_TRUE(limits.node_failed(QpStatus::kInfeasible));
  EXPECT_TRUE(limits.node_failed(QpStatus::kInfeasible));
  SolveInfo info;
  limits.report(with_incumbent(10.0, kInf), &info);
  EXPECT_EQ(info.status, SolveStatus::kNumericalError);
  EXPECT_EQ(info.infeasible_nodes, 2);
  EXPECT_NE(info.message.find("2 node QP(s) reported infeasible"), std::string::npos) << info.message;
}

TEST(planner_search_limits, OtherNodeFailuresAreNumericalErrorsWithoutAnInfeasibleCount) {
  for (const QpStatus st : {QpStatus::kIterationLimit, QpStatus::kNotConvex}) {
    SearchLimits limits{SolverOptions{}};
    EXPECT_TRUE(limits.node_failed(st));
    SolveInfo info;
    limits.report(with_incumbent(10.0, kInf), &info);
    EXPECT_EQ(info.status, SolveStatus::kNumericalError);
    EXPECT_EQ(info.infeasible_nodes, 0);
    EXPECT_EQ(info.message, "a node QP failed; any incumbent is not proven optimal");
  }
}

TEST(planner_search_limits, NoIncumbentWithoutLaneSequencesSaysWhy) {
  SearchLimits limits{SolverOptions{}};
  SearchLimits::Outcome o;
  o.no_lane_sequence = true;
  SolveInfo info;
  limits.report(o, &info);
  EXPECT_EQ(info.status, SolveStatus::kInfeasible);
  EXPECT_EQ(info.message, "no lane-command sequence satisfies (9)");
  EXPECT_TRUE(std::isinf(info.objective));
}

}  // namespace
}  // namespace gnep::planner::detail
