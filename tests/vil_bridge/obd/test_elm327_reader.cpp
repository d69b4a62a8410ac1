#include "gnep/vil/obd/elm327_reader.h"

#include <pty.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "gnep/vil/obd/fuel_meter.h"
#include "obd_test_support.h"

namespace gnep::vil::obd {
namespace {

using obd_sim::AdapterProfile;
using obd_sim::EngineState;
using obd_sim::Fault;
using test::EmulatedCar;

bool polling(const PollResult&, const Elm327Reader& r) { return r.state() == ReaderState::kPolling; }

void reach_polling(EmulatedCar& car) {
  car.poll_until([&](const PollResult& r) { return polling(r, car.reader); });
  ASSERT_EQ(car.reader.state(), ReaderState::kPolling) << car.reader.stats().drops.summary();
}

// One PID per request (a car without CAN, or several PIDs refused): the
// fuel meter's inputs every round, rpm once a second.
TEST(Elm327Reader, InitialisesDiscoversAndPollsInOrder) {
  EmulatedCar car(obd_sim::full_profile(), test::steady_engine(test::cruising()), 0.02, test::single_pid_options());
  reach_polling(car);
  for (int i = 0; i < 9; ++i) ASSERT_EQ(car.poll_until_reading(1).readings.size(), 1u);
  const std::vector<std::string> expected{"ATZ",   "ATE0", "ATL0", "ATS0", "ATH0", "ATSP0", "0100",
                                          "ATDPN", "0120", "0140", "0110", "0144", "0104",  "010D",
                                          "010C",  "0110", "0144", "0104", "010D"};
  EXPECT_EQ(car.emulator.commands(), expected);
  const ReaderStats& s = car.reader.stats();
  EXPECT_EQ(s.adapter_banner, "ELM327 v1.5");
  EXPECT_EQ(s.protocol, 6);
  EXPECT_EQ(s.polled, (std::vector<std::uint8_t>{0x10, 0x44, 0x04, 0x0D, 0x0C}));
  EXPECT_EQ(s.slow, (std::vector<std::uint8_t>{0x0C}));
  EXPECT_FALSE(s.several_pids);
  EXPECT_EQ(s.lambda_source.kind, LambdaSourceKind::kCommanded);
  EXPECT_EQ(s.readings, 9u);
  EXPECT_EQ(s.requests, 9u);
  EXPECT_EQ(s.drops.total(), 0u);
  // The first request after ATSP0 searches for the protocol: expected once.
  EXPECT_EQ(s.events.count(AdapterEvent::kSearching), 1u);
  EXPECT_EQ(s.events.count(AdapterEvent::kInitialised), 1u);
}

// On CAN: MAF, lambda, load and speed in one request, rpm with them once a
// second; the answer is a multi-frame message, with headers on or off.
class SeveralPids : public ::testing::TestWithParam<bool> {};

TEST_P(SeveralPids, TheFuelInputsComeInOneRequest) {
  Elm327ReaderOptions o = test::fast_reader_options();
  o.headers = GetParam();
  EmulatedCar car(obd_sim::full_profile(), test::steady_engine(test::cruising()), 0.05, o);
  reach_polling(car);
  std::vector<PollResult> got;
  // Polling from about 0.5 s (the initialisation) to 1.7 s: rpm is due
  // again 1 s after its first request.
  while (car.clock->now() < 1.7) got.push_back(car.poll_until_reading(1));
  const std::string setup = GetParam() ? "ATH1" : "ATH0";
  auto commands = car.emulator.commands();
  ASSERT_GE(commands.size(), 12u);
  EXPECT_EQ(commands[4], setup);
  EXPECT_EQ(commands[10], "011044040D0C");
  EXPECT_EQ(commands[11], "011044040D");
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "011044040D0C"), 2);
  const EngineState e = test::cruising();
  for (const PollResult& r : got) {
    ASSERT_GE(r.readings.size(), 4u);
    for (const ObdReading& reading : r.readings) {
      EXPECT_EQ(reading.t_s, r.readings.front().t_s) << "all read at the same instant";
      if (reading.pid == 0x10) {
        EXPECT_DOUBLE_EQ(reading.value, e.maf_g_per_s);
      }
      if (reading.pid == 0x44) {
        EXPECT_DOUBLE_EQ(reading.value, e.lambda_commanded);
      }
      if (reading.pid == 0x0D) {
        EXPECT_DOUBLE_EQ(reading.value, e.speed_kmh);
      }
      if (reading.pid == 0x0C) {
        EXPECT_DOUBLE_EQ(reading.value, e.rpm);
      }
      if (reading.pid == 0x04) {
        EXPECT_NEAR(reading.value, e.load_pct, 100.0 / 255.0 / 2);
      }
    }
  }
  const ReaderStats& s = car.reader.stats();
  EXPECT_TRUE(s.several_pids);
  EXPECT_TRUE(s.asked_alone.empty());
  EXPECT_EQ(s.drops.total(), 0u) << s.drops.summary();
  EXPECT_EQ(s.events.count(AdapterEvent::kNoiseStripped), 0u) << s.events.summary();
  EXPECT_EQ(s.requests, got.size());
}

