// The bridge with a real gpsd: NMEA logs of a car driving the right lane
// (lat/lon from the net's own projection, through SUMO) replayed in real time
// by gpsfake into gpsd; `gnep-cosim vil --source gpsd://...` injects the
// fixes into SUMO.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "gnep/core/angle.h"
#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/loop/sumo_launch.h"
#include "gnep/cosim/sumo/road_frame.h"
#include "gpsfake_support.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

using core::kPi;
constexpr double kEpoch_s = 0.1;  // a 10 Hz receiver

// What one epoch of a log reports.
enum class Epoch { kGood, kOffRoad, kTeleport, kNoFix, kNanPosition };

struct LogSpec {
  double start_unix_s = 0.0;  // UTC time of the first epoch
  double speed_mps = 3.0;
  int epochs = 140;
  int standing_epochs = 0;  // first, the car stands at s = 0 for these
  double lane = 0.0;        // lane position driven (lane units, 0 = right lane's centre)
  std::function<Epoch(int)> kind = [](int) { return Epoch::kGood; };
};

struct Log {
  std::string nmea;
  std::vector<core::RoadPose> path;    // where the good epochs put the car
  std::vector<core::PointXY> path_xy;  // the same in the net
  double lane_width_m = 0.0;
};

// GGA + RMC per epoch along the right-lane centre from road s = 0; the
// course over ground is the road's own (true north, from the projection).
Log nmea_log(const LogSpec& spec) {
  const cosim::Scenario scenario = cosim::load_scenario(cosim::default_scenario_file());
  const auto dir = testing::fresh_temp_dir("gpsd_bridge_sumo");
  auto sumo = cosim::start_embedded_sumo(cosim::sumo_args(scenario, 1, dir / "sumo.log"));
  const cosim::RoadFrame road(*sumo, scenario.road_edge, scenario.road_origin_m);
  Log log;
  const core::PointXY right = road.to_xy({0.0, 0.0}), left = road.to_xy({0.0, 1.0});
  log.lane_width_m = std::hypot(left.x_m - right.x_m, left.y_m - right.y_m);
  for (int k = 0; k < spec.epochs; ++k) {
    const bool standing = k < spec.standing_epochs;
    core::RoadPose at{standing ? 0.0 : spec.speed_mps * kEpoch_s * (k - spec.standing_epochs), spec.lane};
    const Epoch kind = spec.kind(k);
    if (kind == Epoch::kGood) log.path.push_back(at), log.path_xy.push_back(road.to_xy(at));
    if (kind == Epoch::kTeleport) at.s_m += 60.0;
    core::PointXY xy = road.to_xy(at);
    if (kind == Epoch::kOffRoad) xy.y_m += 60.0;
    const auto [lon, lat] = sumo->xy_to_geo(xy);
    const auto [lon2, lat2] = sumo->xy_to_geo(road.to_xy({at.s_m + 1.0, spec.lane}));
    char knots[16];
    std::snprintf(knots, sizeof knots, "%.3f", standing ? 0.0 : spec.speed_mps / 0.514444);
    const double course = std::atan2((lon2 - lon) * std::cos(lat * kPi / 180.0), lat2 - lat) * 180.0 / kPi;
    char track[16];
    std::snprintf(track, sizeof track, "%.2f", course < 0 ? course + 360.0 : course);
    std::string date;
    const std::string hms = testing::nmea_time(spec.start_unix_s + kEpoch_s * k, &date);
    if (kind == Epoch::kNoFix) {
      log.nmea += testing::with_checksum("GPGGA," + hms + ",,,,,0,00,99.9,,M,,M,,");
      log.nmea += testing::with_checksum("GPRMC," + hms + ",V,,,,,,," + date + ",,,N");
      continue;
    }
    std::string la = testing::nmea_angle(lat, true), lo = testing::nmea_angle(lon, false);
    if (kind == Epoch::kNanPosition) la = "nan,N", lo = "nan,W";
    log.nmea += testing::with_checksum("GPGGA," + hms + "," + la + "," + lo + ",4,12,0.8,250.0,M,-30.0,M,1.0,0001");
    log.nmea += testing::with_checksum("GPRMC," + hms + ",A," + la + "," + lo + "," + knots + "," + track + "," + date +
                                       ",,,D");
  }
  sumo->close();
  return log;
}

