// The bridge's OBD-II channel against the emulated ELM327 on a pty, in real
// time: the live fuel figure equals `obd-fuel` on the log the channel wrote
// (the offline path scores the same readings the same way), and a device
// that vanishes or falls silent is counted, leaves a gap, and is read again
// once it is back.
#include "gnep/vil/bridge/obd_channel.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "../obd/obd_test_support.h"
#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

using Steady = std::chrono::steady_clock;

// Fuelled (1 g/s of fuel) and overrun (cut off by (19)) in turns of 0.3 s,
// so the stretch has cut-off boundaries inside it.
obd_sim::EngineState alternating(double t_s) {
  obd_sim::EngineState e;
  e.speed_kmh = 50.0;
  e.rpm = 1800.0;
  const bool overrun = std::fmod(t_s, 0.6) >= 0.3;
  e.load_pct = overrun ? 8.0 : 40.0;
  e.maf_g_per_s = overrun ? 2.78 : 14.64;
  return e;
}

// The bridge's side of the channel for `seconds` of real time: a drain
// every 20 ms, as the bridge's steps drain it, while the poller thread
// reads the adapter at its own pace. The pacing is the behaviour under test.
void run_for(ObdChannel& channel, double seconds) {
  const auto until = Steady::now() + std::chrono::duration<double>(seconds);
  while (Steady::now() < until) {
    channel.drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the bridge's pace: under test
  }
}

ObdChannelOptions channel_options(const std::string& device, const std::string& log) {
  ObdChannelOptions o;
  o.device = obd::DeviceSpec{device, obd::kDefaultBaud};
  o.log_file = log;
  o.reader = obd::test::fast_reader_options();
  return o;
}

std::string seconds_text(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9f", t);
  return buf;
}

// The car's adapter on a pty (answering in 4 ms), not yet plugged in.
struct EmulatedAdapter {
  explicit EmulatedAdapter(const obd::test::TempDir& dir)
      : emulator(obd_sim::full_profile(), alternating),
        adapter(emulator, obd_sim::PtyAdapterOptions{dir.path() + "/ttyOBD", nullptr, 0.004}) {}
  obd_sim::Elm327Emulator emulator;
  obd_sim::PtyAdapter adapter;
};

TEST(ObdChannel, LiveFigureEqualsObdFuelOnItsLog) {
  obd::test::TempDir dir;
  EmulatedAdapter car(dir);
  auto& [emulator, adapter] = car;
  std::string error;
  ASSERT_TRUE(adapter.plug(&error)) << error;
  const std::string log = dir.path() + "/obd.csv";
  ObdChannel channel(channel_options(adapter.link_path(), log));
  ASSERT_TRUE(channel.wait_for_every_pid(5.0));
  EXPECT_GE(channel.readings().size(), 5u);
  run_for(channel, 2.5);
  const double now_s = ObdChannel::clock_s();
  ASSERT_TRUE(channel.wait_for_every_pid(2.0, now_s));
  EXPECT_GT(channel.readings().back().t_s, now_s);
  channel.stop();
  ASSERT_GT(channel.readings().size(), 50u);
  const ObdStretch stretch{channel.readings().front().t_s + 0.5, channel.readings().back().t_s - 0.2, "test"};
  const obd::ObdFuelSummary live = channel.fuel(stretch);
  EXPECT_EQ(live.status, obd::ObdFuelStatus::kOk);
  EXPECT_GT(live.cutoff_s, 0.2);
  // Half the time at 1 g/s: the figure is plausible, not only consistent.
  const double window = stretch.stop_s - stretch.start_s;
  EXPECT_NEAR(live.fuel_g, 0.5 * window, 0.15 * window);

  std::ostringstream out, err;
  ASSERT_EQ(obd::run_obd_fuel_command(
                {log, "--start", seconds_text(stretch.start_s), "--stop", seconds_text(stretch.stop_s)}, out, err),
            0)
      << err.str();
  const auto offline = nlohmann::json::parse(out.str());
  // The log keeps times to 1 us: each sample's interval can move by 1 us at
  // the 1 g/s of this drive (values keep 9 digits, far below that). A bound
  // of 1e-6 relative failed once by 1.15e-6 (CI, 2026-12-15).
  EXPECT_NEAR(offline["fuel_g"].get<double>(), live.fuel_g, 1e-6 * 1.0 * static_cast<double>(live.samples + 2));
  EXPECT_EQ(offline["samples"].get<std::uint64_t>(), live.samples);
  EXPECT_EQ(offline["bad_rows"].get<int>(), 0);

  const nlohmann::json s = channel.summary(stretch, 1.23);
  EXPECT_DOUBLE_EQ(s["fuel_g"].get<double>(), live.fuel_g);
  EXPECT_DOUBLE_EQ(s["model_fuel_g"].get<double>(), 1.23);
  EXPECT_EQ(s["readings"].get<std::size_t>(), channel.readings().size());
  ASSERT_EQ(s["pids"].size(), 5u) << s["pids"];
  EXPECT_EQ(s["pids"][0]["pid"], "0x10");
  EXPECT_EQ(s["lambda_source"], "commanded (0x44)");
  EXPECT_TRUE(s["drops"].empty()) << s["drops"];
  // On CAN the fuel's inputs came in one request, rpm with them once a second.
  EXPECT_EQ(s["requests"]["several_pids_per_request"], true) << s["requests"];
  EXPECT_TRUE(s["requests"]["asked_alone"].empty()) << s["requests"];
  ASSERT_EQ(s["requests"]["slow"].size(), 1u) << s["requests"];
  EXPECT_EQ(s["requests"]["slow"][0]["name"], "rpm");
  EXPECT_LT(s["requests"]["sent"].get<std::size_t>(), s["readings"].get<std::size_t>()) << s["requests"];
}

