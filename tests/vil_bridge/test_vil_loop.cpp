// The whole vehicle-in-the-loop loop on loopback: `gnep-cosim vil` (the
// bridge, with SUMO and the ghost vehicles) and `gnep-car-sim` (the car:
// lane-change logic, NMPC, noisy plant) as separate processes, through
// sub-scenario 1 in real time (about 90 s), then the same scenario in SiL for
// comparison; then a free-road drive at 17 m/s (about 45 s). The pose the
// bridge injects at each step is scored against the car's true pose at the
// instant SUMO shows that step (the car's --truth-log). The car emulator also plays the car's OBD-II adapter (an
// emulated ELM327 on a pty, its MAF and lambda made from the car's own (17)
// fuel), and the bridge reads it: the fuel it measures must match
// the car's (17) fuel over the same stretch, and `obd-fuel` on the bridge's
// log must give the bridge's figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "gnep/core/percentile.h"
#include "gnep/tracker/road_frame.h"
#include "gnep/vil/car_sim/car_sim_core.h"
#include "vil_loop_support.h"

namespace gnep::vil {
namespace {

// The ego's energy in ViL may differ from SiL: the car is a different
// controller (NMPC on a kinematic bicycle) with its own noise, and poses
// reach SUMO a step late. 25 % is our stated band (a manual run of this
// build: ViL 45.7 g, SiL 48.6-48.8 g over seeds 1-3).
constexpr double kEnergyBand = 0.25;
// The measured fuel against the car's (17) fuel for the same drive: the
// issue's 2 %. What separates them: sampling (each PID every ~0.25 s against
// the car's 100 Hz plant), linear interpolation across the cut-off
// boundaries, PID quantisation (MAF 0.01 g/s, load 0.4 %), and the reply
// time between the car's state and the reading's timestamp. Five runs
// measured -0.11, -0.18, -1.31, -0.53 and -0.44 %, the worst one where (17)
// flickered between burning and cut-off 90 times (vil_bridge/OBD.md,
// "Measured"; tools/obd_fuel_breakdown.py on the test's directory).
constexpr double kObdFuelBand = 0.02;
// The pose error at injection, against its targets: the pose the
// bridge injects at a step against the car's true pose at the instant SUMO
// shows that step, p99 <= 0.3 m lateral and <= 1 m along the road at up to
// 17 m/s (the scenario's top speed).
constexpr double kLateralErrorP99Max_m = 0.3;
constexpr double kAlongErrorP99Max_m = 1.0;

// One row of a CSV of numbers, split at the commas; empty when the row is
// short (the last line of a killed process).
std::vector<double> numbers(const std::string& line, std::size_t fields) {
  std::vector<double> out;
  std::stringstream row(line);
  for (std::string f; std::getline(row, f, ',');) out.push_back(f.empty() ? NAN : std::stod(f));
  if (out.size() < fields) out.clear();
  return out;
}

std::vector<std::vector<double>> csv_rows(const std::filesystem::path& file, std::size_t fields) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    auto row = numbers(line, fields);
    if (!row.empty()) rows.push_back(std::move(row));
  }
  return rows;
}

struct PoseErrors {
  std::vector<double> along_m, lateral_m;  // absolute
  std::vector<double> speed_mps;           // the car's true speed at each
  double max_speed_mps = 0.0;
};

// Every injected pose (injections.csv: wall_time_s,predicted_to_s,sim_time_s,
// x_m,y_m,...; wall_time_s the instant SUMO shows it)
// against the car's truth log (wall_time_s,x_m,y_m,heading_rad,speed_mps,
// s_m,l_lanes; every 10 ms) linearly interpolated at the injection instant:
// both files are on CLOCK_REALTIME of this host. Along-road and lateral in
// the car's own road frame (the default two_lane road), where the truth's s
// and l are.
PoseErrors pose_errors_at_injection(const std::filesystem::path& injections, const std::filesystem::path& truth) {
  const auto injected = csv_rows(injections, 10);
  const auto real = csv_rows(truth, 7);
  const tracker::StraightRoad road = car_sim::make_road({});
  PoseErrors e;
  for (const auto& inj : injected) {
    const double t = inj[0];
    auto hi =
        std::lower_bound(real.begin(), real.end(), t, [](const std::vector<double>& r, double x) { return r[0] < x; });
    if (hi == real.begin() || hi == real.end()) continue;  // outside the car's drive
    const auto& b = *hi;
    const auto& a = *(hi - 1);
    const double w = (t - a[0]) / (b[0] - a[0]);
    const auto lerp = [&](int i) { return a[i] + w * (b[i] - a[i]); };
    const core::RoadPose at = road.to_road({inj[3], inj[4]});
    e.along_m.push_back(std::abs(at.s_m - lerp(5)));
    e.lateral_m.push_back(std::abs(at.l_lanes - lerp(6)) * road.lane_width_m());
    e.speed_mps.push_back(lerp(4));
    e.max_speed_mps = std::max(e.max_speed_mps, lerp(4));
  }
  return e;
}

