// System identification of the planner's lateral model (7) from lane-command
// step responses, shared by tools/identify_lateral.cpp and its unit test.
//
// The planner re-initialises (7) at every planning step from the observed lane
// position l and lane rate l_dot and predicts l over its horizon on the
// dt_h grid. So the quantity identified here is that prediction: from every
// observed state of a recorded run, (7) is propagated under the lane commands
// the run actually applied, and compared with the recorded l at each grid
// point of the horizon.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "gnep/planner/vehicle_model.h"
#include "gnep/tracker/road_frame.h"
#include "gnep/tracker/sil_tracker.h"

namespace gnep::identify {

// What the planner sees of a vehicle's lateral state at the start of a step.
struct LateralObservation {
  double lane = 0.0;       // l (lane units)
  double lane_rate = 0.0;  // l_dot (lane units/s)
};

// A plant driven by a lane command at a held speed.
class LateralPlant {
 public:
  virtual ~LateralPlant() = default;
  virtual LateralObservation observe() const = 0;
  virtual void step(double lane_command, double dt_s) = 0;
};

// The SiL tracker (model (20), steering law (21), RK4, seeded noise) on a
// straight road. Observed as cosim does (cosim/cav_plant.cpp): l from the
// position, l_dot = v sin(heading relative to the road) / lane width. The
// speed is held near its start value by a proportional acceleration command.
class TrackerLateralPlant : public LateralPlant {
 public:
  TrackerLateralPlant(const tracker::SilTrackerOptions& options, double speed_mps, std::uint64_t seed);
  LateralObservation observe() const override;
  void step(double lane_command, double dt_s) override;
  const tracker::SilTracker& tracker() const { return tracker_; }

 private:
  tracker::StraightRoad road_;
  tracker::SilTracker tracker_;
  double speed_mps_;
};

// Model (7) itself, propagated exactly, with optional Gaussian noise on l and
// l_dot after each step: the plant whose parameters a fit must recover.
class ModelLateralPlant : public LateralPlant {
 public:
  ModelLateralPlant(const planner::ModelParams& params, double lane_noise_std, double rate_noise_std,
                    std::uint64_t seed);
  LateralObservation observe() const override { return state_; }
  void step(double lane_command, double dt_s) override;

 private:
  planner::ModelParams params_;
  double lane_noise_std_;
  double rate_noise_std_;
  tracker::StandardNormalSource normals_;
  LateralObservation state_;
};

// How a run commands lane changes. The command flips between lanes 0 and 1;
// as under (9) it may flip only once l is within lane_tolerance of the current
// command, and then waits a dwell drawn (seeded) from dwell_choices_s. A dwell
// of 0 reverses a change that is still under way, as the planner may.
struct ExperimentOptions {
  double duration_s = 120.0;
  double dt_s = 0.1;            // SUMO's default step
  double first_change_s = 2.0;  // lane keeping before the first change
  double lane_tolerance = 0.1;  // delta_l of (9), MpcParams' default
  std::vector<double> dwell_choices_s = {0.0, 0.0, 0.4, 1.2, 3.0, 6.0};
};

// One run, sampled at dt_s: observation k at t = k dt_s (size N+1) and the
// command applied over [t_k, t_k + dt_s) (size N).
struct LateralRecord {
  std::string label;
  double speed_mps = 0.0;
  std::uint64_t seed = 0;
  double dt_s = 0.1;
  std::vector<double> lane;
  std::vector<double> lane_rate;
  std::vector<double> command;
};

LateralRecord record_responses(LateralPlant& plant, const ExperimentOptions& options, std::uint64_t schedule_seed);

// The planner's prediction grid: dt_h and T.
struct PredictionOptions {
  double grid_dt_s = 0.4;
  int horizon_steps = 20;
};

// Signed errors (model minus record, lane units) of (7)'s prediction of l.
// one_step: at the first grid point (dt_h ahead) from every observed state;
// horizon: at every grid point 1..T from every observed state that has a full
// horizon of record ahead of it. The model holds each command over the
// record's step, which is the zero-order hold of the planner.
struct PredictionErrors {
  std::vector<double> one_step;
  std::vector<double> horizon;
};

PredictionErrors prediction_errors(const std::vector<LateralRecord>& records, const planner::ModelParams& params,
                                   const PredictionOptions& options);

// What the fit minimises: the mean squared one-step error, or the mean
// squared error over every grid point of the horizon (pooled).
enum class FitCriterion { kOneStep, kHorizon };
std::string to_string(FitCriterion criterion);

// The mean of the squared errors the criterion selects (NaN if none).
double mean_square_error(const std::vector<LateralRecord>& records, const planner::ModelParams& params,
                         const PredictionOptions& options, FitCriterion criterion);

struct ErrorStats {
  double rms = 0.0;
  double p50 = 0.0;  // of |error|
  double p99 = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

ErrorStats summarise(const std::vector<double>& errors);

struct FitOptions {
  FitCriterion criterion = FitCriterion::kHorizon;
  bool fit_lateral_gain = true;  // false: K_l stays at the initial value
  int max_evaluations = 600;
  double tolerance = 1e-10;  // on the spread of the simplex's costs
};

enum class FitStatus { kConverged, kEvaluationLimit };
std::string to_string(FitStatus status);

struct FitResult {
  FitStatus status = FitStatus::kEvaluationLimit;
  planner::ModelParams params;
  double rms = 0.0;  // square root of the minimised mean squared error
  int evaluations = 0;
};

// Nelder-Mead over (log omega_n, log zeta[, K_l]) from `initial`
// (deterministic: no random restarts).
FitResult fit_lateral_model(const std::vector<LateralRecord>& records, const planner::ModelParams& initial,
                            const FitOptions& fit, const PredictionOptions& prediction);

// Noise-free step response of a plant from lane 0 to command 1.
struct StepResponse {
  double time_to_90_percent_s = 0.0;  // first time l >= 0.9 (NaN if never)
  double overshoot_lane = 0.0;        // max(l) - 1, >= 0
  double settling_time_s = 0.0;       // last time |l - 1| > 0.05, plus dt
  double peak_lane_rate = 0.0;        // max observed l_dot (lane/s)
  double peak_lane_accel = 0.0;       // max |change of observed l_dot| / dt (lane/s^2)
};

StepResponse step_response(LateralPlant& plant, double duration_s, double dt_s);

}  // namespace gnep::identify