INSTANTIATE_TEST_SUITE_P(Headers, SeveralPids, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) { return info.param ? "ATH1" : "ATH0"; });

// Where the adapter or the car refuses, the reader asks one PID at a time.
struct Refusal {
  const char* name;
  obd_sim::MultiPidSupport support;
  int protocol;
  std::optional<ReplyStatus> drop;  // each refused request, counted so
  std::optional<AdapterEvent> event;
  std::size_t events;
};

class SeveralPidsRefused : public ::testing::TestWithParam<Refusal> {};

TEST_P(SeveralPidsRefused, TheReaderFallsBackToSinglePids) {
  const Refusal c = GetParam();
  AdapterProfile profile = obd_sim::full_profile();
  profile.multi_pid = c.support;
  profile.protocol = c.protocol;
  EmulatedCar car(profile, test::steady_engine(test::cruising()));
  reach_polling(car);
  for (int i = 0; i < 20; ++i) car.poll_until_reading(5);
  const ReaderStats& s = car.reader.stats();
  const Elm327ReaderOptions o;
  if (c.drop) {
    EXPECT_EQ(s.drops.count(*c.drop), static_cast<std::uint64_t>(o.refusals_before_single_pids));
  }
  if (c.event) {
    EXPECT_EQ(s.events.count(*c.event), c.events) << s.events.summary();
  }
  EXPECT_EQ(s.drops.total(), c.drop ? static_cast<std::uint64_t>(o.refusals_before_single_pids) : 0u);
  // From then on, every PID alone: the last rounds' requests are single ones.
  const auto commands = car.emulator.commands();
  ASSERT_GE(commands.size(), 12u);
  const std::vector<std::string> last(commands.end() - 12, commands.end());
  for (const std::string& c : last) EXPECT_EQ(c.size(), 4u) << c;
  for (const char* single : {"0110", "0144", "0104", "010D"}) {
    EXPECT_GE(std::count(last.begin(), last.end(), single), 2) << single;
  }
  EXPECT_FALSE(s.several_pids && s.asked_alone.empty());
  EXPECT_GE(s.readings, 20u);
}

INSTANTIATE_TEST_SUITE_P(
    AdaptersAndCars, SeveralPidsRefused,
    ::testing::Values(Refusal{"UnknownCommand", obd_sim::MultiPidSupport::kUnknown, 6, ReplyStatus::kUnknownCommand,
                              AdapterEvent::kSeveralPidsRefused, 1},
                      Refusal{"NoData", obd_sim::MultiPidSupport::kNoData, 6, ReplyStatus::kNoData,
                              AdapterEvent::kSeveralPidsRefused, 1},
                      // lambda, load and speed left out three times; rpm was asked with them only once
                      Refusal{"FirstPidOnly", obd_sim::MultiPidSupport::kFirstPidOnly, 6, std::nullopt,
                              AdapterEvent::kPidAskedAlone, 3},
                      // ISO 9141-2: J1979 allows one PID per request; none is ever sent
                      Refusal{"NotCan", obd_sim::MultiPidSupport::kAnswered, 3, std::nullopt, std::nullopt, 0}),
    [](const ::testing::TestParamInfo<Refusal>& info) { return std::string(info.param.name); });

TEST(Elm327Reader, ReadingsCarryTheValuesAndTheReplyTimes) {
  EmulatedCar car(obd_sim::full_profile(), test::steady_engine(test::cruising()), 0.025, test::single_pid_options());
  reach_polling(car);
  std::vector<ObdReading> got;
  for (int i = 0; i < 10; ++i) got.push_back(car.poll_until_reading(1).readings.at(0));
  const EngineState e = test::cruising();
  for (const auto& r : got) {
    switch (r.pid) {
      case 0x10:
        EXPECT_DOUBLE_EQ(r.value, e.maf_g_per_s);
        break;
      case 0x44:
        EXPECT_DOUBLE_EQ(r.value, e.lambda_commanded);
        break;
      case 0x04:
        EXPECT_NEAR(r.value, e.load_pct, 100.0 / 255.0 / 2);
        break;
      case 0x0D:
        EXPECT_DOUBLE_EQ(r.value, e.speed_kmh);
        break;
      case 0x0C:
        EXPECT_DOUBLE_EQ(r.value, e.rpm);
        break;
      default:
        ADD_FAILURE() << "unexpected PID " << int(r.pid);
    }
  }
  // Each request is one reply time of the simulated clock after the last.
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_NEAR(got[i].t_s - got[i - 1].t_s, 0.025, 1e-9);
  EXPECT_NEAR(got.back().t_s, car.clock->now(), 1e-12);
}