// The errors of the steps at which the car drove at least min_speed_mps.
PoseErrors at_speed(const PoseErrors& all, double min_speed_mps) {
  PoseErrors fast;
  for (std::size_t i = 0; i < all.speed_mps.size(); ++i) {
    if (all.speed_mps[i] < min_speed_mps) continue;
    fast.along_m.push_back(all.along_m[i]);
    fast.lateral_m.push_back(all.lateral_m[i]);
    fast.speed_mps.push_back(all.speed_mps[i]);
    fast.max_speed_mps = std::max(fast.max_speed_mps, all.speed_mps[i]);
  }
  return fast;
}

void print_errors(const char* what, const PoseErrors& e) {
  std::printf(
      "%s: pose error at injection (%zu steps, car up to %.1f m/s): along-road p50 %.3f / p99 %.3f / max %.3f m,"
      " lateral p50 %.3f / p99 %.3f / max %.3f m\n",
      what, e.along_m.size(), e.max_speed_mps, core::percentile(e.along_m, 50), core::percentile(e.along_m, 99),
      core::percentile(e.along_m, 100), core::percentile(e.lateral_m, 50), core::percentile(e.lateral_m, 99),
      core::percentile(e.lateral_m, 100));
}

std::string spread_text(const nlohmann::json& block) {
  char text[96];
  std::snprintf(text, sizeof text, "p50 %.2f / p99 %.2f / max %.2f ms", block["p50"].get<double>(),
                block["p99"].get<double>(), block["max"].get<double>());
  return text;
}

// The car's (17) fuel between two instants of its monotonic clock, from its
// fuel log (time_s,speed_mps,accel_mps2,fuel_rate_g_per_s,fuel_g; fuel_g
// cumulative), linearly interpolated.
double car_fuel_between(const std::filesystem::path& log, double start_s, double stop_s) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::pair<double, double>> cumulative;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string field[5];
    for (auto& f : field) std::getline(row, f, ',');
    if (field[4].empty()) continue;  // the last line of a killed run
    cumulative.emplace_back(std::stod(field[0]), std::stod(field[4]));
  }
  const auto at = [&](double t) -> double {
    if (cumulative.empty() || t < cumulative.front().first || t > cumulative.back().first) return NAN;
    auto hi = std::lower_bound(cumulative.begin(), cumulative.end(), t,
                               [](const std::pair<double, double>& e, double x) { return e.first < x; });
    if (hi == cumulative.begin()) return hi->second;
    const auto lo = hi - 1;
    return lo->second + (hi->second - lo->second) * (t - lo->first) / (hi->first - lo->first);
  };
  return at(stop_s) - at(start_s);
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9f", v);
  return buf;
}