struct VilRun {
  int status = -1;
  std::string output;
  nlohmann::json summary;
  std::vector<testing::TrajectoryRow> ego;
};

// gpsfake plays the log into a gpsd of its own; gnep-cosim vil reads it.
VilRun run_vil_on(const std::string& name, const Log& log, double max_time_s, const std::string& extra_args = "") {
  const auto dir = testing::fresh_temp_dir(name);
  testing::write_text(dir / "drive.nmea", log.nmea);
  const std::uint16_t port = testing::free_tcp_port();
  // Two sentences per epoch: 0.05 s apart plays the log at its own pace.
  testing::Gpsfake gpsfake(port, dir / "drive.nmea", dir / "gpsfake.out", kEpoch_s / 2);
  VilRun run;
  if (!gpsfake.started()) return run;
  // gpsd binds its port shortly after gpsfake starts (on a loaded machine
  // over 0.5 s later): wait for it to accept connections.
  test_support::wait_until([&] { return testing::tcp_port_open(port); }, 15.0, 0.1);
  run.status =
      std::system((std::string(GNEP_COSIM_BINARY) + " vil --quiet " + extra_args + " --max-time " +
                   std::to_string(static_cast<int>(max_time_s)) + " --source gpsd://127.0.0.1:" + std::to_string(port) +
                   " --out " + (dir / "out").string() + " >" + (dir / "vil.log").string() + " 2>&1")
                      .c_str());
  gpsfake.stop();
  run.output = testing::read_text(dir / "vil.log");
  if (run.status != 0) return run;
  run.summary = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  run.ego = testing::trajectory_rows(testing::read_text(dir / "out/trajectories.csv"), "cav1");
  return run;
}

// A drive stamped with the current time: the ego's SUMO position follows
// the log, on the lane centre and at the log's speed.
TEST(VilGpsdBridge, EgoFollowsAnNmeaLogReplayedThroughGpsd) {
  LogSpec spec;
  spec.start_unix_s = std::time(nullptr) + 1.0;
  const VilRun run = run_vil_on("gpsd_bridge", nmea_log(spec), 12);
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_GT(run.summary["vil"]["poses_accepted"].get<int>(), 30) << run.summary["vil"];
  // The rows while the ego moved with the fixes (after the filter's first
  // second): within 0.1 lane of the centre, at the log's speed within 0.3 m/s.
  int moving = 0;
  double first_t = -1, s_first = 0, last_t = 0, s_last = 0;
  for (const auto& r : run.ego) {
    if (r.s_m < 0.5) continue;  // still at its spawn, before the first fix
    if (first_t < 0) first_t = r.time_s, s_first = r.s_m;
    EXPECT_NEAR(r.l_lanes, 0.0, 0.1) << "t " << r.time_s;
    if (r.time_s - first_t > 1.0 && r.speed_mps > 0.5) {
      EXPECT_NEAR(r.speed_mps, spec.speed_mps, 0.3) << "t " << r.time_s;
      ++moving;
      last_t = r.time_s, s_last = r.s_m;
    }
  }
  EXPECT_GT(moving, 30);
  EXPECT_NEAR((s_last - s_first) / (last_t - first_t), spec.speed_mps, 0.5);
}

// Distance from a point to the polyline through `path`.
double distance_to_path(const std::vector<core::PointXY>& path, core::PointXY p) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double dx = path[i + 1].x_m - path[i].x_m, dy = path[i + 1].y_m - path[i].y_m;
    const double len2 = dx * dx + dy * dy;
    const double u =
        len2 > 0 ? std::clamp(((p.x_m - path[i].x_m) * dx + (p.y_m - path[i].y_m) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(path[i].x_m + u * dx - p.x_m, path[i].y_m + u * dy - p.y_m));
  }
  return best;
}

