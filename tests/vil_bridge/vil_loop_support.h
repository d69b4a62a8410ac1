#pragma once
// The ViL loop as the loop tests run it: `gnep-car-sim` and `gnep-cosim vil`
// as two processes on loopback ports of their own, sharing a key, each to
// its end. For tests built with GNEP_CAR_SIM_BINARY and GNEP_COSIM_BINARY.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "gnep/vil/udp_endpoint.h"
#include "vil_test_support.h"

namespace gnep::vil::testing {

// A port nobody listens on now (bound, read, released).
inline std::uint16_t free_udp_port() {
  UdpReceiver probe(parse_udp_address("udp://127.0.0.1:0", "test", true));
  return probe.port();
}

struct CarAndBridge {
  explicit CarAndBridge(const std::string& name)
      : dir(fresh_temp_dir(name)),
        poses("udp://127.0.0.1:" + std::to_string(free_udp_port())),
        commands("udp://127.0.0.1:" + std::to_string(free_udp_port())),
        key((dir / "vil.key").string()) {
    std::ofstream(key) << "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
  }

  // The car with car_options, the bridge with bridge_options (both without
  // the addresses and the key, which are added), started together; returns
  // once both ended. Their output goes to DIR/car.log and DIR/bridge.log.
  void run(const std::string& car_options, const std::string& bridge_options) {
    std::thread car([&] {
      car_status =
          std::system((std::string(GNEP_CAR_SIM_BINARY) + " --poses-to " + poses + " --commands-on " + commands +
                       " --key-file " + key + " " + car_options + " >" + (dir / "car.log").string() + " 2>&1")
                          .c_str());
    });
    bridge_status =
        std::system((std::string(GNEP_COSIM_BINARY) + " vil --quiet --source " + poses + " --command-to " + commands +
                     " --key-file " + key + " " + bridge_options + " >" + (dir / "bridge.log").string() + " 2>&1")
                        .c_str());
    car.join();
  }

  std::string path(const std::string& file) const { return (dir / file).string(); }

  std::filesystem::path dir;
  std::string poses, commands, key;
  int car_status = -1, bridge_status = -1;
};

}  // namespace gnep::vil::testing