TEST(VilLoop, CarEmulatorDrivesTheEgoThroughSubScenario1) {
  testing::CarAndBridge loop("vil_loop");
  const auto& dir = loop.dir;
  loop.run("--idle-timeout 3 --max-time 400 --obd-pty " + loop.path("ttyOBD") + " --fuel-log " +
               loop.path("car_fuel.csv") + " --truth-log " + loop.path("car_truth.csv"),
           "--obd " + loop.path("ttyOBD") + " --obd-log " + loop.path("obd.csv") + " --out " + loop.path("vil"));
  const int bridge_status = loop.bridge_status, car_status = loop.car_status;
  ASSERT_EQ(bridge_status, 0) << testing::read_text(dir / "bridge.log");
  EXPECT_EQ(car_status, 0) << testing::read_text(dir / "car.log");
  const auto vil = nlohmann::json::parse(testing::read_text(dir / "vil/summary.json"));
  const auto& ego = vil["vehicles"]["cav1"];
  EXPECT_TRUE(ego["reached_end"].get<bool>()) << ego;
  EXPECT_EQ(vil["collisions"]["sumo"], 0);
  EXPECT_EQ(vil["collisions"]["geometric"], 0);
  EXPECT_GT(vil["vil"]["poses_accepted"].get<int>(), 500) << vil["vil"];
  EXPECT_GT(vil["vil"]["commands_sent"].get<int>(), 300) << vil["vil"];

  // The pose error at injection: what SUMO got against where the car was.
  const PoseErrors errors = pose_errors_at_injection(dir / "vil/injections.csv", dir / "car_truth.csv");
  ASSERT_GT(errors.along_m.size(), 500u) << "injections scored against the truth log";
  const double along_p99 = core::percentile(errors.along_m, 99), lateral_p99 = core::percentile(errors.lateral_m, 99);
  const auto& split = vil["vil"]["latency_split"];
  print_errors("ViL sub-scenario 1", errors);
  std::printf(
      "ViL latency fix -> injection instant p50 %.2f / p99 %.2f ms: network + decode %s (network %s, in the"
      " socket until the step's poll + decode %s), filter %s, wait for the step %s; steps overrun %ld of %ld"
      " (worst %.2f ms)\n",
      vil["vil"]["latency_ms_p50"].get<double>(), vil["vil"]["latency_ms_p99"].get<double>(),
      spread_text(split["network_decode_ms"]).c_str(), spread_text(split["network_ms"]).c_str(),
      spread_text(split["queued_decode_ms"]).c_str(), spread_text(split["filter_ms"]).c_str(),
      spread_text(split["step_wait_ms"]).c_str(), vil["vil"]["step_overruns"].get<long>(),
      vil["vil"]["paced_steps"].get<long>(), vil["vil"]["worst_overrun_ms"].get<double>());
  EXPECT_LE(lateral_p99, kLateralErrorP99Max_m);
  EXPECT_LE(along_p99, kAlongErrorP99Max_m);
  // The parts add up to the whole, pose by pose, so their medians cannot
  // exceed the total's p99.
  for (const char* part : {"network_decode_ms", "filter_ms", "step_wait_ms"}) {
    EXPECT_EQ(split[part]["samples"], vil["vil"]["latency_samples"]) << part;
    EXPECT_LE(split[part]["p50"].get<double>(), vil["vil"]["latency_ms_p99"].get<double>()) << part;
  }
  EXPECT_EQ(split["network_ms"]["samples"], vil["vil"]["latency_samples"]) << "kernel receive times";

  // The measured fuel against the car's own (17) fuel over the same stretch.
  const auto& obd = vil["vil"]["obd"];
  ASSERT_TRUE(obd.is_object()) << vil["vil"];
  EXPECT_EQ(obd["status"], "Ok") << obd;
  EXPECT_EQ(obd["lambda_source"], "commanded (0x44)") << obd;
  const double start_s = obd["stretch"]["start_s"].get<double>(), stop_s = obd["stretch"]["stop_s"].get<double>();
  const double measured = obd["fuel_g"].get<double>();
  const double car_g = car_fuel_between(dir / "car_fuel.csv", start_s, stop_s);
  std::printf(
      "ViL OBD fuel %.3f g, car (17) %.3f g over the same %.2f s (%+.2f %%); bridge's (17) of the ego %.3f g;"
      " cut-off %.2f s, readings %d, drops %s\n",
      measured, car_g, stop_s - start_s, 100.0 * (measured - car_g) / car_g, obd["model_fuel_g"].get<double>(),
      obd["cutoff_s"].get<double>(), obd["readings"].get<int>(), obd["drops"].dump().c_str());
  EXPECT_LE(std::abs(measured - car_g) / car_g, kObdFuelBand)
      << "OBD " << measured << " g, car (17) " << car_g << " g; " << obd;

  // The offline path on the bridge's log of the same readings: the same figure
  // (the log keeps times to 1 us and values to 9 digits).
  const std::string offline_out = (dir / "obd_fuel.json").string();
  ASSERT_EQ(std::system((std::string(GNEP_COSIM_BINARY) + " obd-fuel " + (dir / "obd.csv").string() + " --start " +
                         number_text(start_s) + " --stop " + number_text(stop_s) + " >" + offline_out + " 2>&1")
                            .c_str()),
            0)
      << testing::read_text(offline_out);
  const auto offline = nlohmann::json::parse(testing::read_text(offline_out));
  EXPECT_NEAR(offline["fuel_g"].get<double>(), measured, 1e-6 * measured) << offline;
  EXPECT_EQ(offline["bad_rows"].get<int>(), 0) << offline;

  ASSERT_EQ(std::system((std::string(GNEP_COSIM_BINARY) + " run --planner gnep --quiet --out " +
                         (dir / "sil").string() + " >" + (dir / "sil.log").string() + " 2>&1")
                            .c_str()),
            0)
      << testing::read_text(dir / "sil.log");
  const auto sil = nlohmann::json::parse(testing::read_text(dir / "sil/summary.json"));
  const double e_vil = ego["energy_g"].get<double>(), e_sil = sil["vehicles"]["cav1"]["energy_g"].get<double>();
  EXPECT_LE(std::abs(e_vil - e_sil) / e_sil, kEnergyBand) << "ViL " << e_vil << " g, SiL " << e_sil << " g";
}