// How closely the ego followed a log, over the rows alongside the logged
// path (from the first where the ego left its spawn, which the standing
// fixes keep it at, to the path's end): the largest distance to the path,
// the p99 of the lateral error against the lane position driven, the share
// of the path covered, and the largest speed error once it had moved for a
// second. Past the path's end the bridge dead-reckons until the watchdog
// calls the stream stale (0.5 s), as it must for a live car in a dropout; a
// log has nothing to compare that with, so it is reported (overshoot_m) but
// not part of the path's figures.
struct Following {
  double max_distance_m = 0, lateral_p99_m = 0, coverage = 0, speed_error_mps = 0, overshoot_m = 0;
  std::size_t rows = 0;
};

Following following(const VilRun& run, const Log& log, double lane, double speed_mps) {
  Following f;
  std::vector<double> lateral;
  const double s_begin = log.path.front().s_m, s_end = log.path.back().s_m;
  double s_max = s_begin, moved_at = -1;
  for (const auto& r : run.ego) {
    if (moved_at < 0 && r.s_m > s_begin + 0.5) moved_at = r.time_s;
    if (moved_at < 0) continue;
    f.overshoot_m = std::max(f.overshoot_m, r.s_m - s_end);
    if (r.s_m > s_end) continue;
    f.max_distance_m = std::max(f.max_distance_m, distance_to_path(log.path_xy, {r.x_m, r.y_m}));
    lateral.push_back(std::abs(r.l_lanes - lane) * log.lane_width_m);
    s_max = std::max(s_max, r.s_m);
    if (r.time_s > moved_at + 1.0) f.speed_error_mps = std::max(f.speed_error_mps, std::abs(r.speed_mps - speed_mps));
  }
  f.rows = lateral.size();
  if (lateral.empty()) return f;
  std::sort(lateral.begin(), lateral.end());
  f.lateral_p99_m = lateral[std::min(lateral.size() - 1, static_cast<std::size_t>(0.99 * lateral.size()))];
  f.coverage = (s_max - s_begin) / (s_end - s_begin);
  return f;
}

// A test-track engineer's rehearsal: a drive recorded three days ago,
// replayed by gpsfake at its own pace. With --clock auto (the default) the
// bridge estimates the receiver clock's offset (about three days) from the
// stream, and the run goes as a live one: the ego follows the logged path
// within 1 m, within 0.3 m laterally (p99), over at least 90 % of it, at
// the log's speed.
TEST(VilGpsdBridge, ADriveRecordedDaysAgoReplaysLikeALiveOne) {
  constexpr double kDaysAgo_s = 3 * 86400.0;
  LogSpec spec;
  spec.start_unix_s = std::time(nullptr) - kDaysAgo_s;
  spec.speed_mps = 5.0;
  spec.standing_epochs = 20;  // 2 s at rest, as a drive starts
  spec.epochs = 220;          // then 20 s, 100 m
  const Log log = nmea_log(spec);
  const VilRun run = run_vil_on("gpsd_days_ago", log, 26);
  ASSERT_EQ(run.status, 0) << run.output;
  const auto& vil = run.summary["vil"];
  EXPECT_EQ(vil["clock"]["policy"], "auto") << vil;
  // host - fix: three days, plus the time from the log's first epoch to its
  // replay (gpsfake starts when the bridge connects) and gpsd's delay.
  const double offset = vil["clock"]["offset_s"].get<double>();
  EXPECT_GT(offset, kDaysAgo_s) << vil["clock"];
  EXPECT_LT(offset, kDaysAgo_s + 15.0) << vil["clock"];
  EXPECT_EQ(vil["clock"]["offset_changes"], 1) << vil["clock"];
  EXPECT_TRUE(testing::contains(run.output, "vil: clock auto: offset (host - fix) ")) << run.output;
  EXPECT_EQ(vil["estimate_off_road_steps"], 0) << vil;
  const Following f = following(run, log, spec.lane, spec.speed_mps);
  std::printf(
      "days-ago replay: offset %.3f s beyond 3 days; ego rows %zu, max distance to the logged path %.4f m, "
      "lateral p99 %.4f m, coverage %.1f %%, speed error max %.3f m/s, overshoot past the end %.2f m\n",
      offset - kDaysAgo_s, f.rows, f.max_distance_m, f.lateral_p99_m, 100 * f.coverage, f.speed_error_mps,
      f.overshoot_m);
  EXPECT_GT(f.rows, 150u);
  EXPECT_LE(f.max_distance_m, 1.0);
  EXPECT_LE(f.lateral_p99_m, 0.3);
  EXPECT_GE(f.coverage, 0.9);
  // The replay's pace is followed: a clock that trusted the days-old fix
  // times, or one that ignored gpsd's delay drift, would not give the log's
  // speed.
  EXPECT_LE(f.speed_error_mps, 0.3);
}

