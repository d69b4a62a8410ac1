// The bridge end to end: `gnep-cosim vil` as its own process with a UDP pose
// source, fed by this test as a car would be: authenticated poses of a car
// driving the right lane at 3 m/s (slow enough that the CAVs ahead, which
// this scripted car ignores, pull away from it), in real time, with garbage, wrong-key and
// replayed packets mixed in.
#include "gnep/vil/bridge/bridge_session.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "gnep/vil/vil_clock.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

constexpr const char* kKeyHex = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";

TEST(BridgeSession, UdpPosesDriveTheEgoAndBadPacketsAreCounted) {
  const auto dir = testing::fresh_temp_dir("bridge_udp");
  std::ofstream(dir / "vil.key") << kKeyHex << "\n";
  // A free port for the bridge: bind, read it, release.
  std::uint16_t port = 0;
  {
    UdpReceiver probe(parse_udp_address("udp://127.0.0.1:0", "test", true));
    port = probe.port();
  }
  const std::string address = "udp://127.0.0.1:" + std::to_string(port);
  const std::string command = std::string(GNEP_COSIM_BINARY) + " vil --quiet --max-time 8 --source " + address +
                              " --key-file " + (dir / "vil.key").string() + " --out " + (dir / "out").string() +
                              " >" + (dir / "vil.log").string() + " 2>&1";
  std::atomic<bool> done{false};
  int status = -1;
  std::thread bridge([&] {
    status = std::system(command.c_str());
    done = true;
  });
  // The car: right-lane centre (y = -4.8 m in the net), from road s = 0
  // (x = 20 m) at 3 m/s, 20 poses a second.
  const AuthKey key = parse_auth_key_hex(kKeyHex, "test key");
  const AuthKey wrong_key = parse_auth_key_hex(std::string(kKeyHex).replace(0, 2, "ff"), "wrong key");
  PoseEncoder car(key, 7), impostor(wrong_key, 7);
  UdpSender sender(parse_udp_address(address, "test"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // SUMO starts
  const double t0 = wall_clock_s();
  int bad = 0;
  std::vector<std::uint8_t> last;
  while (!done && wall_clock_s() - t0 < 6.0) {
    PoseMeasurement pose;
    pose.time_s = wall_clock_s();
    pose.frame = PositionFrame::Net;
    pose.net = {20.0 + 3.0 * (pose.time_s - t0), -4.8};
    pose.heading_rad = 0.0;
    pose.speed_mps = 3.0;
    pose.accel_mps2 = 0.0;
    const auto packet = car.encode(pose);
    sender.send(packet);
    if (!last.empty() && bad % 3 == 0) sender.send(last);                                   // replayed
    if (bad % 3 == 1) sender.send(impostor.encode(pose));                                   // wrong key
    if (bad % 3 == 2) sender.send(std::vector<std::uint8_t>(packet.begin(), packet.begin() + 9));  // truncated
    ++bad;
    last = packet;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  bridge.join();
  ASSERT_EQ(status, 0) << testing::read_text(dir / "vil.log");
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

}  // namespace
}  // namespace gnep::vil
