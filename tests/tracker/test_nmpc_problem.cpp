// Problem (18) as an Ipopt TNLP: the hand-coded gradient, Jacobian and
// Hessian of the Lagrangian are checked with Ipopt's own derivative checker
// (derivative_test second-order, its default tolerance 1e-4) at random
// points.
#include "nmpc_problem.h"

#include <cstdarg>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <IpIpoptApplication.hpp>

namespace gnep::tracker::nmpc_detail {
namespace {

// Collects everything Ipopt prints.
class StringJournal : public Ipopt::Journal {
 public:
  StringJournal() : Ipopt::Journal("capture", Ipopt::J_ITERSUMMARY) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override { text += str; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format, va_list ap) override {
    char buffer[4096];
    std::vsnprintf(buffer, sizeof buffer, format, ap);
    text += buffer;
  }
  void FlushBufferImpl() override {}
};

double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53;
}

std::vector<StateVector> reference_states(int steps) {
  std::vector<StateVector> ref;
  for (int j = 0; j <= steps; ++j) {
    ref.push_back((StateVector() << 8.0 * (j - 5.5), 0.3 * (j - 5.5), 0.05 * j, 16.0, 0.0).finished());
  }
  return ref;
}

// A point near the reference, well inside the variable bounds, with every
// nonlinearity active (non-zero heading, speed and steering at every stage).
// Near the reference the objective is small, so Ipopt's forward differences
// are not drowned in rounding error.
Iterate random_point(const Layout& layout, const NmpcOptions& options, const std::vector<StateVector>& reference,
                     std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Iterate it;
  it.x.resize(layout.variables());
  for (int i = 0; i < layout.steps; ++i) {
    it.x[layout.control(i)] = uniform(g, -2.0, 2.0);
    it.x[layout.control(i) + 1] =
        uniform(g, 0.8 * options.limits.steering_rate_min_radps, 0.8 * options.limits.steering_rate_max_radps);
    const int s = layout.state(i + 1);
    const StateVector& r = reference[i + 1];
    it.x[s + kX] = r(kX) + uniform(g, -0.3, 0.3);
    it.x[s + kY] = r(kY) + uniform(g, -0.3, 0.3);
    it.x[s + kHeading] = r(kHeading) + uniform(g, -0.1, 0.1);
    it.x[s + kSpeed] = r(kSpeed) + uniform(g, -1.0, 1.0);
    it.x[s + kSteer] = uniform(g, -0.45, 0.45);
  }
  it.x[layout.steering_slack()] = uniform(g, 0.005, 0.02);
  it.x[layout.acceleration_slack()] = uniform(g, 0.005, 0.02);
  return it;
}

// Runs the derivative checker on `problem` at its starting point and returns
// Ipopt's output.
std::string run_derivative_checker(const Ipopt::SmartPtr<NmpcProblem>& problem) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("derivative_test", "second-order");
  // Ipopt checks at a random point within point_perturbation_radius (default
  // 10) of the start; with 10 rad headings and steering angles tan() is
  // wild. Check exactly at our own random point instead.
  app->Options()->SetNumericValue("point_perturbation_radius", 0.0);
  app->Options()->SetIntegerValue("max_iter", 0);
  // Check at the given point: do not push it into the interior first.
  app->Options()->SetNumericValue("bound_push", 1e-12);
  Ipopt::SmartPtr<StringJournal> journal = new StringJournal;
  app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
  EXPECT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
  app->OptimizeTNLP(Ipopt::GetRawPtr(problem));
  return journal->text;
}

class TrackerNmpcProblemDerivatives : public ::testing::TestWithParam<bool> {};

// Both discretisations: the midpoint direction (default) and plain Euler.
TEST_P(TrackerNmpcProblemDerivatives, DerivativeCheckerFindsNoErrors) {
  NmpcOptions options;
  options.direction_at_midpoint = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    Ipopt::SmartPtr<NmpcProblem> problem = new NmpcProblem(options);
    const StateVector x0 = (StateVector() << -44.0, -1.6, 0.0, 15.0, 0.1).finished();
    const std::vector<StateVector> ref = reference_states(options.horizon_steps);
    problem->set_data(x0, ref, random_point(problem->layout(), options, ref, seed), false);
    const std::string output = run_derivative_checker(problem);
    EXPECT_NE(output.find("Starting derivative checker for second derivatives"), std::string::npos) << output;
    EXPECT_NE(output.find("No errors detected by derivative checker."), std::string::npos) << "seed " << seed << ":\n"
                                                                                           << output;
  }
}

INSTANTIATE_TEST_SUITE_P(Discretisation, TrackerNmpcProblemDerivatives, ::testing::Values(true, false));

