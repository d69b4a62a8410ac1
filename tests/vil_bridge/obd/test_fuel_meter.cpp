#include "gnep/vil/obd/fuel_meter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace gnep::vil::obd {
namespace {

using Signal = std::function<double(double)>;

Signal constant(double v) {
  return [v](double) { return v; };
}

const LambdaSource kCommanded{LambdaSourceKind::kCommanded, pid::kCommandedEquivalenceRatio};

// The inputs as the reader polls them, one after another: MAF at t, lambda
// at t + dt/5, load at t + 2dt/5, speed at t + 3dt/5, for t = t0, t0 + dt, ...
struct Polled {
  Polled(Signal maf, Signal lambda, Signal load_pct, Signal speed_kmh)
      : maf(std::move(maf)),
        lambda(std::move(lambda)),
        load_pct(std::move(load_pct)),
        speed_kmh(std::move(speed_kmh)) {}
  Signal maf, lambda, load_pct, speed_kmh;  // lambda may be empty: not polled
  std::uint8_t lambda_pid = pid::kCommandedEquivalenceRatio;
  std::function<bool(std::uint8_t pid, int k)> lost;  // replies that never arrive
};

void feed(ObdFuelMeter& m, const Polled& p, double t0, double t1, double dt = 0.1) {
  const int n = static_cast<int>(std::round((t1 - t0) / dt));
  const auto send = [&](int k, double t, std::uint8_t pid, const Signal& signal) {
    if (signal && !(p.lost && p.lost(pid, k))) m.feed({t, pid, signal(t)});
  };
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * dt;
    send(k, t, pid::kMafRate, p.maf);
    send(k, t + 0.2 * dt, p.lambda_pid, p.lambda);
    send(k, t + 0.4 * dt, pid::kEngineLoad, p.load_pct);
    send(k, t + 0.6 * dt, pid::kVehicleSpeed, p.speed_kmh);
  }
}

void feed_polled(ObdFuelMeter& m, const Signal& maf, const Signal& lambda, const Signal& load_pct,
                 const Signal& speed_kmh, double t0, double t1) {
  feed(m, Polled{maf, lambda, load_pct, speed_kmh}, t0, t1);
}

// 14.64 g/s of air at lambda 1 is 1 g/s of fuel.
TEST(FuelMeter, SteadyFuellingIsMafOverStoichiometricAfr) {
  ObdFuelMeter m(kCommanded);
  m.start(1.0);
  m.stop(9.0);
  feed_polled(m, constant(14.64), constant(1.0), constant(40.0), constant(50.0), 0.0, 10.0);
  const auto s = m.summary();
  EXPECT_EQ(s.status, ObdFuelStatus::kOk);
  EXPECT_NEAR(s.fuel_g, 8.0, 1e-9);
  EXPECT_NEAR(s.covered_s, 8.0, 1e-9);
  EXPECT_EQ(s.gap_s, 0.0);
  EXPECT_EQ(s.cutoff_s, 0.0);
  EXPECT_EQ(s.samples, 4u * 101u);
  EXPECT_GT(s.rate_points, 300u);
}

// Fuel mass is air mass over the air-fuel ratio AFR = 14.64 lambda: a rich
// mixture (lambda 0.8) burns 1/0.8 times the stoichiometric fuel.
TEST(FuelMeter, RichMixtureBurnsMoreFuel) {
  ObdFuelMeter m(kCommanded);
  m.start(1.0);
  m.stop(9.0);
  feed_polled(m, constant(14.64), constant(0.8), constant(80.0), constant(50.0), 0.0, 10.0);
  EXPECT_NEAR(m.summary().fuel_g, 8.0 / 0.8, 1e-9);
}

