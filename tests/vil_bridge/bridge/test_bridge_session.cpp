// The bridge end to end: `gnep-cosim vil` as its own process with a UDP pose
// source, fed by this test as a car would be: authenticated poses of a car
// driving the right lane at 3 m/s (slow enough that the CAVs ahead, which
// this scripted car ignores, pull away from it), in real time, with garbage, wrong-key and
// replayed packets mixed in.
#include "gnep/vil/bridge/bridge_session.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "gnep/test_support/wait.h"
#include "gnep/vil/pose_message.h"
#include "gnep/vil/vil_clock.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

// The car of these tests at wall time t: on the right-lane centre (y = -4.8 m
// in the net), from road s = 0 (x = 20 m) at t0, at 3 m/s.
PoseMeasurement car_pose(double t, double t0) {
  PoseMeasurement pose;
  pose.time_s = t;
  pose.frame = PositionFrame::kNet;
  pose.net = {20.0 + 3.0 * (t - t0), -4.8};
  pose.heading_rad = 0.0;
  pose.speed_mps = 3.0;
  pose.accel_mps2 = 0.0;
  return pose;
}

// `gnep-cosim vil` run for 8 s on a thread of its own, with its output in
// DIR/vil.log and DIR/out. It listens for poses on a port of the system's
// choosing (port 0), which its log names, and sends its plans for the ego to
// the test's own socket: the first plan there means SUMO has stepped and the
// loop runs, which is when the car's stream starts.
struct BridgeRun {
  explicit BridgeRun(const std::string& name, const std::string& extra_args = "") : dir(testing::fresh_temp_dir(name)) {
    std::ofstream(dir / "vil.key") << testing::kTestKeyHex << "\n";
    const std::string command = std::string(GNEP_COSIM_BINARY) +
                                " vil --quiet --max-time 8 --source udp://127.0.0.1:0 --command-to udp://127.0.0.1:" +
                                std::to_string(plans.port()) + " --key-file " + (dir / "vil.key").string() + " --out " +
                                (dir / "out").string() + " " + extra_args + " >" + (dir / "vil.log").string() + " 2>&1";
    thread = std::thread([this, command] {
      status = std::system(command.c_str());
      done = true;
    });
  }
  ~BridgeRun() { join(); }
  void join() {
    if (thread.joinable()) thread.join();
  }
  // The bridge's pose address once its socket is bound ("" if it never
  // was), then once its loop runs: true at its first plan. A sanitizer
  // build takes seconds to get there, a loaded machine too.
  std::string wait_until_running() {
    const auto port = test_support::wait_for_match(
        dir / "vil.log", std::regex("listening for poses on udp://127\\.0\\.0\\.1:([0-9]+)"), 60.0);
    if (!port) return "";
    return plans.wait_readable(60.0) ? "udp://127.0.0.1:" + *port : "";
  }

  std::filesystem::path dir;
  UdpReceiver plans{UdpAddress{"127.0.0.1", 0}};
  std::atomic<bool> done{false};
  int status = -1;
  std::thread thread;
};

