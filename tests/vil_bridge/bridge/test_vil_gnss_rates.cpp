// Any common GNSS receiver rate is followed or refused loudly. A drive of the
// car emulator (its NMPC on its noisy plant, in simulated time: 2 s standing,
// 1.5 m/s^2 up to the paper's 17 m/s, cruising, braking at 2 m/s^2) is
// recorded as NMEA (GGA + RMC per epoch, a day ago) at 1, 5, 10 and 20 Hz and
// replayed by gpsfake into gpsd; `gnep-cosim vil --source gpsd://` drives the
// front CAV of a free road with it. At 5, 10 and 20 Hz the stream is
// followed: the pose injected at each step is scored against the drive's
// truth at the fix-clock instant it stands for (injections.csv:
// predicted_to_s - clock_offset_s). At 1 Hz the ghost would be predicted up
// to 34 m past its last fix at 17 m/s: the run is refused with one line
// naming the rate and --max-prediction-m, within 3 s of the stream's first
// fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "gnep/core/angle.h"
#include "gnep/core/percentile.h"
#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/loop/sumo_launch.h"
#include "gnep/vil/car_sim/car_sim_core.h"
#include "gpsfake_support.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

using core::kPi;
// The ego: the front CAV of tests/vil_bridge/data/free_road_17.yaml, which
// starts 3 x 15 m ahead of cav1 on the right lane.
constexpr const char* kEgo = "cav4";
constexpr double kStartS_m = 45.0;
constexpr double kStandingS = 2.0;
constexpr double kDriveS = 24.0;
// The receiver rates of the test: 1 Hz (refused, then followed when forced),
// 5, 10 and 20 Hz.
constexpr double kRates[] = {1.0, 5.0, 10.0, 20.0};
// The targets for the pose error at injection at up to 17 m/s (the
// ViL loop test's): p99 <= 0.3 m lateral, <= 1 m along the road.
constexpr double kLateralP99Max_m = 0.3;
constexpr double kAlongP99Max_m = 1.0;
// The refusal must come within this of the stream's first fix.
constexpr double kRefusalWithinS = 3.0;

// The planned speed profile: 1.5 m/s^2 to 17 m/s, cruise, 2 m/s^2 down to
// 11 m/s from 19 s, cruise.
double planned_speed(double t) {
  if (t < 0.0) return 0.0;
  const double up_s = 17.0 / 1.5;
  if (t < up_s) return 1.5 * t;
  if (t < 19.0) return 17.0;
  return std::max(11.0, 17.0 - 2.0 * (t - 19.0));
}

double planned_s(double t) {
  double s = kStartS_m;
  const double dt = 0.01;
  for (double u = 0.0; u < t - 1e-9; u += dt) s += 0.5 * (planned_speed(u) + planned_speed(u + dt)) * dt;
  return s;
}

struct TruthRow {
  double t_s;  // from the drive's start
  double x_m, y_m, heading_rad, speed_mps, s_m, l_lanes;
};

// The car emulator through the drive, commanded as the bridge would (a plan
// every 0.1 s), its pose after every plant step.
std::vector<TruthRow> car_drive() {
  car_sim::CarSimCoreOptions o;
  o.seed = 1;
  car_sim::CarSimCore car(o);
  std::vector<TruthRow> truth;
  const auto command = [](double t) {
    CommandMessage c;
    c.plan_time_s = t;
    c.frame = PlanFrame::kRoad;
    for (int k = 0; k < 20; ++k)
      c.trajectory.push_back({0.4 * k, {planned_s(t + 0.4 * k), 0.0}, planned_speed(t + 0.4 * k)});
    return c;
  };
  for (int step = 0; step <= static_cast<int>(std::lround(kDriveS / 0.01)); ++step) {
    const double t = 0.01 * step;
    if (step % 10 == 0) car.on_command(command(t), t);
    car.advance_to(t);
    const PoseMeasurement p = car.pose();
    const core::RoadPose r = car.road_position();
    truth.push_back({car.plant_time_s(), p.net.x_m, p.net.y_m, *p.heading_rad, *p.speed_mps, r.s_m, r.l_lanes});
  }
  return truth;
}