TEST(ObdChannel, VanishedOrSilentDeviceIsCountedAndReadAgain) {
  obd::test::TempDir dir;
  EmulatedAdapter car(dir);
  auto& [emulator, adapter] = car;
  std::string error;
  ASSERT_TRUE(adapter.plug(&error)) << error;
  ObdChannel channel(channel_options(adapter.link_path(), ""));
  run_for(channel, 0.8);
  adapter.unplug();
  const double gone_s = ObdChannel::clock_s();
  // Longer than the meter interpolates across (max_gap_s, 2 s).
  run_for(channel, 2.5);
  ASSERT_TRUE(adapter.plug(&error)) << error;
  run_for(channel, 0.8);
  emulator.inject(obd_sim::Fault::kSilence);
  run_for(channel, 1.0);
  channel.stop();
  const double end_s = channel.readings().back().t_s;
  // Stopping short of the last reading, so every input reaches the stop.
  const nlohmann::json s = channel.summary({channel.readings().front().t_s, end_s - 0.3, "test"}, std::nullopt);
  EXPECT_GE(s["drops"].value("DeviceLost", 0), 1) << s["drops"];
  EXPECT_GE(s["drops"].value("Timeout", 0), 1) << s["drops"];
  EXPECT_GE(s["events"].value("Opened", 0), 2) << s["events"];
  // Readings came back after the replug, and the time without the device
  // is a gap, not fuel.
  EXPECT_GT(end_s, gone_s + 2.5);
  EXPECT_EQ(s["status"], "Gaps");
  EXPECT_GE(s["gaps"].get<int>(), 1);
  EXPECT_GT(s["gap_s"].get<double>(), 2.0);
  EXPECT_TRUE(s["model_fuel_g"].is_null());
}

TEST(ObdChannel, WaitingForAnAbsentDeviceEndsAtTheBound) {
  obd::test::TempDir dir;
  ObdChannel channel(channel_options(dir.path() + "/absent", ""));
  const auto t0 = Steady::now();
  EXPECT_FALSE(channel.wait_for_every_pid(0.3));
  const double waited = std::chrono::duration<double>(Steady::now() - t0).count();
  EXPECT_GE(waited, 0.3);
  EXPECT_LT(waited, 1.0);
  channel.stop();
  EXPECT_GE(channel.summary({0.0, 1.0, "test"}, std::nullopt)["events"].value("OpenFailed", 0), 1);
}

// The stretch of (17) on the channel's clock: sim start + offsets, to the
// ego's end or, when it never got there, the end of the run.
TEST(ObdChannel, EgoStretchIsTheStretchOf17OnTheChannelsClock) {
  nlohmann::json summary = {{"sim_time_s", 120.0},
                            {"vehicles", {{"cav1", {{"reached_end", true}, {"travel_time_s", 85.5}}}}}};
  const ObdStretch reached = ego_stretch(summary, "cav1", 2.0, 1000.0, -400.0);
  EXPECT_DOUBLE_EQ(reached.start_s, 602.0);
  EXPECT_DOUBLE_EQ(reached.stop_s, 687.5);
  EXPECT_EQ(reached.ends, "the ego reached its end");
  summary["vehicles"]["cav1"] = {{"reached_end", false}, {"travel_time_s", nullptr}};
  const ObdStretch cut = ego_stretch(summary, "cav1", 2.0, 1000.0, -400.0);
  EXPECT_DOUBLE_EQ(cut.stop_s, 722.0);
  EXPECT_EQ(cut.ends, "the run ended before the ego reached its end");
}

TEST(ObdChannel, OptionsNeedADeviceAndAGoodBaud) {
  EXPECT_FALSE(obd_channel_options(std::nullopt, std::nullopt));
  const auto o = obd_channel_options(std::string("/dev/rfcomm0:115200"), std::string("obd.csv"));
  ASSERT_TRUE(o);
  EXPECT_EQ(o->device.path, "/dev/rfcomm0");
  EXPECT_EQ(o->device.baud, 115200);
  EXPECT_EQ(o->log_file, "obd.csv");
  EXPECT_THROW(obd_channel_options(std::nullopt, std::string("obd.csv")), core::InputError);
  EXPECT_THROW(obd_channel_options(std::string("/dev/ttyUSB0:1234"), std::nullopt), core::InputError);
}

TEST(ObdChannel, AnUnwritableLogIsAnInputError) {
  try {
    ObdChannel channel(channel_options("/nonexistent/ttyOBD", "/nonexistent/dir/obd.csv"));
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/obd.csv: field '--obd-log': cannot write it", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace gnep::vil