TEST(BridgeSession, UdpPosesDriveTheEgoAndBadPacketsAreCounted) {
  BridgeRun bridge("bridge_udp");
  const auto& dir = bridge.dir;
  const std::string address = bridge.wait_until_running();
  ASSERT_FALSE(address.empty()) << testing::read_text(dir / "vil.log");
  std::atomic<bool>& done = bridge.done;
  // The car (car_pose), 20 poses a second.
  const AuthKey key = parse_auth_key_hex(testing::kTestKeyHex, "test key");
  const AuthKey wrong_key = parse_auth_key_hex(std::string(testing::kTestKeyHex).replace(0, 2, "ff"), "wrong key");
  PoseEncoder car(key, 7), impostor(wrong_key, 7);
  UdpSender sender(parse_udp_address(address, "test"));
  const double t0 = wall_clock_s();
  int bad = 0;
  std::vector<std::uint8_t> last;
  while (!done && wall_clock_s() - t0 < 6.0) {
    const PoseMeasurement pose = car_pose(wall_clock_s(), t0);
    const auto packet = car.encode(pose);
    sender.send(packet);
    if (!last.empty() && bad % 3 == 0) sender.send(last);                                          // replayed
    if (bad % 3 == 1) sender.send(impostor.encode(pose));                                          // wrong key
    if (bad % 3 == 2) sender.send(std::vector<std::uint8_t>(packet.begin(), packet.begin() + 9));  // truncated
    ++bad;
    last = packet;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the car's 20 Hz stream, in real time
  }
  bridge.join();
  ASSERT_EQ(bridge.status, 0) << testing::read_text(dir / "vil.log");
  const auto s = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  const auto& vil = s["vil"];
  EXPECT_GT(vil["poses_accepted"].get<int>(), 80) << vil;
  // Every bad packet was dropped and counted under its reason.
  const int dropped = vil["pose_drops"].value("Replayed", 0) + vil["pose_drops"].value("OutOfOrder", 0) +
                      vil["pose_drops"].value("BadTag", 0) + vil["pose_drops"].value("Truncated", 0);
  EXPECT_GE(dropped, bad - 2) << vil;
  EXPECT_GT(vil["pose_drops"].value("BadTag", 0), 10) << vil;
  EXPECT_GT(vil["pose_drops"].value("Truncated", 0), 10) << vil;
  // Measured and reported; its size depends on the machine's load (the
  // bridge injects at the next 0.1 s step), so only its presence is checked.
  EXPECT_GT(vil["latency_ms_p50"].get<double>(), 0.0) << vil;
  EXPECT_GE(vil["latency_ms_p99"].get<double>(), vil["latency_ms_p50"].get<double>()) << vil;
  // --clock auto (the default) on a stream stamped by this host's clock: the
  // offset it estimates is the loopback's smallest delay, well under a step,
  // and it never stepped.
  EXPECT_EQ(vil["clock"]["policy"], "auto") << vil;
  EXPECT_GE(vil["clock"]["offset_s"].get<double>(), 0.0) << vil;
  EXPECT_LT(vil["clock"]["offset_s"].get<double>(), 0.05) << vil;
  EXPECT_EQ(vil["clock"]["offset_changes"], 1) << vil;
  // The stream ended before the run: the watchdog saw it go stale.
  EXPECT_GE(vil["stale_episodes"].get<int>(), 1) << vil;
  // The ego went where the stream put it: forward along the right lane.
  const std::string csv = testing::read_text(dir / "out/trajectories.csv");
  const auto at = csv.rfind(",cav1,cav,");
  ASSERT_NE(at, std::string::npos);
  std::istringstream row(csv.substr(at + 10));
  double s_m = 0, l = 0;
  char comma = 0;
  row >> s_m >> comma >> l;
  EXPECT_GT(s_m, 5.0);
  EXPECT_NEAR(l, 0.0, 0.1);
  EXPECT_EQ(s["collisions"]["sumo"], 0);
  EXPECT_EQ(s["collisions"]["geometric"], 0);
}

