// Tests of the identification of the planner's lateral model (7)
// (tools/identify_lateral_fit.cpp) and of the committed defaults it produced.
#include "identify_lateral_fit.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "gnep/planner/mpc_problem.h"

namespace gnep::identify {
namespace {

planner::ModelParams lateral(double omega_n, double zeta, double gain) {
  planner::ModelParams p;
  p.omega_n_radps = omega_n;
  p.zeta = zeta;
  p.lateral_gain = gain;
  return p;
}

std::vector<LateralRecord> model_records(const planner::ModelParams& truth, double lane_noise, double rate_noise) {
  std::vector<LateralRecord> records;
  for (std::uint64_t seed : {1u, 2u}) {
    ModelLateralPlant plant(truth, lane_noise, rate_noise, seed);
    records.push_back(record_responses(plant, {}, seed));
  }
  return records;
}

std::vector<LateralRecord> tracker_records(const std::vector<double>& speeds, const std::vector<std::uint64_t>& seeds) {
  std::vector<LateralRecord> records;
  for (double v : speeds) {
    for (std::uint64_t seed : seeds) {
      TrackerLateralPlant plant(tracker::SilTrackerOptions{}, v, 100 * seed + static_cast<std::uint64_t>(v));
      records.push_back(record_responses(plant, {}, seed));
    }
  }
  return records;
}

// Slow pole of (7) (rate of the dominant mode, 1/s).
double slow_pole(const planner::ModelParams& p) {
  const double z = p.zeta;
  return z >= 1.0 ? p.omega_n_radps * (z - std::sqrt(z * z - 1.0)) : p.omega_n_radps * z;
}

// The prediction of a noise-free record of (7) by (7) itself is exact: checks
// the superposition against stepping the model through every command.
TEST(IdentifyLateral, ModelPredictsItsOwnRecordExactly) {
  const planner::ModelParams truth = lateral(2.3, 0.8, 1.0);
  const PredictionErrors e = prediction_errors(model_records(truth, 0.0, 0.0), truth, {});
  ASSERT_GT(e.one_step.size(), 2000u);
  ASSERT_GT(e.horizon.size(), 30000u);
  EXPECT_LT(summarise(e.one_step).max, 1e-12);
  EXPECT_LT(summarise(e.horizon).max, 1e-12);
  EXPECT_GT(summarise(prediction_errors(model_records(truth, 0.0, 0.0), lateral(2.0, 0.8, 1.0), {}).horizon).max, 0.01);
}

// One 0.4 s step of the error computation equals the planner's own ZOH step
// of dt_h = 0.4 s when the command is held over it.
TEST(IdentifyLateral, OneStepErrorIsThePlannersZohStep) {
  const planner::ModelParams p = lateral(1.8, 1.1, 1.0);
  LateralRecord r;
  r.lane = {0.2, 0.0, 0.0, 0.0, 0.7};
  r.lane_rate = {0.3, 0.0, 0.0, 0.0, 0.0};
  r.command = {1.0, 1.0, 1.0, 1.0};
  const planner::LinearModel d = planner::discretize_zoh(p, 0.4);
  planner::State x = planner::State::Zero();
  x(planner::kL) = 0.2;
  x(planner::kLdot) = 0.3;
  const double expected = (d.A * x + d.B * planner::Control(0.0, 1.0))(planner::kL);
  const PredictionErrors e = prediction_errors({r}, p, {});
  ASSERT_EQ(e.one_step.size(), 1u);
  EXPECT_NEAR(e.one_step[0], expected - 0.7, 1e-12);
  EXPECT_TRUE(e.horizon.empty());  // no 8 s of record ahead
}

// A plant that is (7) with measurement noise: the fit recovers its
// parameters (underdamped and overdamped cases), K_l included.
TEST(IdentifyLateral, RecoversTheParametersOfAPlantThatIsModel7) {
  for (const planner::ModelParams& truth : {lateral(2.3, 0.8, 1.0), lateral(1.6, 1.5, 0.97)}) {
    const std::vector<LateralRecord> records = model_records(truth, 0.003, 0.01);
    FitOptions options;
    const FitResult f = fit_lateral_model(records, lateral(1.0, 1.0, 1.0), options, {});
    EXPECT_EQ(f.status, FitStatus::kConverged);
    EXPECT_NEAR(f.params.omega_n_radps, truth.omega_n_radps, 0.03 * truth.omega_n_radps);
    EXPECT_NEAR(f.params.zeta, truth.zeta, 0.03 * truth.zeta);
    EXPECT_NEAR(f.params.lateral_gain, truth.lateral_gain, 0.005);
    // The residual is the noise's: no larger than the true parameters', and
    // smaller only by what three parameters can absorb of 240 s of noise
    // (overlapping horizons make the errors strongly correlated: 2.4 % here).
    const double truth_rms = std::sqrt(mean_square_error(records, truth, {}, FitCriterion::kHorizon));
    EXPECT_LE(f.rms, truth_rms + 1e-9);
    EXPECT_GE(f.rms, 0.95 * truth_rms);
  }
}

TEST(IdentifyLateral, CommandsFlipOnlyWhenAdmissibleAndSomeReverseAChangeUnderWay) {
  TrackerLateralPlant plant(tracker::SilTrackerOptions{}, 11.0, 7);
  const ExperimentOptions options;
  const LateralRecord r = record_responses(plant, options, 3);
  int flips = 0, reversals_under_way = 0;
  for (std::size_t k = 1; k < r.command.size(); ++k) {
    if (r.command[k] == r.command[k - 1]) continue;
    ++flips;
    // (9): the previous command may change only near its lane.
    EXPECT_LE(std::abs(r.lane[k] - r.command[k - 1]), options.lane_tolerance) << "flip at step " << k;
    if (std::abs(r.lane_rate[k]) > 0.05) ++reversals_under_way;
  }
  EXPECT_GE(flips, 15);
  EXPECT_GE(reversals_under_way, 3);
}

// The committed defaults are what the identification gives on the committed
// tracker: on a subset of the tool's runs (3 speeds, 2 seeds), the defaults'
// horizon residual is within 3 % of the best fit's, and the fitted slow pole
// (the direction the residual pins down) within 5 % of the defaults'. The
// pre-issue-10 guess (1.5, 1.0) must do clearly worse, so that the test
// cannot pass on any parameters at all.
TEST(IdentifyLateral, CommittedDefaultsAreTheTrackersIdentifiedModel) {
  const std::vector<LateralRecord> records = tracker_records({5.0, 11.0, 17.0}, {1, 2});
  const planner::ModelParams defaults;
  FitOptions options;
  options.fit_lateral_gain = false;
  const FitResult f = fit_lateral_model(records, defaults, options, {});
  const double defaults_rms = std::sqrt(mean_square_error(records, defaults, {}, FitCriterion::kHorizon));
  EXPECT_LE(defaults_rms, 1.03 * f.rms);
  EXPECT_NEAR(slow_pole(f.params), slow_pole(defaults), 0.05 * slow_pole(defaults));
  EXPECT_EQ(defaults.lateral_gain, 1.0);

  const double guess_rms = std::sqrt(mean_square_error(records, lateral(1.5, 1.0, 1.0), {}, FitCriterion::kHorizon));
  EXPECT_GT(guess_rms, 3.0 * defaults_rms);
  // The figure of the closing note, on this subset: one-step (0.4 s)
  // error p99 (tool, all runs: 0.018 lane with the defaults).
  const PredictionErrors e = prediction_errors(records, defaults, {});
  EXPECT_LT(summarise(e.one_step).p99, 0.025);
}

TEST(IdentifyLateral, FittedGainIsOneOnTheTracker) {
  const std::vector<LateralRecord> records = tracker_records({8.0, 14.0}, {3});
  const FitResult f = fit_lateral_model(records, planner::ModelParams{}, {}, {});
  EXPECT_NEAR(f.params.lateral_gain, 1.0, 0.005);
}

TEST(IdentifyLateral, RejectsAGridThatIsNotAMultipleOfTheRecordStep) {
  const std::vector<LateralRecord> records = model_records(lateral(2.0, 1.0, 1.0), 0.0, 0.0);
  PredictionOptions bad;
  bad.grid_dt_s = 0.25;
  EXPECT_THROW(prediction_errors(records, planner::ModelParams{}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::identify