TEST(FuelMeter, CutOffRule19LoadAtOrBelowThresholdAbove10Mph) {
  struct Case {
    double load_pct, speed_kmh, fuel_g;
  };
  // 10 mph = 16.09 km/h; the threshold is 15 %.
  const Case cases[] = {
      {10.0, 50.0, 0.0},  // overrun at speed: cut
      {15.0, 50.0, 0.0},  // "at or below"
      {15.5, 50.0, 8.0},  // just above the threshold: fuelled
      {10.0, 16.0, 8.0},  // low load below 10 mph: fuelled (rolling to a stop, idle fuel)
      {10.0, 17.0, 0.0},  // low load just above 10 mph: cut
      {60.0, 0.0, 8.0},
  };
  for (const auto& c : cases) {
    ObdFuelMeter m(kCommanded);
    m.start(1.0);
    m.stop(9.0);
    feed_polled(m, constant(14.64), constant(1.0), constant(c.load_pct), constant(c.speed_kmh), 0.0, 10.0);
    const auto s = m.summary();
    EXPECT_NEAR(s.fuel_g, c.fuel_g, 1e-9) << "load " << c.load_pct << " speed " << c.speed_kmh;
    EXPECT_NEAR(s.cutoff_s, c.fuel_g == 0.0 ? 8.0 : 0.0, 1e-9);
  }
}

// Inputs are interpolated between their own samples: a linear ramp of MAF
// integrates exactly however the other inputs are interleaved.
TEST(FuelMeter, RampIntegratesExactly) {
  ObdFuelMeter m(kCommanded);
  m.start(0.5);
  m.stop(9.5);
  feed_polled(
      m, [](double t) { return 2.928 * t; }, constant(1.0), constant(50.0), constant(60.0), 0.0, 10.0);
  // rate = 0.2 t g/s; integral over [0.5, 9.5] = 0.1 (9.5^2 - 0.5^2) = 9.0 g.
  EXPECT_NEAR(m.summary().fuel_g, 9.0, 1e-9);
}

// A throttle lift-off between two load samples: the cut-off starts
// somewhere inside that sampling interval, never outside it.
TEST(FuelMeter, ACutOffStepIsPlacedInsideItsSamplingInterval) {
  ObdFuelMeter m(kCommanded);
  m.start(0.1);
  m.stop(10.0);
  // Load samples at 0.04 + 0.1 k; the step happens at 5.1, between 5.04 and 5.14.
  feed_polled(
      m, constant(14.64), constant(1.0), [](double t) { return t < 5.1 ? 40.0 : 8.0; }, constant(60.0), 0.0, 10.0);
  const auto s = m.summary();
  EXPECT_GE(s.fuel_g, 5.04 - 0.1);
  EXPECT_LE(s.fuel_g, 5.14 - 0.1);
  EXPECT_NEAR(s.fuel_g + s.cutoff_s, 9.9, 1e-9);  // at 1 g/s, fuelled time + cut-off time = the stretch
}

TEST(FuelMeter, AnInputSilentLongerThanMaxGapIsAGapNotFuel) {
  ObdFuelMeter m(kCommanded);
  m.start(1.0);
  m.stop(9.0);
  Polled p{constant(14.64), constant(1.0), constant(40.0), constant(50.0)};
  p.lost = [](std::uint8_t pid, int k) { return pid == pid::kVehicleSpeed && k >= 30 && k < 60; };
  feed(m, p, 0.0, 10.0);  // no speed from 2.96 to 6.06
  const auto s = m.summary();
  EXPECT_EQ(s.status, ObdFuelStatus::kGaps);
  EXPECT_EQ(s.gaps, 1u);
  EXPECT_NEAR(s.covered_s + s.gap_s, 8.0, 1e-9);
  EXPECT_NEAR(s.gap_s, 3.1, 1e-9);                 // from the last speed sample to the next
  EXPECT_NEAR(s.fuel_g, s.covered_s * 1.0, 1e-9);  // only covered time is integrated
}

TEST(FuelMeter, ShortLossesAreBridged) {
  ObdFuelMeter m(kCommanded);
  m.start(1.0);
  m.stop(9.0);
  Polled p{constant(14.64), constant(1.0), constant(40.0), constant(50.0)};
  p.lost = [](std::uint8_t pid, int k) { return pid == pid::kMafRate && k % 3 == 0; };  // every third MAF reply
  feed(m, p, 0.0, 10.0);
  const auto s = m.summary();
  EXPECT_EQ(s.status, ObdFuelStatus::kOk);
  EXPECT_NEAR(s.fuel_g, 8.0, 1e-9);
}

