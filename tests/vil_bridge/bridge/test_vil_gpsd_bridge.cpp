// The bridge with a real gpsd: an NMEA log of a car driving the right lane's
// centre at 3 m/s (lat/lon from the net's own projection, through SUMO) is
// replayed in real time by gpsfake into gpsd; `gnep-cosim vil --source
// gpsd://...` injects the fixes into SUMO. The ego's SUMO position must follow
// the log: on the lane centre and at the log's speed.
#include <gtest/gtest.h>

#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/loop/sumo_launch.h"
#include "gnep/cosim/sumo/road_frame.h"
#include "gpsfake_support.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

constexpr double kSpeed_mps = 3.0;
constexpr double kEpoch_s = 0.1;  // a 10 Hz receiver
constexpr int kEpochs = 140;      // 14 s of driving
// Tolerances of "follows the log": the lane position within 0.1 lane (0.32 m;
// the filter starts from the first fix and RTK positions are exact here) and
// the speed within 0.3 m/s once the filter settled.
constexpr double kLaneTolerance = 0.1;
constexpr double kSpeedTolerance_mps = 0.3;

// GGA + RMC per epoch along the right-lane centre from road s = 0, with UTC
// times from `start_unix_s` (so that fix times are about the wall clock).
std::string nmea_log(double start_unix_s) {
  const cosim::Scenario scenario = cosim::load_scenario(cosim::default_scenario_file());
  const auto dir = testing::fresh_temp_dir("gpsd_bridge_sumo");
  auto sumo = cosim::start_embedded_sumo(cosim::sumo_args(scenario, 1, dir / "sumo.log"));
  const cosim::RoadFrame road(*sumo, scenario.road_edge, scenario.road_origin_m);
  std::string log;
  for (int k = 0; k < kEpochs; ++k) {
    const auto [lon, lat] = sumo->xy_to_geo(road.to_xy({kSpeed_mps * kEpoch_s * k, 0.0}));
    const double t = start_unix_s + kEpoch_s * k;
    const std::time_t whole = static_cast<std::time_t>(t);
    std::tm utc{};
    gmtime_r(&whole, &utc);
    char hms[32], date[16], knots[16];
    std::snprintf(hms, sizeof hms, "%02d%02d%05.2f", utc.tm_hour, utc.tm_min, utc.tm_sec + (t - whole));
    std::snprintf(date, sizeof date, "%02d%02d%02d", utc.tm_mday, utc.tm_mon + 1, utc.tm_year % 100);
    std::snprintf(knots, sizeof knots, "%.3f", kSpeed_mps / 0.514444);
    const std::string la = testing::nmea_angle(lat, true), lo = testing::nmea_angle(lon, false);
    log += testing::with_checksum("GPGGA," + std::string(hms) + "," + la + "," + lo + ",4,12,0.8,250.0,M,-30.0,M,1.0,0001");
    log += testing::with_checksum("GPRMC," + std::string(hms) + ",A," + la + "," + lo + "," + knots + ",90.0," + date + ",,,D");
  }
  sumo->close();
  return log;
}

TEST(VilGpsdBridge, EgoFollowsAnNmeaLogReplayedThroughGpsd) {
  const auto dir = testing::fresh_temp_dir("gpsd_bridge");
  // gpsd takes a few sentences to recognise NMEA; the log starts 1 s ahead.
  const double start = std::time(nullptr) + 1.0;
  testing::write_text(dir / "drive.nmea", nmea_log(start));
  const std::uint16_t port = testing::free_tcp_port();
  // Two sentences per epoch: 0.05 s apart plays the log in real time.
  testing::Gpsfake gpsfake(port, dir / "drive.nmea", dir / "gpsfake.out", kEpoch_s / 2);
  ASSERT_TRUE(gpsfake.started());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const int status = std::system((std::string(GNEP_COSIM_BINARY) + " vil --quiet --max-time 12 --source gpsd://127.0.0.1:" +
                                  std::to_string(port) + " --out " + (dir / "out").string() + " >" +
                                  (dir / "vil.log").string() + " 2>&1")
                                     .c_str());
  gpsfake.stop();
  ASSERT_EQ(status, 0) << testing::read_text(dir / "vil.log");
  const auto s = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  EXPECT_GT(s["vil"]["poses_accepted"].get<int>(), 30) << s["vil"];
  // The ego's rows while it moved with the fixes (after the filter's first
  // second): on the lane centre, at the log's speed.
  std::istringstream csv(testing::read_text(dir / "out/trajectories.csv"));
  std::string line;
  std::getline(csv, line);
  int moving = 0;
  double first_t = -1, s_first = 0, last_t = 0, s_last = 0;
  while (std::getline(csv, line)) {
    if (line.find(",cav1,cav,") == std::string::npos) continue;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    const double t = std::stod(f[0]), s_m = std::stod(f[3]), l = std::stod(f[4]), v = std::stod(f[7]);
    if (s_m < 0.5) continue;  // still at its spawn, before the first fix
    if (first_t < 0) first_t = t, s_first = s_m;
    EXPECT_NEAR(l, 0.0, kLaneTolerance) << "t " << t;
    if (t - first_t > 1.0 && v > 0.5) {
      EXPECT_NEAR(v, kSpeed_mps, kSpeedTolerance_mps) << "t " << t;
      ++moving;
      last_t = t, s_last = s_m;
    }
  }
  EXPECT_GT(moving, 30);
  // Position advanced at the log's speed over the stretch it was followed.
  EXPECT_NEAR((s_last - s_first) / (last_t - first_t), kSpeed_mps, 0.5);
}

}  // namespace
}  // namespace gnep::vil