TEST(Elm327Reader, PidsOutsideTheBitmapsAreNotAskedFor) {
  AdapterProfile basic;
  basic.supported_pids = {0x04, 0x0D, 0x10};  // no lambda PID, no rpm, nothing above 0x20
  EmulatedCar car(basic, test::steady_engine(test::cruising()));
  reach_polling(car);
  for (int i = 0; i < 30; ++i) ASSERT_FALSE(car.poll_until_reading(1).readings.empty());
  const auto commands = car.emulator.commands();
  for (const char* never : {"0120", "0140", "0144", "010C", "0134", "0124"}) {
    EXPECT_EQ(std::count(commands.begin(), commands.end(), never), 0) << never;
  }
  EXPECT_EQ(car.emulator.unsupported_requests(), 0u);
  EXPECT_EQ(car.reader.stats().polled, (std::vector<std::uint8_t>{0x10, 0x04, 0x0D}));
  EXPECT_EQ(car.reader.stats().lambda_source.kind, LambdaSourceKind::kAssumedStoichiometric);
}

TEST(Elm327Reader, WidebandSensorOneWhenThereIsNoCommandedRatio) {
  AdapterProfile wideband;
  wideband.supported_pids = {0x04, 0x0C, 0x0D, 0x10, 0x24, 0x35};  // sensor 1 voltage type, sensor 2 current type
  EmulatedCar car(wideband, test::steady_engine(test::cruising()));
  reach_polling(car);
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(car.poll_until_reading(1).readings.empty());
  const auto commands = car.emulator.commands();
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "0120"), 1);
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "0140"), 0);  // nothing above 0x40
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "0144"), 0);
  EXPECT_EQ(car.emulator.unsupported_requests(), 0u);
  EXPECT_EQ(car.reader.stats().lambda_source.kind, LambdaSourceKind::kWideband);
  EXPECT_EQ(car.reader.stats().polled, (std::vector<std::uint8_t>{0x10, 0x24, 0x04, 0x0D, 0x0C}));
}

// Every misbehaviour of the adapter: counted under its reason, and the
// reader keeps reading.
struct FaultCase {
  Fault fault;
  std::optional<ReplyStatus> drop;    // the request is lost, counted here
  std::optional<AdapterEvent> event;  // or it survives, with this event counted
  bool reinitialises = false;         // the reader restarts the adapter from ATZ
  bool resyncs = false;               // it brings the adapter back with a bare CR
};

std::ostream& operator<<(std::ostream& os, const FaultCase& c) { return os << obd_sim::to_string(c.fault); }

class ReaderFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(ReaderFault, IsCountedUnderItsReasonAndSurvived) {
  const FaultCase c = GetParam();
  EmulatedCar car(obd_sim::full_profile(), test::steady_engine(test::cruising()));
  ASSERT_FALSE(car.poll_until_reading().readings.empty());
  const ReaderStats before = car.reader.stats();
  car.emulator.inject(c.fault);
  const PollResult hit = car.reader.poll_once();
  EXPECT_EQ(car.emulator.faults_pending(), 0u);
  if (c.drop) {
    EXPECT_EQ(hit.status, *c.drop);
    if (!c.resyncs) {
      EXPECT_TRUE(hit.readings.empty());
    }
  } else {
    EXPECT_EQ(hit.status, ReplyStatus::kOk);
    EXPECT_FALSE(hit.readings.empty());
  }
  if (c.fault == Fault::kUnplug) {
    // The device name is gone: reopening fails until it is plugged in again.
    const PollResult r = car.poll_until([](const PollResult& p) { return p.step == PollStep::kOpenFailed; });
    EXPECT_EQ(r.step, PollStep::kOpenFailed);
    std::string error;
    ASSERT_TRUE(car.adapter.plug(&error)) << error;
  }
  // Survived: readings come again.
  for (int i = 0; i < 10; ++i) {
    ASSERT_FALSE(car.poll_until_reading(50).readings.empty()) << car.reader.stats().drops.summary();
  }
  const ReaderStats& after = car.reader.stats();
  EXPECT_EQ(after.drops.total() - before.drops.total(), c.drop ? 1u : 0u) << after.drops.summary();
  if (c.drop) {
    EXPECT_EQ(after.drops.count(*c.drop) - before.drops.count(*c.drop), 1u) << after.drops.summary();
  }
  if (c.event) {
    EXPECT_EQ(after.events.count(*c.event) - before.events.count(*c.event), 1u) << after.events.summary();
  }
  EXPECT_EQ(after.events.count(AdapterEvent::kInitialised) - before.events.count(AdapterEvent::kInitialised),
            c.reinitialises ? 1u : 0u);
  EXPECT_FALSE(car.emulator.echo_on());  // whatever happened, echo is off again
  EXPECT_EQ(car.emulator.unsupported_requests(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    EveryBadReply, ReaderFault,
    ::testing::Values(FaultCase{Fault::kNoData, ReplyStatus::kNoData, {}},
                      FaultCase{Fault::kUnknownCommand, ReplyStatus::kUnknownCommand, {}},
                      FaultCase{Fault::kStopped, ReplyStatus::kStopped, {}},
                      FaultCase{Fault::kBusInitError, ReplyStatus::kBusInitError, {}},
                      FaultCase{Fault::kUnableToConnect, ReplyStatus::kUnableToConnect, {}},
                      FaultCase{Fault::kCanError, ReplyStatus::kCanError, {}},
                      FaultCase{Fault::kDataError, ReplyStatus::kDataError, {}},
                      FaultCase{Fault::kBufferFull, ReplyStatus::kBufferFull, {}},
                      FaultCase{Fault::kCorruptLine, ReplyStatus::kMalformed, {}},
                      FaultCase{Fault::kLowVoltageReset, ReplyStatus::kAdapterReset, {}, true},
                      FaultCase{Fault::kSilence, ReplyStatus::kTimeout, AdapterEvent::kResynced, false, true},
                      FaultCase{Fault::kUnplug, ReplyStatus::kDeviceLost, AdapterEvent::kOpenFailed, true},
                      FaultCase{Fault::kEchoOn, {}, AdapterEvent::kEchoStripped},
                      FaultCase{Fault::kNoise, {}, AdapterEvent::kNoiseStripped},
                      FaultCase{Fault::kSearching, {}, AdapterEvent::kSearching}, FaultCase{Fault::kSplitReply, {}, {}},
                      FaultCase{Fault::kLatePrompt, {}, {}}),
    [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(obd_sim::to_string(info.param.fault)); });

TEST(Elm327Reader, UnplugWhileIdleAndReplugRecovers) {
  EmulatedCar car(obd_sim::full_profile(), test::steady_engine(test::cruising()));
  ASSERT_FALSE(car.poll_until_reading().readings.empty());
  car.adapter.unplug();
  const PollResult lost = car.poll_until([](const PollResult& r) { return r.step == PollStep::kDeviceLost; }, 5);
  EXPECT_EQ(lost.step, PollStep::kDeviceLost);
  EXPECT_EQ(car.reader.state(), ReaderState::kClosed);
  // Absent for a while: attempts fail, spaced by the growing backoff.
  int failed = 0;
  car.poll_until([&](const PollResult& r) { return (failed += r.step == PollStep::kOpenFailed) >= 3; });
  EXPECT_EQ(car.reader.stats().events.count(AdapterEvent::kOpenFailed), 3u);
  EXPECT_NE(car.reader.stats().last_open_error.find("No such file"), std::string::npos);
  std::string error;
  ASSERT_TRUE(car.adapter.plug(&error)) << error;
  ASSERT_FALSE(car.poll_until_reading().readings.empty());
  const ReaderStats& s = car.reader.stats();
  EXPECT_EQ(s.drops.count(ReplyStatus::kDeviceLost), 1u);
  EXPECT_EQ(s.events.count(AdapterEvent::kOpened), 2u);
  EXPECT_EQ(s.events.count(AdapterEvent::kInitialised), 2u);
}

// A tty where nothing answers: every ATZ times out; the device is closed and
// opened again under the backoff, never a busy loop, never a throw.
TEST(Elm327Reader, ADeadAdapterIsRetriedUnderBackoff) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  Elm327ReaderOptions o = test::fast_reader_options();
  o.reset_timeout_s = 0.05;
  Elm327Reader reader(DeviceSpec{name, kDefaultBaud}, o);
  int inits = 0;
  for (int i = 0; i < 100 && inits < 2; ++i) {
    const PollResult r = reader.poll_once();
    if (r.step == PollStep::kInitFailed) {
      ++inits;
      EXPECT_EQ(r.status, ReplyStatus::kTimeout);
    }
    // The reader's reopen backoff, honoured as its poller does: under test.
    if (r.step == PollStep::kWaiting) ::usleep(static_cast<useconds_t>(r.wait_s * 1e6));
  }
  EXPECT_EQ(inits, 2);
  EXPECT_EQ(reader.stats().drops.count(ReplyStatus::kTimeout), 2u);
  EXPECT_EQ(reader.stats().events.count(AdapterEvent::kOpened), 2u);
  ::close(master);
  ::close(slave);
}

// The scripted drive: speed, load, MAF and lambda over 125 s, with every
// case of (19) in it. Signals are linear within each phase and jump between
// phases (throttle lift-offs, a gear change).
struct Phase {
  double t0, t1;  // s
  double v0, v1;  // km/h
  double load_pct;
  double maf0, maf1;  // g/s
  double lambda;
};

constexpr Phase kDrive[] = {
    {0, 5, 0, 0, 25, 3.0, 3.0, 1.0},        // idle at standstill: fuelled (below 10 mph)
    {5, 20, 0, 60, 60, 8.0, 25.0, 0.95},    // accelerating, slightly rich
    {20, 40, 60, 60, 30, 8.0, 8.0, 1.0},    // cruise
    {40, 50, 60, 30, 8, 3.0, 3.0, 1.0},     // overrun: cut by (19) though MAF is not zero
    {50, 60, 30, 30, 18, 5.0, 5.0, 1.02},   // light cruise just above the threshold: fuelled
    {60, 70, 30, 10, 10, 2.5, 2.5, 1.0},    // coasting down: cut until 10 mph, fuelled below
    {70, 80, 8, 8, 10, 2.5, 2.5, 1.0},      // crawling below 10 mph at low load: fuelled
    {80, 100, 8, 50, 70, 20.0, 20.0, 0.9},  // hard acceleration, enriched
    {100, 125, 50, 50, 28, 7.0, 7.0, 1.0},  // cruise
};

EngineState drive_at(double t) {
  const Phase* p = &kDrive[0];
  for (const Phase& q : kDrive) {
    if (t >= q.t0) p = &q;
  }
  const double w = std::clamp((t - p->t0) / (p->t1 - p->t0), 0.0, 1.0);
  EngineState e;
  e.speed_kmh = p->v0 + w * (p->v1 - p->v0);
  e.rpm = 800.0 + 30.0 * e.speed_kmh;
  e.load_pct = p->load_pct;
  e.maf_g_per_s = p->maf0 + w * (p->maf1 - p->maf0);
  e.lambda_commanded = p->lambda;
  e.lambda_wideband = p->lambda;
  return e;
}

// (19) by hand, from the script: fuel = MAF / (14.64 lambda), zero while
// load <= 15 % above 10 mph; midpoint sums over 0.1 ms steps.
double hand_computed_fuel_g(double from_s, double to_s) {
  const double dt = 1e-4;
  double fuel = 0.0;
  for (double t = from_s + dt / 2; t < to_s; t += dt) {
    const EngineState e = drive_at(t);
    const bool cut = e.load_pct <= 15.0 && e.speed_kmh / 3.6 > 10 * 0.44704;
    if (!cut) fuel += e.maf_g_per_s / (14.64 * e.lambda_commanded) * dt;
  }
  return fuel;
}

struct DriveResult {
  ObdFuelSummary summary;
  ReaderStats stats;
};

// Polls the emulated car through the drive, feeding the meter; with
// `fault_every` > 0, one fault (in turn from `faults`) every that many polls.
DriveResult drive(double reply_time_s, int fault_every, const std::vector<Fault>& faults,
                  Elm327ReaderOptions options = test::fast_reader_options()) {
  EmulatedCar car(obd_sim::full_profile(), drive_at, reply_time_s, options);
  car.poll_until([&](const PollResult&) { return car.reader.state() == ReaderState::kPolling; });
  ObdFuelMeter meter(car.reader.stats().lambda_source);
  meter.start(2.0);
  meter.stop(120.0);
  std::size_t next_fault = 0;
  for (int poll = 1; car.clock->now() < 121.0; ++poll) {
    if (fault_every > 0 && poll % fault_every == 0) car.emulator.inject(faults[next_fault++ % faults.size()]);
    const PollResult r = car.reader.poll_once();
    for (const ObdReading& reading : r.readings) meter.feed(reading);
    if (r.step == PollStep::kDeviceLost) {
      std::string error;
      if (!car.adapter.plug(&error)) ADD_FAILURE() << error;
    }
    // The reader's reopen backoff, honoured as its poller does: under test.
    if (r.step == PollStep::kWaiting) std::this_thread::sleep_for(std::chrono::duration<double>(r.wait_s));
  }
  return DriveResult{meter.summary(), car.reader.stats()};
}

// One reply takes reply_time_s of simulated time; on CAN the four inputs of
// the fuel come in one request, so each is refreshed every reply time (rpm
// once a second): 0.02 s at 50 replies/s (a fast adapter) to 0.1 s at 10
// replies/s. The drive has eight steps in the fuel rate; each can be
// misplaced by up to half a refresh interval, so the error grows with the
// reply time; it stays within 0.5 % over this range.
class ScriptedDrive : public ::testing::TestWithParam<double> {};

TEST_P(ScriptedDrive, FuelMatchesHandComputed19) {
  const double expected = hand_computed_fuel_g(2.0, 120.0);
  const DriveResult d = drive(GetParam(), 0, {});
  std::cout << "scripted drive, " << GetParam() << " s per reply: hand-computed (19) " << expected << " g, reader "
            << d.summary.fuel_g << " g (" << 100.0 * (d.summary.fuel_g - expected) / expected << " %), cut-off "
            << d.summary.cutoff_s << " s, " << d.summary.rate_points << " rate points\n";
  EXPECT_EQ(d.summary.status, ObdFuelStatus::kOk);
  EXPECT_NEAR(d.summary.fuel_g, expected, 0.005 * expected);
  EXPECT_EQ(d.stats.drops.total(), 0u);
  // Cut-off: 40-50 s, and from 60 s until 10 mph (16.09 km/h at 66.95 s;
  // PID 0x0D's whole km/h put it at 16.5 km/h, 66.75 s).
  EXPECT_NEAR(d.summary.cutoff_s, 10.0 + 6.85, 0.3);
}

INSTANTIATE_TEST_SUITE_P(ReplyTimes, ScriptedDrive, ::testing::Values(0.02, 0.05, 0.1),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "ms" + std::to_string(static_cast<int>(std::round(info.param * 1000)));
                         });