// The checker is not vacuous: a Hessian with one wrong entry is caught.
class WrongHessian : public NmpcProblem {
 public:
  using NmpcProblem::NmpcProblem;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    const bool ok = NmpcProblem::eval_h(n, x, new_x, obj_factor, m, lambda, new_lambda, nele_hess, iRow, jCol, values);
    if (values != nullptr) values[nele_hess / 2] += 0.5;
    return ok;
  }
};

TEST(TrackerNmpcProblem, DerivativeCheckerCatchesAWrongHessian) {
  const NmpcOptions options;
  Ipopt::SmartPtr<NmpcProblem> problem = new WrongHessian(options);
  const std::vector<StateVector> ref = reference_states(options.horizon_steps);
  problem->set_data(ref[0], ref, random_point(problem->layout(), options, ref, 9), false);
  const std::string output = run_derivative_checker(problem);
  EXPECT_NE(output.find("Derivative checker detected"), std::string::npos) << output;
}

// The declared structure is minimal: at a generic point (random x and
// multipliers) every declared entry of the Jacobian and of the Hessian of the
// Lagrangian is non-zero. With the derivative checker above (which flags
// entries missing from the structure) the structure is exactly right.
TEST(TrackerNmpcProblem, EveryDeclaredNonzeroIsNonzero) {
  const NmpcOptions options;
  NmpcProblem problem(options);
  const Layout& layout = problem.layout();
  const std::vector<StateVector> ref = reference_states(options.horizon_steps);
  const Iterate point = random_point(layout, options, ref, 11);
  problem.set_data((StateVector() << -44.0, -1.6, 0.0, 15.0, 0.1).finished(), ref, point, false);
  Ipopt::Index n, m, nnz_jac, nnz_hess;
  Ipopt::TNLP::IndexStyleEnum style;
  ASSERT_TRUE(problem.get_nlp_info(n, m, nnz_jac, nnz_hess, style));
  std::mt19937_64 g(12);
  std::vector<double> lambda(m);
  for (double& l : lambda) l = uniform(g, 0.5, 2.0) * (g() % 2 == 0 ? 1.0 : -1.0);
  std::vector<double> jac(nnz_jac), hess(nnz_hess);
  ASSERT_TRUE(problem.eval_jac_g(n, point.x.data(), true, m, nnz_jac, nullptr, nullptr, jac.data()));
  ASSERT_TRUE(
      problem.eval_h(n, point.x.data(), true, 1.0, m, lambda.data(), true, nnz_hess, nullptr, nullptr, hess.data()));
  for (int k = 0; k < nnz_jac; ++k) EXPECT_NE(jac[k], 0.0) << "Jacobian entry " << k;
  for (int k = 0; k < nnz_hess; ++k) EXPECT_NE(hess[k], 0.0) << "Hessian entry " << k;
  // Per stage: dynamics 5 + 2 (u) + 13 (X_i, not for i = 0); (18c) and (18d)
  // 4 each. Hessian: 2 (u) + 5 + 3 (X_j, the 3 only where X_j feeds a stage)
  // per stage, plus the two slacks.
  const int t = options.horizon_steps;
  EXPECT_EQ(nnz_jac, 7 * t + 13 * (t - 1) + 8 * t);
  EXPECT_EQ(nnz_hess, 7 * t + 3 * (t - 1) + 2);
}

TEST(TrackerNmpcProblem, LayoutIsDenseAndDisjoint) {
  const Layout layout{11};
  EXPECT_EQ(layout.variables(), 79);
  EXPECT_EQ(layout.constraints(), 99);
  EXPECT_EQ(layout.state(1), 2);
  EXPECT_EQ(layout.control(1), 7);
  EXPECT_EQ(layout.state(11) + 5, layout.steering_slack());
  EXPECT_EQ(layout.dynamics_row(10) + 5, layout.steering_row(1));
  EXPECT_EQ(layout.steering_row(11) + 2, layout.acceleration_row(0));
  EXPECT_EQ(layout.acceleration_row(10) + 2, layout.constraints());
}

// The cost is (18a): zero at the reference with zero controls and slacks.
TEST(TrackerNmpcProblem, CostIsZeroOnTheReference) {
  const NmpcOptions options;
  NmpcProblem problem(options);
  const std::vector<StateVector> ref = reference_states(options.horizon_steps);
  Iterate start;
  start.x.assign(problem.layout().variables(), 0.0);
  for (int j = 1; j <= options.horizon_steps; ++j) {
    for (int c = 0; c < 5; ++c) start.x[problem.layout().state(j) + c] = ref[j](c);
  }
  problem.set_data(ref[0], ref, start, false);
  EXPECT_EQ(problem.cost(start.x.data()), 0.0);
  start.x[problem.layout().steering_slack()] = 0.1;
  EXPECT_NEAR(problem.cost(start.x.data()), options.weights.steering_slack * 0.01, 1e-9);
}

}  // namespace
}  // namespace gnep::tracker::nmpc_detail
