// The whole vehicle-in-the-loop loop on loopback: `gnep-cosim vil` (the
// bridge, with SUMO and the ghost vehicles) and `gnep-car-sim` (the car:
// lane-change logic, NMPC, noisy plant) as separate processes, through
// sub-scenario 1 in real time (about 90 s), then the same scenario in SiL for
// comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "gnep/vil/udp_endpoint.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

// The ego's energy in ViL may differ from SiL: the car is a different
// controller (NMPC on a kinematic bicycle) with its own noise, and poses
// reach SUMO a step late. 25 % is our stated band (a manual run of this
// build: ViL 45.7 g, SiL 48.6-48.8 g over seeds 1-3).
constexpr double kEnergyBand = 0.25;

std::uint16_t free_udp_port() {
  UdpReceiver probe(parse_udp_address("udp://127.0.0.1:0", "test", true));
  return probe.port();
}

TEST(VilLoop, CarEmulatorDrivesTheEgoThroughSubScenario1) {
  const auto dir = testing::fresh_temp_dir("vil_loop");
  std::ofstream(dir / "vil.key") << "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
  const std::string poses = "udp://127.0.0.1:" + std::to_string(free_udp_port());
  const std::string commands = "udp://127.0.0.1:" + std::to_string(free_udp_port());
  const std::string key = (dir / "vil.key").string();
  int car_status = -1;
  std::thread car([&] {
    car_status = std::system((std::string(GNEP_CAR_SIM_BINARY) + " --poses-to " + poses + " --commands-on " +
                              commands + " --key-file " + key + " --idle-timeout 3 --max-time 400 >" +
                              (dir / "car.log").string() + " 2>&1")
                                 .c_str());
  });
  const int bridge_status =
      std::system((std::string(GNEP_COSIM_BINARY) + " vil --quiet --source " + poses + " --command-to " + commands +
                   " --key-file " + key + " --out " + (dir / "vil").string() + " >" + (dir / "bridge.log").string() +
                   " 2>&1")
                      .c_str());
  car.join();
  ASSERT_EQ(bridge_status, 0) << testing::read_text(dir / "bridge.log");
  EXPECT_EQ(car_status, 0) << testing::read_text(dir / "car.log");
  const auto vil = nlohmann::json::parse(testing::read_text(dir / "vil/summary.json"));
  const auto& ego = vil["vehicles"]["cav1"];
  EXPECT_TRUE(ego["reached_end"].get<bool>()) << ego;
  EXPECT_EQ(vil["collisions"]["sumo"], 0);
  EXPECT_EQ(vil["collisions"]["geometric"], 0);
  EXPECT_GT(vil["vil"]["poses_accepted"].get<int>(), 500) << vil["vil"];
  EXPECT_GT(vil["vil"]["commands_sent"].get<int>(), 300) << vil["vil"];

  ASSERT_EQ(std::system((std::string(GNEP_COSIM_BINARY) + " run --planner gnep --quiet --out " +
                         (dir / "sil").string() + " >" + (dir / "sil.log").string() + " 2>&1")
                            .c_str()),
            0)
      << testing::read_text(dir / "sil.log");
  const auto sil = nlohmann::json::parse(testing::read_text(dir / "sil/summary.json"));
  const double e_vil = ego["energy_g"].get<double>(), e_sil = sil["vehicles"]["cav1"]["energy_g"].get<double>();
  EXPECT_LE(std::abs(e_vil - e_sil) / e_sil, kEnergyBand) << "ViL " << e_vil << " g, SiL " << e_sil << " g";
}

}  // namespace
}  // namespace gnep::vil