// The "implausible input never ends a run" test on the authenticated UDP
// stream: a car on the right lane at 3 m/s, 20 poses a second, and from its
// second second on, every 0.5 s one of: a pose 60 m beside the road
// (off_road), an authentic frame carrying NaN (the decoder's InvalidValue),
// a pose 60 m further along the lane (implausible_jump). The run completes,
// every bad pose is counted exactly once under its reason, and the ego in
// SUMO never jumps. (A report without a fix exists on gpsd only; the gpsd
// bridge test mixes those in.)
TEST(BridgeSession, ImplausiblePosesAreDroppedByReasonAndTheEgoNeverJumps) {
  BridgeRun bridge("bridge_implausible");
  const auto& dir = bridge.dir;
  const std::string address = bridge.wait_until_running();
  ASSERT_FALSE(address.empty()) << testing::read_text(dir / "vil.log");
  std::atomic<bool>& done = bridge.done;
  const AuthKey key = parse_auth_key_hex(testing::kTestKeyHex, "test key");
  PoseEncoder car(key, 7);
  SequenceCounter nan_sequence(first_sequence_from_clock());
  UdpSender sender(parse_udp_address(address, "test"));
  const double t0 = wall_clock_s();
  int off_road = 0, nan = 0, teleported = 0, slot = 0;
  while (!done && wall_clock_s() - t0 < 6.0) {
    const PoseMeasurement pose = car_pose(wall_clock_s(), t0);
    sender.send(car.encode(pose));
    if (slot >= 20 && slot % 10 == 0) {
      PoseMeasurement bad = pose;
      switch ((slot / 10) % 3) {
        case 0:
          bad.net.y_m += 60.0;
          sender.send(car.encode(bad));
          ++off_road;
          break;
        case 1: {
          bad.net.x_m = std::numeric_limits<double>::quiet_NaN();
          const FrameHeader header{MessageType::kPose, 9, nan_sequence.next(), bad.time_s};
          sender.send(seal_frame(key, header, encode_pose_payload(bad)));
          ++nan;
          break;
        }
        default:
          bad.net.x_m += 60.0;
          sender.send(car.encode(bad));
          ++teleported;
      }
    }
    ++slot;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the car's 20 Hz stream, in real time
  }
  bridge.join();
  ASSERT_EQ(bridge.status, 0) << testing::read_text(dir / "vil.log");
  const auto s = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  const auto& drops = s["vil"]["pose_drops"];
  ASSERT_GE(off_road + nan + teleported, 9);
  EXPECT_EQ(drops.value("off_road", -1), off_road) << drops;
  EXPECT_EQ(drops.value("InvalidValue", -1), nan) << drops;
  EXPECT_EQ(drops.value("implausible_jump", -1), teleported) << drops;
  EXPECT_EQ(drops.value("invalid_value", -1), 0) << drops;
  EXPECT_EQ(drops.value("no_fix", -1), 0) << drops;
  EXPECT_GT(s["vil"]["poses_accepted"].get<int>(), 80) << s["vil"];
  // Every step's deadline was checked; how many overran depends on the
  // machine's load, but the count and the worst agree with each other.
  const auto& vil = s["vil"];
  EXPECT_EQ(vil["paced_steps"], s["steps"]) << vil;
  EXPECT_LE(vil["step_overruns"].get<long>(), vil["paced_steps"].get<long>()) << vil;
  EXPECT_EQ(vil["step_overruns"].get<long>() == 0, vil["worst_overrun_ms"].get<double>() == 0.0) << vil;
  EXPECT_GE(vil["worst_overrun_ms"].get<double>(), 0.0) << vil;
  std::printf("implausible-input run: %ld of %ld steps overran, worst %.2f ms\n", vil["step_overruns"].get<long>(),
              vil["paced_steps"].get<long>(), vil["worst_overrun_ms"].get<double>());
  // The ego never jumps: from step to step it moves at most what 17 m/s
  // allows, and it stays on the right lane's centre.
  const auto rows = testing::trajectory_rows(testing::read_text(dir / "out/trajectories.csv"), "cav1");
  ASSERT_GT(rows.size(), 50u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double dt = rows[i].time_s - rows[i - 1].time_s;
    EXPECT_LE(std::abs(rows[i].s_m - rows[i - 1].s_m), 17.0 * dt + 1e-6) << "t " << rows[i].time_s;
    EXPECT_NEAR(rows[i].l_lanes, 0.0, 0.1) << "t " << rows[i].time_s;
  }
  EXPECT_GT(rows.back().s_m, 10.0);
  EXPECT_EQ(s["collisions"]["sumo"], 0);
}