TEST(FuelMeter, StretchMayBeSetAfterTheReadings) {
  ObdFuelMeter m(kCommanded);
  feed_polled(m, constant(14.64), constant(1.0), constant(40.0), constant(50.0), 0.0, 10.0);
  m.start(2.25);
  m.stop(7.75);
  EXPECT_NEAR(m.summary().fuel_g, 5.5, 1e-9);
}

TEST(FuelMeter, StopBeyondTheInputsIsIncomplete) {
  ObdFuelMeter m(kCommanded);
  m.start(1.0);
  m.stop(12.0);
  feed_polled(m, constant(14.64), constant(1.0), constant(40.0), constant(50.0), 0.0, 10.0);
  const auto s = m.summary();
  EXPECT_EQ(s.status, ObdFuelStatus::kIncomplete);
  EXPECT_NEAR(s.covered_s + s.gap_s, 11.0, 1e-9);
  EXPECT_NEAR(s.gap_s, 2.0, 1e-9);  // the last instant all inputs reach is MAF's at 10 s
}

TEST(FuelMeter, BadReadingsAreCountedNotUsed) {
  ObdFuelMeter m(kCommanded);
  EXPECT_EQ(m.feed({1.0, pid::kMafRate, 5.0}), FeedResult::kAccepted);
  EXPECT_EQ(m.feed({0.5, pid::kMafRate, 5.0}), FeedResult::kOutOfOrder);
  EXPECT_EQ(m.feed({1.1, pid::kCommandedEquivalenceRatio, 0.3}), FeedResult::kImplausible);  // below lambda_min
  EXPECT_EQ(m.feed({1.2, pid::kMafRate, 700.0}), FeedResult::kImplausible);  // beyond what PID 0x10 carries
  EXPECT_EQ(m.feed({1.3, pid::kEngineLoad, NAN}), FeedResult::kImplausible);
  EXPECT_EQ(m.feed({1.4, pid::kEngineRpm, 2000.0}), FeedResult::kUnused);
  EXPECT_EQ(m.feed({1.5, 0x34, 1.0}), FeedResult::kUnused);  // not the lambda source chosen
  const auto s = m.summary();
  EXPECT_EQ(s.out_of_order, 1u);
  EXPECT_EQ(s.implausible, 3u);
  EXPECT_EQ(s.unused, 2u);
  EXPECT_EQ(s.samples, 1u);
}

TEST(FuelMeter, AnInputThatNeverArrivesIsNamed) {
  ObdFuelMeter m(kCommanded);
  m.start(0.0);
  m.stop(5.0);
  feed(m, Polled{constant(10.0), nullptr, nullptr, constant(40.0)}, 0.0, 5.0);  // lambda and load never arrive
  const auto s = m.summary();
  EXPECT_EQ(s.status, ObdFuelStatus::kNoData);
  EXPECT_EQ(s.fuel_g, 0.0);
  EXPECT_EQ(s.missing, (std::vector<Quantity>{Quantity::kLambda, Quantity::kEngineLoad}));
  EXPECT_NEAR(s.gap_s, 5.0, 1e-9);
}

TEST(FuelMeter, WithoutALambdaPidTheMixtureIsTakenAsStoichiometric) {
  ObdFuelMeter m(LambdaSource{});
  m.start(1.0);
  m.stop(9.0);
  feed(m, Polled{constant(29.28), nullptr, constant(50.0), constant(50.0)}, 0.0, 10.0);
  EXPECT_NEAR(m.summary().fuel_g, 16.0, 1e-9);
}

TEST(FuelMeter, WidebandLambdaIsUsedWhenItIsTheSource) {
  ObdFuelMeter m(LambdaSource{LambdaSourceKind::kWideband, 0x34});
  m.start(1.0);
  m.stop(9.0);
  Polled p{constant(14.64), constant(1.25), constant(30.0), constant(50.0)};  // lean
  p.lambda_pid = 0x34;
  feed(m, p, 0.0, 10.0);
  EXPECT_NEAR(m.summary().fuel_g, 8.0 / 1.25, 1e-9);
}

}  // namespace
}  // namespace gnep::vil::obd