TruthRow truth_at(const std::vector<TruthRow>& truth, double t) {
  if (t <= truth.front().t_s) {
    TruthRow r = truth.front();
    r.speed_mps = 0.0;
    return r;
  }
  auto hi = std::lower_bound(truth.begin(), truth.end(), t, [](const TruthRow& r, double x) { return r.t_s < x; });
  if (hi == truth.end()) return truth.back();
  const TruthRow& b = *hi;
  const TruthRow& a = *(hi - 1);
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  const auto lerp = [w](double p, double q) { return p + w * (q - p); };
  return {t,
          lerp(a.x_m, b.x_m),
          lerp(a.y_m, b.y_m),
          lerp(a.heading_rad, b.heading_rad),
          lerp(a.speed_mps, b.speed_mps),
          lerp(a.s_m, b.s_m),
          lerp(a.l_lanes, b.l_lanes)};
}

// GGA + RMC at rate_hz from the standing start through the drive, the log's
// first epoch at log_start_unix_s (drive time -kStandingS).
std::string nmea_log(const std::vector<TruthRow>& truth, double rate_hz, double log_start_unix_s,
                     cosim::SumoConnection& sumo) {
  std::string out;
  const int epochs = static_cast<int>(std::lround((kStandingS + kDriveS) * rate_hz));
  for (int k = 0; k <= epochs; ++k) {
    const double t = -kStandingS + k / rate_hz;
    const TruthRow r = truth_at(truth, t);
    const auto [lon, lat] = sumo.xy_to_geo({r.x_m, r.y_m});
    const auto [lon2, lat2] = sumo.xy_to_geo({r.x_m + std::cos(r.heading_rad), r.y_m + std::sin(r.heading_rad)});
    double course = std::atan2((lon2 - lon) * std::cos(lat * kPi / 180.0), lat2 - lat) * 180.0 / kPi;
    if (course < 0) course += 360.0;
    char knots[16], track[16];
    std::snprintf(knots, sizeof knots, "%.3f", r.speed_mps / 0.514444);
    std::snprintf(track, sizeof track, "%.2f", course);
    std::string date;
    const std::string hms = testing::nmea_time(log_start_unix_s + k / rate_hz, &date);
    const std::string la = testing::nmea_angle(lat, true), lo = testing::nmea_angle(lon, false);
    out += testing::with_checksum("GPGGA," + hms + "," + la + "," + lo + ",4,12,0.8,250.0,M,-30.0,M,1.0,0001");
    out += testing::with_checksum("GPRMC," + hms + ",A," + la + "," + lo + "," + knots + "," + track + "," + date +
                                  ",,,D");
  }
  return out;
}

struct RateRun {
  std::filesystem::path dir;
  double rate_hz = 0;
  int status = -1;
  std::string output;
  double wall_s = 0;
  nlohmann::json summary;
  std::vector<double> along_m, lateral_m;
};