// The same drive with one bad reply every 25 requests, every kind in turn
// (silence and unplugging included): the figure holds.
TEST(Elm327Reader, ScriptedDriveWithBadRepliesStillMatches) {
  const std::vector<Fault> faults{Fault::kNoData,         Fault::kStopped,         Fault::kEchoOn,
                                  Fault::kNoise,          Fault::kSplitReply,      Fault::kCanError,
                                  Fault::kSearching,      Fault::kCorruptLine,     Fault::kLatePrompt,
                                  Fault::kUnknownCommand, Fault::kBusInitError,    Fault::kDataError,
                                  Fault::kSilence,        Fault::kLowVoltageReset, Fault::kUnplug,
                                  Fault::kBufferFull,     Fault::kUnableToConnect};
  const double expected = hand_computed_fuel_g(2.0, 120.0);
  Elm327ReaderOptions options = test::fast_reader_options();
  options.query_timeout_s = 0.1;  // the silences cost real time; the emulator answers in well under 0.1 s
  const DriveResult d = drive(0.02, 25, faults, options);
  std::cout << "scripted drive with bad replies: hand-computed (19) " << expected << " g, reader " << d.summary.fuel_g
            << " g (" << 100.0 * (d.summary.fuel_g - expected) / expected << " %), drops " << d.stats.drops.summary()
            << "\n";
  EXPECT_EQ(d.summary.status, ObdFuelStatus::kOk);
  EXPECT_NEAR(d.summary.fuel_g, expected, 0.005 * expected);
  EXPECT_GT(d.stats.drops.count(ReplyStatus::kDeviceLost), 0u);
  EXPECT_GT(d.stats.drops.count(ReplyStatus::kTimeout), 0u);
  EXPECT_GT(d.stats.events.count(AdapterEvent::kEchoStripped), 0u);
}

}  // namespace
}  // namespace gnep::vil::obd