// The targets hold "at up to 17 m/s", and in sub-scenario 1 the
// ego, held up by the CAVs ahead and the impeding vehicle, stays near
// 13 m/s. So a second drive: the front CAV (cav4) as the ViL car on a free
// road with a 17 m/s preference (tests/vil_bridge/data/free_road_17.yaml),
// scored the same way, over the whole drive and over its steps at 16 m/s
// and more.
TEST(VilLoop, PoseErrorAtInjectionHoldsAtTheTopSpeed) {
  // "At 17 m/s": within 1 m/s of it, the spread of the car's NMPC tracking
  // its plan's speed (the plans hold 17 m/s; the car's noisy plant wanders
  // about it).
  constexpr double kTopSpeedBand_mps = 1.0;
  // Enough steps near the top speed that their p99 is not the largest one:
  // 100 steps are 10 s at 17 m/s. The drive is stopped at 35 s: the car is
  // at 16 m/s after about 11 s, so about twice that many are scored.
  constexpr std::size_t kMinStepsAtTopSpeed = 100;
  testing::CarAndBridge loop("vil_loop_17");
  const auto& dir = loop.dir;
  loop.run("--idle-timeout 3 --max-time 200 --truth-log " + loop.path("car_truth.csv"),
           std::string("--scenario ") + GNEP_SOURCE_DIR + "/tests/vil_bridge/data/free_road_17.yaml --ego cav4" +
               " --max-time 35 --out " + loop.path("vil"));
  const int bridge_status = loop.bridge_status, car_status = loop.car_status;
  ASSERT_EQ(bridge_status, 0) << testing::read_text(dir / "bridge.log");
  EXPECT_EQ(car_status, 0) << testing::read_text(dir / "car.log");
  const auto vil = nlohmann::json::parse(testing::read_text(dir / "vil/summary.json"));
  const PoseErrors errors = pose_errors_at_injection(dir / "vil/injections.csv", dir / "car_truth.csv");
  const PoseErrors fast = at_speed(errors, 17.0 - kTopSpeedBand_mps);
  print_errors("ViL free road, whole drive", errors);
  print_errors("ViL free road, at >= 16 m/s", fast);
  std::printf("ViL free road: steps overrun %ld of %ld (worst %.2f ms)\n", vil["vil"]["step_overruns"].get<long>(),
              vil["vil"]["paced_steps"].get<long>(), vil["vil"]["worst_overrun_ms"].get<double>());
  ASSERT_GE(fast.along_m.size(), kMinStepsAtTopSpeed) << "the car must reach 17 m/s";
  EXPECT_LE(core::percentile(errors.lateral_m, 99), kLateralErrorP99Max_m);
  EXPECT_LE(core::percentile(errors.along_m, 99), kAlongErrorP99Max_m);
  EXPECT_LE(core::percentile(fast.lateral_m, 99), kLateralErrorP99Max_m);
  EXPECT_LE(core::percentile(fast.along_m, 99), kAlongErrorP99Max_m);
  EXPECT_EQ(vil["collisions"]["sumo"], 0);
}

}  // namespace
}  // namespace gnep::vil