std::vector<std::vector<double>> csv_numbers(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f.empty() ? NAN : std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

RateRun run_at(double rate_hz, const std::string& nmea, double log_start_unix_s, const std::vector<TruthRow>& truth,
               std::uint16_t port, const std::string& extra_args = "") {
  RateRun run;
  run.rate_hz = rate_hz;
  run.dir = testing::fresh_temp_dir("gnss_rate_" + std::to_string(static_cast<int>(rate_hz)) +
                                    (extra_args.empty() ? "" : "_override"));
  const auto& dir = run.dir;
  testing::write_text(dir / "drive.nmea", nmea);
  // Two sentences per epoch: half the period apart plays the log at its rate.
  testing::Gpsfake gpsfake(port, dir / "drive.nmea", dir / "gpsfake.out", 0.5 / rate_hz);
  if (!gpsfake.started()) return run;
  test_support::wait_until([&] { return testing::tcp_port_open(port); }, 15.0, 0.1);
  const auto t0 = std::chrono::steady_clock::now();
  run.status = std::system((std::string(GNEP_COSIM_BINARY) + " vil --quiet --scenario " + GNEP_SOURCE_DIR +
                            "/tests/vil_bridge/data/free_road_17.yaml --ego " + kEgo + " --max-time 30 " + extra_args +
                            " --source gpsd://127.0.0.1:" + std::to_string(port) + " --out " + (dir / "out").string() +
                            " >" + (dir / "vil.log").string() + " 2>&1")
                               .c_str());
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  gpsfake.stop();
  run.output = testing::read_text(dir / "vil.log");
  if (run.status != 0) return run;
  run.summary = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  // wall_time_s,predicted_to_s,sim_time_s,x_m,y_m,s_m,l_lanes,heading_rad,speed_mps,age_ms,clock_offset_s
  const tracker::StraightRoad road = car_sim::make_road({});
  // Each scored injection, for a look at where the error is.
  std::ofstream scored(dir / "scored.csv");
  scored << "drive_time_s,along_error_m,lateral_error_m,speed_mps,age_ms,clock_offset_s\n";
  for (const auto& row : csv_numbers(dir / "out/injections.csv")) {
    if (row.size() < 11 || std::isnan(row[10])) continue;
    const double t = row[1] - row[10] - (log_start_unix_s + kStandingS);
    if (t < 0.0 || t > kDriveS) continue;  // the drive itself, not the standing start or past its end
    const TruthRow real = truth_at(truth, t);
    const core::RoadPose at = road.to_road({row[3], row[4]});
    run.along_m.push_back(std::abs(at.s_m - real.s_m));
    run.lateral_m.push_back(std::abs(at.l_lanes - real.l_lanes) * road.lane_width_m());
    scored << t << "," << at.s_m - real.s_m << "," << (at.l_lanes - real.l_lanes) * road.lane_width_m() << ","
           << real.speed_mps << "," << row[9] << "," << row[10] << "\n";
  }
  return run;
}

TEST(VilGnssRates, CommonReceiverRatesAreFollowedOrRefusedInOneLine) {
  const std::vector<TruthRow> truth = car_drive();
  const double top_speed = std::max_element(truth.begin(), truth.end(), [](const TruthRow& a, const TruthRow& b) {
                             return a.speed_mps < b.speed_mps;
                           })->speed_mps;
  ASSERT_GT(top_speed, 16.0) << "the car must reach the top speed";
  // A drive recorded a day ago, as a test track's log is replayed.
  const double log_start_unix_s = std::floor(static_cast<double>(std::time(nullptr))) - 86400.0;
  std::vector<std::string> logs;
  {
    const cosim::Scenario scenario = cosim::load_scenario(cosim::default_scenario_file());
    const auto dir = testing::fresh_temp_dir("gnss_rates_sumo");
    auto sumo = cosim::start_embedded_sumo(cosim::sumo_args(scenario, 1, dir / "sumo.log"));
    for (double hz : kRates) logs.push_back(nmea_log(truth, hz, log_start_unix_s, *sumo));
    sumo->close();
  }

  // 1 Hz: refused, one line, within 3 s of the first fix.
  const RateRun one = run_at(1.0, logs[0], log_start_unix_s, truth, testing::free_tcp_port());
  ASSERT_TRUE(WIFEXITED(one.status)) << one.output;
  EXPECT_EQ(WEXITSTATUS(one.status), 2) << one.output;
  const auto at = one.output.find("gnep-cosim: pose stream: 1.0 Hz");
  ASSERT_NE(at, std::string::npos) << one.output;
  const std::string line = one.output.substr(at, one.output.find('\n', at) - at);
  EXPECT_NE(line.find("--max-prediction-m"), std::string::npos) << line;
  EXPECT_EQ(one.output.find('\n', at), one.output.size() - 1) << "the refusal is the last line:\n" << one.output;
  double fixes_s = NAN;
  const auto in = line.find(" fixes in ");
  ASSERT_NE(in, std::string::npos) << line;
  fixes_s = std::stod(line.substr(in + 10));
  std::printf("1 Hz: refused after %.1f s of the stream (the bridge ran %.1f s in all, SUMO's start included): %s\n",
              fixes_s, one.wall_s, line.c_str());
  EXPECT_LE(fixes_s, kRefusalWithinS) << line;
  EXPECT_FALSE(std::filesystem::exists(one.dir / "out/summary.json"));

  // The four drives that are followed run at once: each is a gpsfake of its
  // own on its own port and a bridge of its own in its own folder, and each
  // keeps real time by itself (one after the other, the test took 137 s).
  const std::vector<std::uint16_t> ports = testing::free_tcp_ports(logs.size());
  ASSERT_EQ(ports.size(), logs.size());
  std::vector<std::future<RateRun>> drives;
  drives.push_back(std::async(std::launch::async, [&] {
    return run_at(1.0, logs[0], log_start_unix_s, truth, ports[0], "--max-prediction-m 34");
  }));
  for (std::size_t i = 1; i < logs.size(); ++i) {
    drives.push_back(std::async(std::launch::async,
                                [&, i] { return run_at(kRates[i], logs[i], log_start_unix_s, truth, ports[i]); }));
  }
  std::vector<RateRun> runs;
  for (auto& d : drives) runs.push_back(d.get());

  // The same stream with the bound raised as the line says: followed, the
  // watchdog's limit two periods, the ghost predicted up to 1 s between fixes.
  const RateRun& forced = runs[0];
  ASSERT_EQ(forced.status, 0) << forced.output;
  const auto& forced_rate = forced.summary["vil"]["pose_rate"];
  EXPECT_DOUBLE_EQ(forced_rate["stale_after_s"].get<double>(), 2.0) << forced_rate;
  EXPECT_EQ(forced.summary["vil"]["stream_transitions"][0]["to"], "fresh") << forced.summary["vil"];
  ASSERT_GT(forced.along_m.size(), 150u) << forced.output;
  std::printf(
      "1 Hz with --max-prediction-m 34: followed, stale after %.2f s; pose error at injection (%zu steps): along p50 "
      "%.3f / p99 %.3f / max %.3f m, lateral p50 %.3f / p99 %.3f / max %.3f m\n",
      forced_rate["stale_after_s"].get<double>(), forced.along_m.size(), core::percentile(forced.along_m, 50),
      core::percentile(forced.along_m, 99), core::percentile(forced.along_m, 100),
      core::percentile(forced.lateral_m, 50), core::percentile(forced.lateral_m, 99),
      core::percentile(forced.lateral_m, 100));

  // 5, 10, 20 Hz: followed.
  for (std::size_t i = 1; i < logs.size(); ++i) {
    const double hz = kRates[i];
    const RateRun& r = runs[i];
    ASSERT_EQ(r.status, 0) << hz << " Hz:\n" << r.output;
    const auto& vil = r.summary["vil"];
    const auto& rate = vil["pose_rate"];
    ASSERT_FALSE(rate["hz"].is_null()) << rate;
    EXPECT_NEAR(rate["hz"].get<double>(), hz, 0.02 * hz) << rate;
    EXPECT_TRUE(rate["safe"].get<bool>()) << rate;
    EXPECT_DOUBLE_EQ(rate["stale_after_s"].get<double>(), 0.5) << rate;
    EXPECT_NEAR(rate["worst_prediction_m"].get<double>(), 8.5, 1e-6) << rate;
    char said[64];
    std::snprintf(said, sizeof said, "vil: pose stream at %.1f Hz", hz);
    EXPECT_TRUE(testing::contains(r.output, said)) << r.output;
    EXPECT_LE(vil["stale_episodes"].get<int>(), 1) << vil << " (the stream ends before the run does)";
    ASSERT_GT(r.along_m.size(), 150u) << hz << " Hz: injections scored";
    const double along_p99 = core::percentile(r.along_m, 99), lateral_p99 = core::percentile(r.lateral_m, 99);
    std::printf(
        "%.0f Hz: followed; rate %.2f Hz, stale after %.2f s, ghost predicted %.2f m between fixes, at most %.1f m at "
        "%.1f m/s; pose error at injection (%zu steps, car up to %.1f m/s): along p50 %.3f / p99 %.3f / max %.3f m, "
        "lateral p50 %.3f / p99 %.3f / max %.3f m\n",
        hz, rate["hz"].get<double>(), rate["stale_after_s"].get<double>(), rate["between_fixes_m"].get<double>(),
        rate["worst_prediction_m"].get<double>(), rate["top_speed_mps"].get<double>(), r.along_m.size(), top_speed,
        core::percentile(r.along_m, 50), along_p99, core::percentile(r.along_m, 100), core::percentile(r.lateral_m, 50),
        lateral_p99, core::percentile(r.lateral_m, 100));
    EXPECT_LE(along_p99, kAlongP99Max_m) << hz << " Hz";
    EXPECT_LE(lateral_p99, kLateralP99Max_m) << hz << " Hz";
  }
}

}  // namespace
}  // namespace gnep::vil