namespace gnep::vil::obd {
namespace {

// The sample interval of each PID (time between two readings of it) at the
// car emulator's pacing: 50 ms per request (obd_sim: the ELM329 data sheet's
// scan rate) plus the bytes at 38400 baud, on the simulated clock, over 60 s.
struct IntervalStats {
  std::size_t samples = 0;
  double p50 = 0, p99 = 0, max = 0;
};

std::map<std::uint8_t, IntervalStats> sample_intervals(Elm327ReaderOptions options, double seconds = 60.0,
                                                       bool real_time = false) {
  test::TempDir dir;
  auto clock = std::make_shared<obd_sim::ManualClock>(0.0);
  const double t0 = monotonic_now_s();
  const auto now = [&] { return real_time ? monotonic_now_s() - t0 : clock->now(); };
  obd_sim::Elm327Emulator emulator(obd_sim::full_profile(), test::steady_engine(test::cruising()));
  obd_sim::PtyAdapter adapter(
      emulator, obd_sim::PtyAdapterOptions{dir.path() + "/tty", real_time ? nullptr : clock, 0.05, 38400.0});
  std::string error;
  if (!adapter.plug(&error)) throw std::runtime_error(error);
  Elm327Reader reader(DeviceSpec{dir.path() + "/tty", kDefaultBaud}, options, now);
  std::map<std::uint8_t, std::vector<double>> times;
  for (int i = 0; i < 100000 && now() < seconds; ++i) {
    const PollResult r = reader.poll_once();
    for (const ObdReading& reading : r.readings) times[reading.pid].push_back(reading.t_s);
    // The wait the reader asks for, honoured as its poller does: under test.
    if (r.step == PollStep::kWaiting) std::this_thread::sleep_for(std::chrono::duration<double>(r.wait_s));
  }
  std::map<std::uint8_t, IntervalStats> out;
  for (auto& [pid, t] : times) {
    std::vector<double> dt;
    for (std::size_t i = 1; i < t.size(); ++i) dt.push_back(t[i] - t[i - 1]);
    std::sort(dt.begin(), dt.end());
    if (dt.empty()) continue;
    const auto at = [&](double q) { return dt[std::min(dt.size() - 1, static_cast<std::size_t>(q * dt.size()))]; };
    out[pid] = {dt.size(), at(0.5), at(0.99), dt.back()};
  }
  return out;
}

void print_intervals(const char* what, const std::map<std::uint8_t, IntervalStats>& s) {
  for (const auto& [pid, st] : s) {
    std::printf("%s: PID 0x%02X (%s): %zu intervals, p50 %.1f ms, p99 %.1f ms, max %.1f ms\n", what, pid,
                pid_label(pid).c_str(), st.samples, 1e3 * st.p50, 1e3 * st.p99, 1e3 * st.max);
  }
}

// Several PIDs per request against one at a time, at the car emulator's
// pace: the fuel meter's inputs refreshed about four times as often (one
// request of ~63 ms against four of ~54 ms), rpm once a second.
TEST(Elm327Reader, SampleIntervalPerPidAtTheEmulatorsPace) {
  const auto several = sample_intervals(test::fast_reader_options());
  const auto single = sample_intervals(test::single_pid_options());
  print_intervals("several PIDs per request", several);
  print_intervals("one PID per request", single);
  for (std::uint8_t p : {0x10, 0x44, 0x04, 0x0D}) {
    ASSERT_EQ(several.count(p), 1u);
    ASSERT_EQ(single.count(p), 1u);
    EXPECT_LT(several.at(p).max, 0.1) << pid_hex(p);
    EXPECT_LT(3.0 * several.at(p).p99, single.at(p).p50) << pid_hex(p);
  }
  // rpm once a second, to the next round.
  for (const auto& s : {several, single}) {
    ASSERT_EQ(s.count(pid::kEngineRpm), 1u);
    EXPECT_GE(s.at(pid::kEngineRpm).p50, Elm327ReaderOptions{}.slow_pid_period_s);
    EXPECT_LE(s.at(pid::kEngineRpm).p50, Elm327ReaderOptions{}.slow_pid_period_s + s.at(pid::kMafRate).max);
  }
  if (std::getenv("GNEP_OBD_REAL_TIME")) {
    print_intervals("several PIDs per request, real time", sample_intervals(test::fast_reader_options(), 20.0, true));
  }
}

// The hiccups of a Bluetooth adapter, at the car emulator's pace in real
// time (50 ms per request, the bytes at 38400 baud) and with the reader's
// own timeouts: a request whose reply comes 1.5 s late (the clone's), or
// that goes unanswered while the adapter hears nothing for 1.5 s. The
// reader gets the adapter back with a bare CR, without ATZ, and every input
// of the fuel stays within the meter's max_gap_s.
struct HiccupRun {
  ReaderStats stats;
  std::map<std::uint8_t, double> worst_interval_s;
  std::vector<std::string> commands;
};

HiccupRun ride_out(Fault fault, double hiccup_s, Elm327ReaderOptions options = {}) {
  test::TempDir dir;
  obd_sim::Elm327Emulator emulator(obd_sim::full_profile(), test::steady_engine(test::cruising()));
  obd_sim::PtyAdapter adapter(emulator, obd_sim::PtyAdapterOptions{dir.path() + "/tty", nullptr, 0.05, 38400.0});
  std::string error;
  if (!adapter.plug(&error)) throw std::runtime_error(error);
  Elm327Reader reader(DeviceSpec{dir.path() + "/tty", kDefaultBaud}, options);
  std::map<std::uint8_t, std::vector<double>> times;
  const auto poll_for = [&](double seconds) {
    const double until = monotonic_now_s() + seconds;
    while (monotonic_now_s() < until) {
      const PollResult r = reader.poll_once();
      for (const ObdReading& reading : r.readings) times[reading.pid].push_back(reading.t_s);
      // The wait the reader asks for, honoured as its poller does: under test.
      if (r.step == PollStep::kWaiting) std::this_thread::sleep_for(std::chrono::duration<double>(r.wait_s));
    }
  };
  for (int i = 0; i < 100 && reader.state() != ReaderState::kPolling; ++i) poll_for(0.0);
  poll_for(1.0);
  emulator.inject(fault, hiccup_s);
  poll_for(hiccup_s + 2.0);
  HiccupRun run{reader.stats(), {}, emulator.commands()};
  for (const auto& [pid, t] : times) {
    double worst = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i) worst = std::max(worst, t[i] - t[i - 1]);
    run.worst_interval_s[pid] = worst;
  }
  return run;
}

void expect_ridden_out(const HiccupRun& run, const char* what) {
  const ReaderStats& s = run.stats;
  EXPECT_EQ(s.events.count(AdapterEvent::kInitFailed), 0u) << s.events.summary();
  EXPECT_EQ(s.events.count(AdapterEvent::kInitialised), 1u) << s.events.summary();
  EXPECT_EQ(s.events.count(AdapterEvent::kResynced), 1u) << s.events.summary();
  EXPECT_EQ(s.drops.count(ReplyStatus::kTimeout), 1u) << s.drops.summary();
  EXPECT_EQ(s.drops.total(), 1u) << s.drops.summary();
  EXPECT_EQ(std::count(run.commands.begin(), run.commands.end(), "ATZ"), 1);
  // The repeats the CRs asked for were read in the resync, none left to
  // answer later requests in their place.
  EXPECT_EQ(s.events.count(AdapterEvent::kPidAskedAlone), 0u) << s.events.summary();
  EXPECT_EQ(s.events.count(AdapterEvent::kLateReplySkipped), 0u) << s.events.summary();
  const double max_gap_s = ObdFuelOptions{}.max_gap_s;
  for (std::uint8_t p : {pid::kMafRate, pid::kCommandedEquivalenceRatio, pid::kEngineLoad, pid::kVehicleSpeed}) {
    ASSERT_EQ(run.worst_interval_s.count(p), 1u) << pid_hex(p);
    std::printf("%s: PID %s (%s) longest interval %.3f s (max_gap_s %.1f s)\n", what, pid_hex(p).c_str(),
                pid_label(p).c_str(), run.worst_interval_s.at(p), max_gap_s);
    EXPECT_LE(run.worst_interval_s.at(p), max_gap_s) << pid_hex(p);
  }
}

TEST(Elm327Reader, RidesOutALateReplyWithoutRestartingTheAdapter) {
  const HiccupRun run = ride_out(Fault::kLateReply, obd_sim::kDefaultHiccupS);
  expect_ridden_out(run, "late reply 1.5 s");
  // The CRs sent while the link stalled were all answered after the late reply.
  EXPECT_GE(std::count(run.commands.begin(), run.commands.end(), ""), 1);
}

TEST(Elm327Reader, RidesOutASilenceFollowedByANormalReply) {
  const HiccupRun run = ride_out(Fault::kOutage, obd_sim::kDefaultHiccupS);
  expect_ridden_out(run, "outage 1.5 s");
  EXPECT_GE(std::count(run.commands.begin(), run.commands.end(), ""), 1);
}

// A silence longer than the resync waits for: the reader starts the adapter
// again from ATZ, and the late reply arriving inside ATZ's answer (before
// the banner) is skipped instead of failing the initialisation.
TEST(Elm327Reader, ALateReplyBeforeTheBannerDoesNotFailTheInitialisation) {
  Elm327ReaderOptions o;
  o.resync_timeout_s = 0.1;  // gives up before the late reply comes
  const HiccupRun run = ride_out(Fault::kLateReply, obd_sim::kDefaultHiccupS, o);
  const ReaderStats& s = run.stats;
  EXPECT_EQ(s.events.count(AdapterEvent::kInitFailed), 0u) << s.events.summary();
  EXPECT_EQ(s.events.count(AdapterEvent::kInitialised), 2u) << s.events.summary();
  EXPECT_EQ(s.events.count(AdapterEvent::kResynced), 0u) << s.events.summary();
  EXPECT_GE(s.events.count(AdapterEvent::kLateReplySkipped), 1u) << s.events.summary();
  EXPECT_EQ(std::count(run.commands.begin(), run.commands.end(), "ATZ"), 2);
  EXPECT_EQ(s.drops.count(ReplyStatus::kTimeout), 1u) << s.drops.summary();
  EXPECT_EQ(s.adapter_banner, "ELM327 v1.5");
  EXPECT_EQ(run.worst_interval_s.count(pid::kMafRate), 1u);
}

}  // namespace
}  // namespace gnep::vil::obd