// Both MPCs drive the CAVs in ViL, the real car's plan included: with
// --planner gnep and --planner baseline, every command the car gets carries
// the ego's plan of that planning step exactly as the planner made it
// (intentions.csv), and the plans are that planner's: the baseline predicts
// every neighbour, gnep plans against the other CAVs' shared intentions
// (neighbours.csv).
class VilPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(VilPlanner, TheCarsCommandsCarryThePlanOfThePlannerThatDrives) {
  const std::string planner = GetParam();
  BridgeRun bridge("bridge_planner_" + planner, "--planner " + planner + " --intentions --neighbours");
  const auto& dir = bridge.dir;
  const std::string address = bridge.wait_until_running();
  ASSERT_FALSE(address.empty()) << testing::read_text(dir / "vil.log");
  const AuthKey key = parse_auth_key_hex(testing::kTestKeyHex, "test key");
  PoseEncoder car(key, 7);
  CommandDecoder decoder(key);
  UdpSender sender(parse_udp_address(address, "test"));
  UdpReceiver& car_commands = bridge.plans;  // the bridge's commands to the car
  std::vector<CommandMessage> commands;
  std::vector<Datagram> datagrams;
  const double t0 = wall_clock_s();
  while (!bridge.done && wall_clock_s() - t0 < 6.0) {
    const PoseMeasurement pose = car_pose(wall_clock_s(), t0);
    sender.send(car.encode(pose));
    datagrams.clear();
    car_commands.receive_pending(datagrams);
    for (const auto& d : datagrams) {
      CommandMessage m;
      if (decoder.decode(d.bytes, wall_clock_s(), m) == DecodeStatus::kOk) commands.push_back(m);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the car's 20 Hz stream, in real time
  }
  bridge.join();
  ASSERT_EQ(bridge.status, 0) << testing::read_text(dir / "vil.log");
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  EXPECT_EQ(summary["planner"], planner);
  EXPECT_EQ(summary["share_intentions"], planner == "gnep") << summary;

  // The ego's plans as the planner made them: plan time -> (s, l) per step.
  std::map<double, std::vector<std::pair<double, double>>> plans;
  std::istringstream intentions(testing::read_text(dir / "out/intentions.csv"));
  std::string line;
  std::getline(intentions, line);  // plan_time_s,vehicle,k,time_s,s_m,l_lanes
  while (std::getline(intentions, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() == 6 && f[1] == "cav1") plans[std::stod(f[0])].emplace_back(std::stod(f[4]), std::stod(f[5]));
  }
  ASSERT_GT(plans.size(), 30u);
  int with_plan = 0, matched = 0;
  for (const CommandMessage& c : commands) {
    if (c.trajectory.empty()) continue;  // the stream is stale: no plan
    ++with_plan;
    for (const auto& [t, points] : plans) {
      if (points.size() != c.trajectory.size()) continue;
      bool same = true;
      for (std::size_t k = 0; k < points.size() && same; ++k) {
        same = std::abs(points[k].first - c.trajectory[k].position.s_or_x_m) < 1e-6 &&
               std::abs(points[k].second - c.trajectory[k].position.l_or_y) < 1e-6;
      }
      if (same) {
        ++matched;
        break;
      }
    }
  }
  std::printf("--planner %s: %d commands with a plan, %d of them the ego's plan of a planning step (of %zu)\n",
              planner.c_str(), with_plan, matched, plans.size());
  EXPECT_GT(with_plan, 30);
  EXPECT_EQ(matched, with_plan);

  // Whose plans: the ego's neighbours that are CAVs, from their intention
  // (gnep) or predicted (baseline).
  int from_intention = 0, predicted = 0;
  std::istringstream neighbours(testing::read_text(dir / "out/neighbours.csv"));
  std::getline(neighbours, line);  // plan_time_s,ego,vehicle,source,intention_time_s
  while (std::getline(neighbours, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() < 4 || f[1] != "cav1" || f[2].rfind("cav", 0) != 0) continue;
    (f[3] == "intention" ? from_intention : predicted) += 1;
  }
  if (planner == "gnep") {
    EXPECT_GT(from_intention, 0);
  } else {
    EXPECT_EQ(from_intention, 0);
    EXPECT_GT(predicted, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(BothMpcs, VilPlanner, ::testing::Values("gnep", "baseline"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace gnep::vil