// The symptom, now survived: the same kind of log with --clock fix
// (the fix times trusted, as before --clock existed). The filter's estimate
// at the host's time is days of dead reckoning ahead, off the road; the run
// no longer dies in convertRoad but completes, counting those steps, and the
// ego stays where it was spawned.
TEST(VilGpsdBridge, ADaysOldLogWithTheFixClockTrustedCompletesButCannotBeFollowed) {
  LogSpec spec;
  spec.start_unix_s = std::time(nullptr) - 3 * 86400.0;
  spec.speed_mps = 5.0;
  spec.epochs = 60;
  const VilRun run = run_vil_on("gpsd_days_ago_fix", nmea_log(spec), 8, "--clock fix");
  ASSERT_EQ(run.status, 0) << run.output;
  const auto& vil = run.summary["vil"];
  EXPECT_EQ(vil["clock"]["policy"], "fix") << vil;
  EXPECT_EQ(vil["clock"]["offset_s"], 0.0) << vil;
  EXPECT_GT(vil["poses_accepted"].get<int>(), 20) << vil;
  EXPECT_GT(vil["estimate_off_road_steps"].get<int>(), 20) << vil;
  ASSERT_FALSE(run.ego.empty());
  EXPECT_EQ(run.ego.back().s_m, run.ego.front().s_m);
}

// Lateral accuracy: logs whose lat/lon come from the net's own projection
// at known offsets from a lane centre (0.3 lane, 0.96 m, to either side of
// the left lane's centre, clear of the CAVs that start on the right lane),
// at 10 m/s along the straight road. The pose injected into SUMO keeps the
// logged lane position within 0.3 m (p99) and, on average, within 5 cm: no
// bias from the projection, the lane reference or the filter.
TEST(VilGpsdBridge, InjectedPoseKeepsTheLoggedLaneOffset) {
  for (const double lane : {0.7, 1.3}) {
    LogSpec spec;
    spec.start_unix_s = std::time(nullptr) + 1.0;
    spec.speed_mps = 10.0;
    spec.lane = lane;
    spec.standing_epochs = 20;
    spec.epochs = 140;  // 2 s standing, 12 s driving, 120 m
    const Log log = nmea_log(spec);
    const VilRun run = run_vil_on("gpsd_lane_offset", log, 17);
    ASSERT_EQ(run.status, 0) << run.output;
    const Following f = following(run, log, lane, spec.speed_mps);
    double bias = 0;
    std::size_t n = 0;
    bool moved = false;
    for (const auto& r : run.ego) {
      moved |= r.s_m > 0.5;
      if (moved && r.s_m <= log.path.back().s_m) bias += (r.l_lanes - lane) * log.lane_width_m, ++n;
    }
    bias /= std::max<std::size_t>(n, 1);
    std::printf("lane %.2f: ego rows %zu, lateral p99 %.4f m, mean %+.4f m (+ left), max distance to the path %.4f m\n",
                lane, f.rows, f.lateral_p99_m, bias, f.max_distance_m);
    EXPECT_GT(f.rows, 80u) << "lane " << lane;
    EXPECT_LE(f.lateral_p99_m, 0.3) << "lane " << lane;
    EXPECT_LT(std::abs(bias), 0.05) << "lane " << lane;
    EXPECT_GE(f.coverage, 0.9) << "lane " << lane;
  }
}

// Fixes without a fix or with NaN positions, fixes 60 m beside the road and
// 60 m ahead on it, mixed into a drive stamped with the current time: the run
// completes, each is counted under its reason, the ego never jumps.
TEST(VilGpsdBridge, ImplausibleFixesAreDroppedByReasonAndTheEgoNeverJumps) {
  LogSpec spec;
  // gpsd takes a few sentences to recognise NMEA; the log starts 1 s ahead.
  spec.start_unix_s = std::time(nullptr) + 1.0;
  // 10 s of log in a 12 s run: gpsfake starts the log when the bridge
  // connects, so every epoch reaches it.
  spec.epochs = 100;
  int bad[5] = {0, 0, 0, 0, 0};
  // From the third second on, one bad epoch a second, the kinds in turn.
  spec.kind = [&](int k) {
    if (k < 30 || k % 10 != 5) return Epoch::kGood;
    const Epoch e = static_cast<Epoch>(1 + (k / 10) % 4);
    ++bad[static_cast<int>(e)];
    return e;
  };
  const Log log = nmea_log(spec);
  const VilRun run = run_vil_on("gpsd_implausible", log, 12);
  ASSERT_EQ(run.status, 0) << run.output;
  const auto& drops = run.summary["vil"]["pose_drops"];
  const int off_road = bad[static_cast<int>(Epoch::kOffRoad)], teleported = bad[static_cast<int>(Epoch::kTeleport)];
  const int no_fix = bad[static_cast<int>(Epoch::kNoFix)], nan = bad[static_cast<int>(Epoch::kNanPosition)];
  ASSERT_GE(off_road, 2);
  ASSERT_GE(teleported, 2);
  // gpsd may report an epoch twice (after GGA, then with RMC's speed), and
  // it reports a NaN position as a TPV without a fix.
  EXPECT_GE(drops.value("off_road", -1), off_road) << drops;
  EXPECT_LE(drops.value("off_road", -1), 2 * off_road) << drops;
  EXPECT_GE(drops.value("implausible_jump", -1), teleported) << drops;
  EXPECT_LE(drops.value("implausible_jump", -1), 2 * teleported) << drops;
  EXPECT_GE(drops.value("no_fix", -1) + drops.value("invalid_value", -1), no_fix + nan) << drops;
  EXPECT_GT(run.summary["vil"]["poses_accepted"].get<int>(), 40) << run.summary["vil"];
  ASSERT_GT(run.ego.size(), 50u);
  // From the first fix on (which takes the ego from its spawn to wherever
  // gpsd's first reported fix put the car).
  std::size_t first = 1;
  while (first < run.ego.size() && run.ego[first].s_m == run.ego[0].s_m) ++first;
  for (std::size_t i = first + 1; i < run.ego.size(); ++i) {
    const auto &a = run.ego[i - 1], &b = run.ego[i];
    EXPECT_LE(std::abs(b.s_m - a.s_m), 17.0 * (b.time_s - a.time_s) + 1e-6) << "t " << b.time_s;
    EXPECT_NEAR(b.l_lanes, 0.0, 0.1) << "t " << b.time_s;
  }
  EXPECT_GT(run.ego.back().s_m, 10.0);
}

}  // namespace
}  // namespace gnep::vil
